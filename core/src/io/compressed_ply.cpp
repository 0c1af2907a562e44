#include "io/compressed_ply.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "cine/log.h"

namespace cine::ply {
namespace {

constexpr size_t kChunkSize = 256;            // splats per chunk
constexpr double kShC0 = 0.28209479177387814;  // DC SH basis constant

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

Result<SplatScene> read_compressed(const std::string& file, const Header& h, DataReader& reader, PlyReadInfo* info) {
  const Element& chunk = h.elements[size_t(h.find("chunk"))];
  const Element& vertex = h.elements[size_t(h.find("vertex"))];
  const int sh_index = h.find("sh");
  const Element* sh_element = sh_index >= 0 ? &h.elements[size_t(sh_index)] : nullptr;

  // Schema checks, before any data is read.
  std::vector<int> geometry_cols, colour_cols, packed_cols;
  for (const char* name : kChunkGeometry) {
    const int p = chunk.find(name);
    if (p < 0) return fail(file, ": compressed PLY: element 'chunk' lacks property '", name, "'");
    geometry_cols.push_back(p);
  }
  for (const char* name : kChunkColour) colour_cols.push_back(chunk.find(name));
  const bool has_colour_bounds = std::all_of(colour_cols.begin(), colour_cols.end(), [](int p) { return p >= 0; });
  for (const char* name : kPacked) {
    packed_cols.push_back(vertex.find(name));
    const Property& p = vertex.properties[size_t(packed_cols.back())];
    if (p.is_list || p.type != Type::u32)
      return fail(file, ": header line ", p.header_line, ": compressed PLY: vertex property '", name,
                  "' is ", p.is_list ? "a list" : type_name(p.type), ", expected uint");
  }
  for (const Property& p : chunk.properties)
    if (p.is_list || (p.type != Type::f32 && p.type != Type::f64))
      return fail(file, ": header line ", p.header_line, ": compressed PLY: chunk property '", p.name,
                  "' is ", p.is_list ? "a list" : type_name(p.type), ", expected float");
  for (const Element* e : {&chunk, &vertex, sh_element})
    if (e && e->has_list) return fail(file, ": compressed PLY: element '", e->name, "' has list properties");
  if (h.find("chunk") > h.find("vertex"))
    return fail(file, ": compressed PLY: element 'chunk' must come before element 'vertex'");
  if (chunk.count * kChunkSize < vertex.count)
    return fail(file, ": compressed PLY: ", chunk.count, " chunks of ", kChunkSize, " cannot hold ", vertex.count, " splats");
  int degree = 0;
  std::vector<int> rest_cols;
  if (sh_element) {
    for (int r = 0;; ++r) {
      const int p = sh_element->find("f_rest_" + std::to_string(r));
      if (p < 0) break;
      rest_cols.push_back(p);
    }
    for (const Property& p : sh_element->properties)
      if (p.is_list || p.type != Type::u8)
        return fail(file, ": header line ", p.header_line, ": compressed PLY: sh property '", p.name, "' is ",
                    p.is_list ? "a list" : type_name(p.type), ", expected uchar");
    degree = -1;
    for (int d = 0; d <= 3; ++d)
      if (3 * (sh_coeff_count(d) - 1) == int(rest_cols.size())) degree = d;
    if (degree < 0)
      return fail(file, ": compressed PLY: element 'sh' has ", rest_cols.size(), " f_rest properties (expected 0, 9, 24 or 45)");
    if (sh_element->count != vertex.count)
      return fail(file, ": compressed PLY: element 'sh' has ", sh_element->count, " rows but there are ", vertex.count, " splats");
  }

  const size_t n = size_t(vertex.count);
  const int K = sh_coeff_count(degree);
  SplatScene scene;
  scene.resize(n, degree);
  std::vector<std::array<float, 18>> chunks(size_t(chunk.count));  // geometry 0..11, colour 12..17
  PlyReadInfo read_info;
  read_info.format = encoding_name(h.encoding);
  read_info.layout = "compressed";

  for (const Element& e : h.elements) {
    Status s = ok_status();
    if (&e == &chunk) {
      s = reader.read_element(e, [&](uint64_t row, const double* v) -> Status {
        auto& c = chunks[row];
        for (size_t k = 0; k < 12; ++k) c[k] = float(v[geometry_cols[k]]);
        for (size_t k = 0; k < 6; ++k) c[12 + k] = has_colour_bounds ? float(v[colour_cols[k]]) : float(k < 3 ? 0 : 1);
        for (float x : c)
          if (!std::isfinite(x)) return fail(file, ": compressed PLY: chunk ", row, " has a bound that is not finite");
        return ok_status();
      });
    } else if (&e == &vertex) {
      s = reader.read_element(e, [&](uint64_t row, const double* v) -> Status {
        const auto& c = chunks[row / kChunkSize];
        const uint32_t pos = uint32_t(v[packed_cols[0]]), rot = uint32_t(v[packed_cols[1]]);
        const uint32_t scl = uint32_t(v[packed_cols[2]]), col = uint32_t(v[packed_cols[3]]);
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
          sh[ch * K] = float((colour - 0.5) / kShC0);
        }
        const double alpha = std::clamp(unorm(col, 8), 1e-6, 1.0 - 1e-6);
        scene.opacity_logits[row] = float(std::log(alpha / (1.0 - alpha)));
        return ok_status();
      });
    } else if (&e == sh_element) {
      s = reader.read_element(e, [&](uint64_t row, const double* v) -> Status {
        float* sh = scene.sh_of(row);
        for (size_t r = 0; r < rest_cols.size(); ++r) {
          const int ch = int(r) / (K - 1), k = 1 + int(r) % (K - 1);
          sh[ch * K + k] = float((v[rest_cols[r]] / 256.0 - 0.5) * 8.0);
        }
        return ok_status();
      });
    } else {
      read_info.skipped_elements.push_back(e.name + " (" + std::to_string(e.count) + " rows)");
      s = reader.skip_element(e);
    }
    if (!s) return s.error();
  }
  for (size_t p = 0; p < vertex.properties.size(); ++p)
    if (std::find(packed_cols.begin(), packed_cols.end(), int(p)) == packed_cols.end())
      read_info.ignored_properties.push_back(vertex.properties[p].name);
  if (!read_info.ignored_properties.empty())
    log::info(file + ": compressed PLY: dropped " + std::to_string(read_info.ignored_properties.size()) +
              " unknown vertex properties");
  if (info) *info = std::move(read_info);
  return scene;
}

}  // namespace cine::ply
