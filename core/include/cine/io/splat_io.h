#pragma once
// One entry point for splat files, whatever their format:
//   3DGS PLY (.ply: ASCII / binary, any property order)        read + write
//   PlayCanvas/SuperSplat compressed PLY (.ply, .compressed.ply) read only
//   antimatter15 .splat (32-byte records)                       read + write
//   Niantic .spz (gzip, versions 2 and 3; cine/io/spz.h)        read + write (version 3)
//   mkkellogg .ksplat (levels 0-2; cine/io/ksplat.h)            read only
// Reading picks the format by content (a PLY starts with "ply", a .spz is a gzip stream), then by
// extension (.splat and .ksplat have no magic); writing by extension.
#include <filesystem>
#include <string>
#include <vector>

#include "cine/result.h"
#include "cine/scene.h"

namespace cine {

struct SplatFileInfo {
  std::string format;                           // "ply", "compressed-ply", "spz", "splat" or "ksplat"
  std::string encoding;                         // PLY: "ascii", "binary_little_endian", ...; .splat: "binary"; .spz: "gzip, version 3";
                                                // .ksplat: "compression level 1, version 0.1"
  bool has_normals = false;
  std::vector<std::string> ignored_properties;  // dropped vertex properties (PLY)
  std::vector<std::string> skipped_elements;    // other PLY elements, not read
};

Result<SplatScene> read_splat_file(const std::filesystem::path& path, SplatFileInfo* info = nullptr);

// .ply -> the standard 3DGS layout, .spz -> version 3, .splat -> 32-byte records (SH degree 0 only). A name ending in
// .compressed.ply or another extension is refused with a message saying what can be written.
Status write_splat_file(const std::filesystem::path& path, const SplatScene& scene);

}  // namespace cine
