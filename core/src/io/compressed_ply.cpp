#include "io/compressed_ply.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "cine/log.h"
#include "cine/sh.h"

namespace cine::ply {
namespace {

constexpr size_t kChunkSize = 256;            // splats per chunk

constexpr std::array<const char*, 12> kChunkGeometry = {
    "min_x", "min_y", "min_z", "max_x", "max_y", "max_z",
    "min_scale_x", "min_scale_y", "min_scale_z", "max_scale_x", "max_scale_y", "max_scale_z"};
constexpr std::array<const char*, 6> kChunkColour = {"min_r", "min_g", "min_b", "max_r", "max_g", "max_b"};
constexpr std::array<const char*, 4> kPacked = {"packed_position", "packed_rotation", "packed_scale", "packed_color"};

// The low `bits` bits of v as a fraction of their maximum, in [0, 1].
double unorm(uint32_t v, int bits) {
  const uint32_t max = (1u << bits) - 1u;
  return double(v & max) / double(max);
}
double lerp(double a, double b, double t) { return a * (1.0 - t) + b * t; }

}  // namespace

bool is_compressed(const Header& header) {
  const int c = header.find("chunk"), v = header.find("vertex");
  if (c < 0 || v < 0) return false;
  for (const char* name : kPacked)
    if (header.elements[size_t(v)].find(name) < 0) return false;
  return true;
}

namespace {

// Which columns hold what, checked against the header before any data is read.
struct CompressedSchema {
  const Element* chunk = nullptr;
  const Element* vertex = nullptr;
  const Element* sh = nullptr;             // optional higher-order SH, one row per splat
  std::vector<int> geometry_cols, colour_cols, packed_cols, rest_cols;
  bool has_colour_bounds = false;
  int degree = 0;
};

using ChunkBounds = std::array<float, 18>;  // geometry 0..11 (kChunkGeometry), colour 12..17

// Stage 1: the schema. Every property has the type the format gives it, the chunks come first and
// are enough for the splats, the sh element (if any) has a degree's worth of f_rest and a row per splat.
Result<CompressedSchema> check_compressed_schema(const std::string& file, const Header& h) {
  CompressedSchema s;
  s.chunk = &h.elements[size_t(h.find("chunk"))];
  s.vertex = &h.elements[size_t(h.find("vertex"))];
  const int sh_index = h.find("sh");
  s.sh = sh_index >= 0 ? &h.elements[size_t(sh_index)] : nullptr;
  const Element& chunk = *s.chunk;
  const Element& vertex = *s.vertex;
  for (const char* name : kChunkGeometry) {
    const int p = chunk.find(name);
    if (p < 0) return fail(file, ": compressed PLY: element 'chunk' lacks property '", name, "'");
    s.geometry_cols.push_back(p);
  }
  for (const char* name : kChunkColour) s.colour_cols.push_back(chunk.find(name));
  s.has_colour_bounds = std::all_of(s.colour_cols.begin(), s.colour_cols.end(), [](int p) { return p >= 0; });
  for (const char* name : kPacked) {
    s.packed_cols.push_back(vertex.find(name));
    const Property& p = vertex.properties[size_t(s.packed_cols.back())];
    if (p.is_list || p.type != Type::u32)
      return fail(file, ": header line ", p.header_line, ": compressed PLY: vertex property '", name,
                  "' is ", p.is_list ? "a list" : type_name(p.type), ", expected uint");
  }
  for (const Property& p : chunk.properties)
    if (p.is_list || (p.type != Type::f32 && p.type != Type::f64))
      return fail(file, ": header line ", p.header_line, ": compressed PLY: chunk property '", p.name,
                  "' is ", p.is_list ? "a list" : type_name(p.type), ", expected float");
  for (const Element* e : {s.chunk, s.vertex, s.sh})
    if (e && e->has_list) return fail(file, ": compressed PLY: element '", e->name, "' has list properties");
  if (h.find("chunk") > h.find("vertex"))
    return fail(file, ": compressed PLY: element 'chunk' must come before element 'vertex'");
  if (chunk.count * kChunkSize < vertex.count)
    return fail(file, ": compressed PLY: ", chunk.count, " chunks of ", kChunkSize, " cannot hold ", vertex.count, " splats");
  if (!s.sh) return s;
  for (int r = 0;; ++r) {
    const int p = s.sh->find("f_rest_" + std::to_string(r));
    if (p < 0) break;
    s.rest_cols.push_back(p);
  }
  for (const Property& p : s.sh->properties)
    if (p.is_list || p.type != Type::u8)
      return fail(file, ": header line ", p.header_line, ": compressed PLY: sh property '", p.name, "' is ",
                  p.is_list ? "a list" : type_name(p.type), ", expected uchar");
  s.degree = -1;
  for (int d = 0; d <= 3; ++d)
    if (3 * (sh_coeff_count(d) - 1) == int(s.rest_cols.size())) s.degree = d;
  if (s.degree < 0)
    return fail(file, ": compressed PLY: element 'sh' has ", s.rest_cols.size(), " f_rest properties (expected 0, 9, 24 or 45)");
  if (s.sh->count != vertex.count)
    return fail(file, ": compressed PLY: element 'sh' has ", s.sh->count, " rows but there are ", vertex.count, " splats");
  return s;
}

// Stage 2: one chunk row's bounds (colour bounds default to [0, 1]); all must be finite.
Status decode_chunk(const std::string& file, const CompressedSchema& s, uint64_t row, const double* v, ChunkBounds& c) {
  for (size_t k = 0; k < 12; ++k) c[k] = float(v[s.geometry_cols[k]]);
  for (size_t k = 0; k < 6; ++k) c[12 + k] = s.has_colour_bounds ? float(v[s.colour_cols[k]]) : float(k < 3 ? 0 : 1);
  for (float x : c)
    if (!std::isfinite(x)) return fail(file, ": compressed PLY: chunk ", row, " has a bound that is not finite");
  return ok_status();
}

// Stage 3: one packed splat, decoded within its chunk's bounds into row `row` of the scene.
void decode_splat(const CompressedSchema& s, const ChunkBounds& c, const double* v, uint64_t row, SplatScene& scene) {
  const int K = scene.sh_per_channel();
  const uint32_t pos = uint32_t(v[s.packed_cols[0]]), rot = uint32_t(v[s.packed_cols[1]]);
  const uint32_t scl = uint32_t(v[s.packed_cols[2]]), col = uint32_t(v[s.packed_cols[3]]);
  // Position and log-scale: 11-10-11 bits (x in the top bits), lerped within the chunk's bounds.
  const double pf[3] = {unorm(pos >> 21, 11), unorm(pos >> 11, 10), unorm(pos, 11)};
  const double sf[3] = {unorm(scl >> 21, 11), unorm(scl >> 11, 10), unorm(scl, 11)};
  for (int a = 0; a < 3; ++a) {
    scene.positions[3 * row + a] = float(lerp(c[a], c[3 + a], pf[a]));
    scene.log_scales[3 * row + a] = float(lerp(c[6 + a], c[9 + a], sf[a]));
  }
  // Rotation: the top 2 bits say which of rot_0..rot_3 (w x y z) is largest and omitted; the
  // other three follow in order, 10 bits each, in [-1/sqrt2, 1/sqrt2].
  const int largest = int(rot >> 30);
  const double a0 = (unorm(rot >> 20, 10) - 0.5) * std::sqrt(2.0);
  const double a1 = (unorm(rot >> 10, 10) - 0.5) * std::sqrt(2.0);
  const double a2 = (unorm(rot, 10) - 0.5) * std::sqrt(2.0);
  const double m = std::sqrt(std::max(0.0, 1.0 - (a0 * a0 + a1 * a1 + a2 * a2)));
  const double small[3] = {a0, a1, a2};
  double q[4];
  for (int k = 0, j = 0; k < 4; ++k) q[k] = k == largest ? m : small[j++];
  const double qn = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (int k = 0; k < 4; ++k) scene.rotations[4 * row + k] = float(q[k] / qn);
  // Colour 8-8-8 lerped within the chunk's colour bounds, then opacity 8 bits (activated).
  float* sh = scene.sh_of(row);
  for (int ch = 0; ch < 3; ++ch) {
    const double colour = lerp(c[12 + ch], c[15 + ch], unorm(col >> (24 - 8 * ch), 8));
    sh[ch * K] = float((colour - 0.5) / kShC0Double);
  }
  const double alpha = std::clamp(unorm(col, 8), 1e-6, 1.0 - 1e-6);
  scene.opacity_logits[row] = float(std::log(alpha / (1.0 - alpha)));
}

// Stage 4: one sh row, 8-bit f_rest values mapped back to [-4, 4).
void decode_sh(const CompressedSchema& s, const double* v, uint64_t row, SplatScene& scene) {
  const int K = scene.sh_per_channel();
  float* sh = scene.sh_of(row);
  for (size_t r = 0; r < s.rest_cols.size(); ++r) {
    const int ch = int(r) / (K - 1), k = 1 + int(r) % (K - 1);
    sh[ch * K + k] = float((v[s.rest_cols[r]] / 256.0 - 0.5) * 8.0);
  }
}

}  // namespace

Result<SplatScene> read_compressed(const std::string& file, const Header& h, DataReader& reader, PlyReadInfo* info) {
  auto schema = check_compressed_schema(file, h);
  if (!schema) return schema.error();
  const CompressedSchema& s = *schema;
  SplatScene scene;
  scene.resize(size_t(s.vertex->count), s.degree);          // bounded by the file size in parse_header
  std::vector<ChunkBounds> chunks(size_t(s.chunk->count));  // likewise
  PlyReadInfo read_info;
  read_info.format = encoding_name(h.encoding);
  read_info.layout = "compressed";

  // Elements in file order: chunks before the splats that use them (checked in the schema).
  for (const Element& e : h.elements) {
    Status st = ok_status();
    if (&e == s.chunk) {
      st = reader.read_element(e, [&](uint64_t row, const double* v) { return decode_chunk(file, s, row, v, chunks[row]); });
    } else if (&e == s.vertex) {
      st = reader.read_element(e, [&](uint64_t row, const double* v) -> Status {
        decode_splat(s, chunks[row / kChunkSize], v, row, scene);
        return ok_status();
      });
    } else if (&e == s.sh) {
      st = reader.read_element(e, [&](uint64_t row, const double* v) -> Status {
        decode_sh(s, v, row, scene);
        return ok_status();
      });
    } else {
      read_info.skipped_elements.push_back(e.name + " (" + std::to_string(e.count) + " rows)");
      st = reader.skip_element(e);
    }
    if (!st) return st.error();
  }
  for (size_t p = 0; p < s.vertex->properties.size(); ++p)
    if (std::find(s.packed_cols.begin(), s.packed_cols.end(), int(p)) == s.packed_cols.end())
      read_info.ignored_properties.push_back(s.vertex->properties[p].name);
  if (!read_info.ignored_properties.empty())
    log::info(file + ": compressed PLY: dropped " + std::to_string(read_info.ignored_properties.size()) +
              " unknown vertex properties");
  if (info) *info = std::move(read_info);
  return scene;
}

}  // namespace cine::ply
