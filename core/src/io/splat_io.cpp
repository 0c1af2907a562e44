#include "cine/io/splat_io.h"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <fstream>

#include "cine/io/dot_splat.h"
#include "cine/io/ksplat.h"
#include "cine/io/ply.h"
#include "cine/io/spz.h"

namespace cine {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}
bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace

Result<SplatScene> read_splat_file(const std::filesystem::path& path, SplatFileInfo* info) {
  const std::string file = path.string();
  char magic[4] = {0, 0, 0, 0};
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) return fail(file, ": cannot open file");
    in.read(magic, 4);
  }
  const std::string name = lower(path.filename().string());
  const bool looks_ply = std::string(magic, 3) == "ply" && (magic[3] == '\n' || magic[3] == '\r');
  if (looks_ply || ends_with(name, ".ply")) {
    PlyReadInfo ply;
    auto scene = read_splat_ply(path, &ply);
    if (scene && info)
      *info = SplatFileInfo{ply.layout == "compressed" ? "compressed-ply" : "ply", ply.format, ply.has_normals,
                            ply.ignored_properties, ply.skipped_elements};
    return scene;
  }
  const bool looks_spz = (uint8_t(magic[0]) == 0x1f && uint8_t(magic[1]) == 0x8b) || std::string(magic, 4) == "NGSP";
  if (looks_spz || ends_with(name, ".spz")) {
    SpzReadInfo spz;
    auto scene = read_spz(path, &spz);
    if (scene && info) *info = SplatFileInfo{"spz", std::string(spz.version >= 4 ? "zstd" : "gzip") + ", version " + std::to_string(spz.version), false, {}, {}};
    return scene;
  }
  if (ends_with(name, ".splat")) {
    auto scene = read_dot_splat(path);
    if (scene && info) *info = SplatFileInfo{"splat", "binary", false, {}, {}};
    return scene;
  }
  if (ends_with(name, ".ksplat")) {  // no magic: its header starts with the version, 0 1 0 0
    KsplatReadInfo ks;
    auto scene = read_ksplat(path, &ks);
    if (scene && info)
      *info = SplatFileInfo{"ksplat", "compression level " + std::to_string(ks.compression_level) + ", version " +
                                          std::to_string(ks.version_major) + "." + std::to_string(ks.version_minor),
                            false, {}, {}};
    return scene;
  }
  return fail(file, ": unknown splat file format (not a PLY or a gzip stream, and the extension is not .ply, .spz, .splat or .ksplat)");
}

Status write_splat_file(const std::filesystem::path& path, const SplatScene& scene) {
  const std::string name = lower(path.filename().string());
  if (ends_with(name, ".compressed.ply"))
    return fail(path.string(), ": writing compressed PLY is not supported (it is read-only); write .ply, .spz or .splat");
  if (ends_with(name, ".ksplat"))
    return fail(path.string(), ": writing .ksplat is not supported (it is read-only); write .ply, .spz or .splat");
  if (ends_with(name, ".ply")) return write_splat_ply(path, scene);
  if (ends_with(name, ".spz")) return write_spz(path, scene);
  if (ends_with(name, ".splat")) return write_dot_splat(path, scene);
  return fail(path.string(), ": cannot tell the output format from the extension; use .ply, .spz or .splat");
}

}  // namespace cine
