#include "cine/ply.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "cine/atomic_file.h"
#include "cine/log.h"

namespace cine {
namespace {

enum class PlyType { i8, u8, i16, u16, i32, u32, f32, f64 };

Result<PlyType> parse_type(const std::string& s) {
  static const std::map<std::string, PlyType> table = {
      {"char", PlyType::i8},    {"int8", PlyType::i8},     {"uchar", PlyType::u8},   {"uint8", PlyType::u8},
      {"short", PlyType::i16},  {"int16", PlyType::i16},   {"ushort", PlyType::u16}, {"uint16", PlyType::u16},
      {"int", PlyType::i32},    {"int32", PlyType::i32},   {"uint", PlyType::u32},   {"uint32", PlyType::u32},
      {"float", PlyType::f32},  {"float32", PlyType::f32}, {"double", PlyType::f64}, {"float64", PlyType::f64}};
  auto it = table.find(s);
  if (it == table.end()) return Error{"unknown property type '" + s + "'"};
  return it->second;
}

int type_size(PlyType t) {
  switch (t) {
    case PlyType::i8: case PlyType::u8: return 1;
    case PlyType::i16: case PlyType::u16: return 2;
    case PlyType::i32: case PlyType::u32: case PlyType::f32: return 4;
    case PlyType::f64: return 8;
  }
  return 0;
}

struct Property {
  std::string name;
  PlyType type;
  size_t offset = 0;  // byte offset inside a binary vertex record
};

struct Header {
  std::string format;
  uint64_t vertex_count = 0;
  std::vector<Property> vertex_props;
  size_t record_size = 0;
  size_t data_offset = 0;
};

// Reads one binary value of type t at p (in file byte order) as double.
double read_binary(const char* p, PlyType t, bool swap) {
  unsigned char b[8];
  const int n = type_size(t);
  std::memcpy(b, p, n);
  if (swap) std::reverse(b, b + n);
  switch (t) {
    case PlyType::i8: { int8_t v; std::memcpy(&v, b, 1); return v; }
    case PlyType::u8: { uint8_t v; std::memcpy(&v, b, 1); return v; }
    case PlyType::i16: { int16_t v; std::memcpy(&v, b, 2); return v; }
    case PlyType::u16: { uint16_t v; std::memcpy(&v, b, 2); return v; }
    case PlyType::i32: { int32_t v; std::memcpy(&v, b, 4); return v; }
    case PlyType::u32: { uint32_t v; std::memcpy(&v, b, 4); return v; }
    case PlyType::f32: { float v; std::memcpy(&v, b, 4); return v; }
    case PlyType::f64: { double v; std::memcpy(&v, b, 8); return v; }
  }
  return 0;
}

Result<Header> parse_header(const std::string& file, std::istream& in) {
  Header h;
  std::string line;
  if (!std::getline(in, line) || (line != "ply" && line != "ply\r")) return fail(file, ": not a PLY file (first line is not 'ply')");
  bool in_vertex = false, seen_vertex = false;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    if (word == "end_header") {
      h.data_offset = size_t(in.tellg());
      if (h.format.empty()) return fail(file, ": header has no 'format' line");
      if (!seen_vertex) return fail(file, ": header declares no 'element vertex'");
      return h;
    }
    if (word == "format") {
      ls >> h.format;
      if (h.format != "ascii" && h.format != "binary_little_endian" && h.format != "binary_big_endian")
        return fail(file, ": header line ", line_no, ": unknown format '", h.format, "'");
    } else if (word == "element") {
      std::string name;
      ls >> name;
      in_vertex = name == "vertex";
      if (in_vertex) {
        if (seen_vertex) return fail(file, ": header line ", line_no, ": second 'element vertex'");
        seen_vertex = true;
        std::string count;
        ls >> count;
        auto [ptr, ec] = std::from_chars(count.data(), count.data() + count.size(), h.vertex_count);
        if (ec != std::errc() || ptr != count.data() + count.size())
          return fail(file, ": header line ", line_no, ": vertex count '", count, "' is not a number");
      } else if (seen_vertex) {
        // Elements after the vertices are fine; before them we would have to skip their data.
      } else {
        return fail(file, ": header line ", line_no, ": element '", name, "' before 'vertex' is not supported");
      }
    } else if (word == "property") {
      std::string type;
      ls >> type;
      if (!in_vertex) continue;
      if (type == "list") return fail(file, ": header line ", line_no, ": list properties on vertices are not supported");
      auto t = parse_type(type);
      if (!t) return fail(file, ": header line ", line_no, ": ", t.message());
      Property p{"", *t, h.record_size};
      ls >> p.name;
      h.record_size += type_size(*t);
      h.vertex_props.push_back(p);
    } else if (word == "comment" || word == "obj_info" || word.empty()) {
    } else {
      return fail(file, ": header line ", line_no, ": unexpected '", word, "'");
    }
  }
  return fail(file, ": header is not terminated by 'end_header'");
}

}  // namespace

Result<SplatScene> read_splat_ply(const std::filesystem::path& path, PlyReadInfo* info) {
  const std::string file = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(file, ": cannot open file");
  auto header = parse_header(file, in);
  if (!header) return header.error();
  const Header& h = *header;

  std::map<std::string, int> index;
  for (size_t i = 0; i < h.vertex_props.size(); ++i) index[h.vertex_props[i].name] = int(i);
  auto need = [&](const std::string& name) { return index.count(name) != 0; };
  for (const char* name : {"x", "y", "z", "f_dc_0", "f_dc_1", "f_dc_2", "opacity", "scale_0", "scale_1",
                           "scale_2", "rot_0", "rot_1", "rot_2", "rot_3"})
    if (!need(name)) return fail(file, ": vertex property '", name, "' is missing; not a 3DGS PLY");
  int rest = 0;
  while (need("f_rest_" + std::to_string(rest))) ++rest;
  int degree = -1;
  for (int d = 0; d <= 3; ++d)
    if (3 * (sh_coeff_count(d) - 1) == rest) degree = d;
  if (degree < 0) return fail(file, ": ", rest, " f_rest properties do not match SH degree 0..3 (0, 9, 24 or 45)");

  // Bound the allocation by what the file can hold before allocating.
  const uint64_t file_size = std::filesystem::file_size(path);
  const uint64_t min_record = h.format == "ascii" ? 2 * h.vertex_props.size() : h.record_size;
  if (h.vertex_count > (file_size - std::min<uint64_t>(file_size, h.data_offset)) / std::max<uint64_t>(1, min_record))
    return fail(file, ": header promises ", h.vertex_count, " vertices but the file holds at most ",
                (file_size - h.data_offset) / std::max<uint64_t>(1, min_record));

  const size_t n = size_t(h.vertex_count);
  const int K = sh_coeff_count(degree);
  SplatScene scene;
  scene.resize(n, degree);

  // Where each property goes: a pointer into the scene arrays per vertex, by stride.
  struct Target { float* base; size_t stride; };
  std::vector<Target> targets(h.vertex_props.size(), Target{nullptr, 0});
  auto map_to = [&](const std::string& name, float* base, size_t stride) {
    auto it = index.find(name);
    if (it != index.end()) targets[it->second] = {base, stride};
  };
  for (int a = 0; a < 3; ++a) {
    map_to(std::string(1, char('x' + a)), scene.positions.data() + a, 3);
    map_to("scale_" + std::to_string(a), scene.log_scales.data() + a, 3);
    map_to("f_dc_" + std::to_string(a), scene.sh.data() + a * K, size_t(3 * K));
  }
  for (int a = 0; a < 4; ++a) map_to("rot_" + std::to_string(a), scene.rotations.data() + a, 4);
  map_to("opacity", scene.opacity_logits.data(), 1);
  for (int r = 0; r < rest; ++r) {
    const int c = r / (K - 1), k = 1 + r % (K - 1);
    map_to("f_rest_" + std::to_string(r), scene.sh.data() + c * K + k, size_t(3 * K));
  }
  std::vector<std::string> ignored;
  for (size_t p = 0; p < h.vertex_props.size(); ++p) {
    const std::string& name = h.vertex_props[p].name;
    if (!targets[p].base && name != "nx" && name != "ny" && name != "nz") ignored.push_back(name);
  }

  if (h.format == "ascii") {
    in.seekg(std::streamoff(h.data_offset));
    std::string tok;
    for (size_t i = 0; i < n; ++i)
      for (size_t p = 0; p < h.vertex_props.size(); ++p) {
        if (!(in >> tok)) return fail(file, ": vertex ", i, ": file ends before property '", h.vertex_props[p].name, "'");
        char* end = nullptr;
        const double v = std::strtod(tok.c_str(), &end);
        if (end == tok.c_str() || *end) return fail(file, ": vertex ", i, ": property '", h.vertex_props[p].name, "' is '", tok, "', expected a number");
        if (targets[p].base) targets[p].base[i * targets[p].stride] = float(v);
      }
  } else {
    const bool swap = (h.format == "binary_big_endian") != (std::endian::native == std::endian::big);
    std::vector<char> buf(h.record_size * std::min<size_t>(n, 65536));
    in.seekg(std::streamoff(h.data_offset));
    for (size_t first = 0; first < n;) {
      const size_t count = std::min<size_t>(n - first, 65536);
      in.read(buf.data(), std::streamsize(count * h.record_size));
      if (size_t(in.gcount()) != count * h.record_size)
        return fail(file, ": byte ", h.data_offset + first * h.record_size + size_t(in.gcount()),
                    ": file is truncated (", n, " vertices of ", h.record_size, " bytes expected)");
      for (size_t j = 0; j < count; ++j) {
        const char* rec = buf.data() + j * h.record_size;
        for (size_t p = 0; p < h.vertex_props.size(); ++p)
          if (targets[p].base)
            targets[p].base[(first + j) * targets[p].stride] =
                float(read_binary(rec + h.vertex_props[p].offset, h.vertex_props[p].type, swap));
      }
      first += count;
    }
  }

  for (size_t i = 0; i < n; ++i) {
    float* q = &scene.rotations[4 * i];
    const float norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (!(norm > 1e-12f) || !std::isfinite(norm)) return fail(file, ": vertex ", i, ": rotation quaternion is zero or not finite");
    for (int a = 0; a < 4; ++a) q[a] /= norm;
  }
  for (float v : scene.positions)
    if (!std::isfinite(v)) return fail(file, ": a vertex position is NaN or infinite");

  if (!ignored.empty()) {
    std::string list;
    for (auto& s : ignored) list += (list.empty() ? "" : ", ") + s;
    log::info(file + ": ignored " + std::to_string(ignored.size()) + " non-3DGS vertex properties (" + list + ")");
  }
  if (info) *info = PlyReadInfo{h.format, ignored};
  return scene;
}

Status write_splat_ply(const std::filesystem::path& path, const SplatScene& scene) {
  assert(scene.consistent());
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
    std::vector<float> rec(size_t(6 + 3 + rest + 1 + 3 + 4));
    for (size_t i = 0; i < n; ++i) {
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
      static_assert(std::endian::native == std::endian::little, "writer assumes a little-endian host");
      out.write(reinterpret_cast<const char*>(rec.data()), std::streamsize(rec.size() * sizeof(float)));
    }
    return ok_status();
  });
}

}  // namespace cine
