#include "cine/io/ply.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "cine/atomic_file.h"
#include "cine/log.h"
#include "io/compressed_ply.h"
#include "io/ply_format.h"

namespace cine {
namespace {

std::string join(const std::vector<std::string>& items) {
  std::string s;
  for (const auto& item : items) s += (s.empty() ? "" : ", ") + item;
  return s;
}

// Number of f_rest_* properties, checking they are numbered 0..r-1 without gaps.
Result<int> count_f_rest(const std::string& file, const ply::Element& vertex) {
  int rest = 0, highest = -1;
  for (const auto& p : vertex.properties) {
    if (p.name.rfind("f_rest_", 0) != 0) continue;
    ++rest;
    highest = std::max(highest, std::atoi(p.name.c_str() + 7));
  }
  if (highest + 1 != rest)
    return fail(file, ": vertex has ", rest, " f_rest properties but the highest is f_rest_", highest,
                " (expected f_rest_0 .. f_rest_", rest - 1, ")");
  return rest;
}

// Normalises a quaternion in place. One that is already of unit length to float precision is kept
// as it is, so reading a file we wrote gives back the same bits.
bool normalise_quaternion(float* q) {
  const double n2 = double(q[0]) * q[0] + double(q[1]) * q[1] + double(q[2]) * q[2] + double(q[3]) * q[3];
  if (!(n2 > 1e-24) || !std::isfinite(n2)) return false;
  if (std::abs(n2 - 1.0) <= 4e-7) return true;
  const double inv = 1.0 / std::sqrt(n2);
  for (int a = 0; a < 4; ++a) q[a] = float(q[a] * inv);
  return true;
}

// Stage 1: the vertex element has the 3DGS properties, all scalar; returns the SH degree.
Result<int> check_3dgs_schema(const std::string& file, const ply::Element& vertex) {
  for (const auto& p : vertex.properties)
    if (p.is_list)
      return fail(file, ": header line ", p.header_line, ": vertex property '", p.name,
                  "' is a list; 3DGS vertices have scalar properties only");
  std::vector<std::string> missing;
  for (const char* name : {"x", "y", "z", "f_dc_0", "f_dc_1", "f_dc_2", "opacity", "scale_0", "scale_1",
                           "scale_2", "rot_0", "rot_1", "rot_2", "rot_3"})
    if (vertex.find(name) < 0) missing.push_back(name);
  if (!missing.empty())
    return fail(file, ": vertex properties missing: ", join(missing), "; not a 3DGS PLY");
  auto rest = count_f_rest(file, vertex);
  if (!rest) return rest.error();
  for (int d = 0; d <= 3; ++d)
    if (3 * (sh_coeff_count(d) - 1) == *rest) return d;
  return fail(file, ": ", *rest, " f_rest properties do not match an SH degree 0..3 (0, 9, 24 or 45)");
}

// Where a vertex property goes in the scene: base pointer and stride (in floats) per vertex.
struct Target {
  size_t property;
  float* base;
  size_t stride;
};
struct PropertyMap {
  std::vector<Target> targets;
  std::vector<bool> used;  // per vertex property: read into the scene
};

// Stage 2: maps each 3DGS property of the vertex element onto the (already sized) scene's arrays.
PropertyMap map_3dgs_properties(const ply::Element& vertex, SplatScene& scene) {
  const int K = scene.sh_per_channel();
  PropertyMap m;
  m.used.assign(vertex.properties.size(), false);
  // Offsets, not pointers: with 0 vertices the arrays are empty and data() + offset would offset a
  // null pointer (undefined; found by fuzz_ply).
  auto map_to = [&](const std::string& name, std::vector<float>& array, size_t offset, size_t stride) {
    const int p = vertex.find(name);
    if (p < 0) return;
    m.targets.push_back({size_t(p), array.empty() ? nullptr : array.data() + offset, stride});
    m.used[size_t(p)] = true;
  };
  for (int a = 0; a < 3; ++a) {
    map_to(std::string(1, char('x' + a)), scene.positions, size_t(a), 3);
    map_to("scale_" + std::to_string(a), scene.log_scales, size_t(a), 3);
    map_to("f_dc_" + std::to_string(a), scene.sh, size_t(a * K), size_t(3 * K));
  }
  for (int a = 0; a < 4; ++a) map_to("rot_" + std::to_string(a), scene.rotations, size_t(a), 4);
  map_to("opacity", scene.opacity_logits, 0, 1);
  for (int r = 0; r < 3 * (K - 1); ++r) {
    const int c = r / (K - 1), k = 1 + r % (K - 1);
    map_to("f_rest_" + std::to_string(r), scene.sh, size_t(c * K + k), size_t(3 * K));
  }
  return m;
}

// Stage 3: what the read keeps and what it leaves (for `info` and the log).
PlyReadInfo describe_3dgs_read(const ply::Header& h, int vi, const PropertyMap& map) {
  const ply::Element& vertex = h.elements[size_t(vi)];
  PlyReadInfo info;
  info.format = ply::encoding_name(h.encoding);
  info.layout = "3dgs";
  for (size_t p = 0; p < vertex.properties.size(); ++p) {
    const std::string& name = vertex.properties[p].name;
    if (name == "nx" || name == "ny" || name == "nz") info.has_normals = true;
    else if (!map.used[p]) info.ignored_properties.push_back(name);
  }
  for (size_t e = 0; e < h.elements.size(); ++e)
    if (int(e) != vi)
      info.skipped_elements.push_back(h.elements[e].name + " (" + std::to_string(h.elements[e].count) + " rows)");
  return info;
}

// Stage 4: the vertex rows, ASCII or binary, into the scene. A non-finite value or a zero
// quaternion is an error naming the vertex (and the property).
Status read_3dgs_rows(const std::string& file, ply::Encoding encoding, const ply::Element& vertex,
                      const std::vector<Target>& targets, ply::DataReader& reader, SplatScene& scene) {
  auto not_finite = [&](const Target& t, uint64_t row, float v) -> Status {
    return fail(file, ": vertex ", row, ": property '", vertex.properties[t.property].name, "' is ",
                std::isnan(v) ? "NaN" : (v > 0 ? "infinite (+inf" : "infinite (-inf"), std::isnan(v) ? "" : ")");
  };
  auto finish_row = [&](uint64_t row) -> Status {
    if (!normalise_quaternion(&scene.rotations[4 * row]))
      return fail(file, ": vertex ", row, ": rotation quaternion (rot_0..rot_3) is zero");
    return ok_status();
  };
  if (encoding == ply::Encoding::ascii) {
    return reader.read_element(vertex, [&](uint64_t row, const double* values) -> Status {
      for (const Target& t : targets) {
        const float v = float(values[t.property]);
        if (!std::isfinite(v)) return not_finite(t, row, v);
        t.base[row * t.stride] = v;
      }
      return finish_row(row);
    });
  }
  // Binary: decode straight from the records (native-order float32 is a plain copy).
  const bool swap = reader.swaps_bytes();
  return reader.read_raw(vertex, [&](const char* records, size_t count, uint64_t first_row) -> Status {
    for (size_t j = 0; j < count; ++j) {
      const char* rec = records + j * vertex.record_size;
      const uint64_t row = first_row + j;
      for (const Target& t : targets) {
        const ply::Property& p = vertex.properties[t.property];
        float v;
        if (p.type == ply::Type::f32 && !swap) std::memcpy(&v, rec + p.offset, 4);
        else v = float(ply::decode(p.type, rec + p.offset, swap));
        if (!std::isfinite(v)) return not_finite(t, row, v);
        t.base[row * t.stride] = v;
      }
      if (!normalise_quaternion(&scene.rotations[4 * row])) return finish_row(row);
    }
    return ok_status();
  });
}

void log_dropped(const std::string& file, const PlyReadInfo& info) {
  if (info.ignored_properties.empty() && info.skipped_elements.empty()) return;
  std::string msg = file + ":";
  if (!info.ignored_properties.empty())
    msg += " dropped " + std::to_string(info.ignored_properties.size()) + " non-3DGS vertex properties (" +
           join(info.ignored_properties) + ")";
  if (!info.skipped_elements.empty())
    msg += std::string(info.ignored_properties.empty() ? "" : ";") + " skipped elements " + join(info.skipped_elements);
  log::info(msg);
}

Result<SplatScene> read_3dgs(const std::string& file, const ply::Header& h, ply::DataReader& reader,
                             PlyReadInfo* info) {
  const int vi = h.find("vertex");
  const ply::Element& vertex = h.elements[size_t(vi)];
  auto degree = check_3dgs_schema(file, vertex);
  if (!degree) return degree.error();
  SplatScene scene;
  scene.resize(size_t(vertex.count), *degree);  // the count is bounded by the file size in parse_header
  const PropertyMap map = map_3dgs_properties(vertex, scene);
  PlyReadInfo read_info = describe_3dgs_read(h, vi, map);
  // Elements before the vertices are skipped; those after are never reached.
  for (int e = 0; e < vi; ++e)
    if (Status s = reader.skip_element(h.elements[size_t(e)]); !s) return s.error();
  if (Status s = read_3dgs_rows(file, h.encoding, vertex, map.targets, reader, scene); !s) return s.error();
  log_dropped(file, read_info);
  if (info) *info = std::move(read_info);
  return scene;
}

}  // namespace

Result<SplatScene> read_splat_ply(const std::filesystem::path& path, PlyReadInfo* info) {
  const std::string file = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(file, ": cannot open file");
  std::error_code ec;
  const uint64_t file_size = std::filesystem::file_size(path, ec);
  if (ec) return fail(file, ": cannot read file size: ", ec.message());
  auto header = ply::parse_header(file, in, file_size);
  if (!header) return header.error();
  const ply::Header& h = *header;
  if (h.find("vertex") < 0) return fail(file, ": PLY header declares no 'element vertex'");
  ply::DataReader reader(file, in, h);
  if (ply::is_compressed(h)) return ply::read_compressed(file, h, reader, info);
  return read_3dgs(file, h, reader, info);
}

Status write_splat_ply(const std::filesystem::path& path, const SplatScene& scene) {
  if (!scene.consistent())
    return fail(path.string(), ": cannot write: the scene's arrays do not match its size and SH degree");
  const size_t n = scene.size();
  const int K = scene.sh_per_channel();
  const int rest = 3 * (K - 1);
  std::ostringstream header;
  header << "ply\nformat binary_little_endian 1.0\nelement vertex " << n << "\n";
  for (const char* name : {"x", "y", "z", "nx", "ny", "nz", "f_dc_0", "f_dc_1", "f_dc_2"})
    header << "property float " << name << "\n";
  for (int r = 0; r < rest; ++r) header << "property float f_rest_" << r << "\n";
  header << "property float opacity\n";
  for (int a = 0; a < 3; ++a) header << "property float scale_" << a << "\n";
  for (int a = 0; a < 4; ++a) header << "property float rot_" << a << "\n";
  header << "end_header\n";

  return write_file_atomic(path, [&](std::ostream& out) -> Status {
    const std::string h = header.str();
    out.write(h.data(), std::streamsize(h.size()));
    const size_t record = size_t(6 + 3 + rest + 1 + 3 + 4);
    // A block of records at a time keeps the write calls few.
    constexpr size_t kBlock = 4096;
    std::vector<float> buf(record * kBlock);
    for (size_t first = 0; first < n; first += kBlock) {
      const size_t count = std::min(kBlock, n - first);
      for (size_t j = 0; j < count; ++j) {
        const size_t i = first + j;
        float* rec = &buf[j * record];
        size_t o = 0;
        for (int a = 0; a < 3; ++a) rec[o++] = scene.positions[3 * i + a];
        for (int a = 0; a < 3; ++a) rec[o++] = 0.f;
        const float* sh = scene.sh_of(i);
        for (int c = 0; c < 3; ++c) rec[o++] = sh[c * K];
        for (int c = 0; c < 3; ++c)
          for (int k = 1; k < K; ++k) rec[o++] = sh[c * K + k];
        rec[o++] = scene.opacity_logits[i];
        for (int a = 0; a < 3; ++a) rec[o++] = scene.log_scales[3 * i + a];
        for (int a = 0; a < 4; ++a) rec[o++] = scene.rotations[4 * i + a];
      }
      static_assert(std::endian::native == std::endian::little, "writer assumes a little-endian host");
      out.write(reinterpret_cast<const char*>(buf.data()), std::streamsize(count * record * sizeof(float)));
    }
    return ok_status();
  });
}

}  // namespace cine
