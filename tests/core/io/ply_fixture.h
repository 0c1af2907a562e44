#pragma once
// Test-only PLY writing in layouts our writer never produces (ASCII, big-endian, doubles, shuffled
// property order, extra properties and elements), to check the reader against known values.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "cine/io/splat_io.h"
#include "cine/scene.h"

namespace cine::test {

// A small scene with varied, exactly representable-in-float values.
inline SplatScene random_scene(size_t n, int degree, uint32_t seed = 7) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-2.f, 2.f);
  SplatScene s;
  s.resize(n, degree);
  for (auto& v : s.positions) v = u(rng);
  for (auto& v : s.log_scales) v = u(rng) - 3.f;
  for (auto& v : s.opacity_logits) v = u(rng);
  for (auto& v : s.sh) v = u(rng) * 0.5f;
  for (size_t i = 0; i < n; ++i) {
    float q[4], n2 = 0;
    for (float& c : q) { c = u(rng); n2 += c * c; }
    for (int a = 0; a < 4; ++a) s.rotations[4 * i + a] = q[a] / std::sqrt(n2);
  }
  return s;
}

// Name and value of every 3DGS property of vertex i.
inline std::vector<std::pair<std::string, float>> gaussian_properties(const SplatScene& s, size_t i) {
  std::vector<std::pair<std::string, float>> p;
  const int K = s.sh_per_channel();
  for (int a = 0; a < 3; ++a) p.push_back({std::string(1, char('x' + a)), s.positions[3 * i + a]});
  for (int c = 0; c < 3; ++c) p.push_back({"f_dc_" + std::to_string(c), s.sh_of(i)[c * K]});
  for (int c = 0; c < 3; ++c)
    for (int k = 1; k < K; ++k) p.push_back({"f_rest_" + std::to_string(c * (K - 1) + k - 1), s.sh_of(i)[c * K + k]});
  p.push_back({"opacity", s.opacity_logits[i]});
  for (int a = 0; a < 3; ++a) p.push_back({"scale_" + std::to_string(a), s.log_scales[3 * i + a]});
  for (int a = 0; a < 4; ++a) p.push_back({"rot_" + std::to_string(a), s.rotations[4 * i + a]});
  return p;
}

struct PlyLayout {
  std::string format = "binary_little_endian";  // or ascii, binary_big_endian
  bool doubles = false;                          // properties as double instead of float
  bool reverse_order = false;                    // properties in reverse order
  bool extra_property = false;                   // an unknown "uchar label" per vertex
  bool face_before = false;                      // a face element with a list property before vertex
  bool face_after = false;                       // ... and/or after it
};

inline void put_bytes(std::string& out, const void* p, size_t n, bool big_endian) {
  unsigned char b[8];
  std::memcpy(b, p, n);
  if (big_endian) std::reverse(b, b + n);
  out.append(reinterpret_cast<const char*>(b), n);
}

inline std::string write_test_ply(const SplatScene& s, const PlyLayout& L) {
  const bool ascii = L.format == "ascii", be = L.format == "binary_big_endian";
  std::ostringstream h;
  h << "ply\nformat " << L.format << " 1.0\ncomment written by the cinesplat tests\n";
  auto face_header = [&](const char* name) {
    h << "element " << name << " 2\nproperty list uchar int vertex_indices\nproperty float quality\n";
  };
  if (L.face_before) face_header("face");
  h << "element vertex " << s.size() << "\n";
  auto names = s.size() ? gaussian_properties(s, 0) : gaussian_properties(random_scene(1, s.sh_degree), 0);
  if (L.reverse_order) std::reverse(names.begin(), names.end());
  if (L.extra_property) h << "property uchar label\n";
  for (auto& [name, v] : names) h << "property " << (L.doubles ? "double " : "float ") << name << "\n";
  if (L.face_after) face_header("edge");
  h << "end_header\n";
  std::string out = h.str();
  auto faces = [&] {
    for (int f = 0; f < 2; ++f) {
      const int idx[3] = {0, f + 1, 2};
      const float quality = 0.5f * float(f);
      if (ascii) {
        out += "3 0 " + std::to_string(f + 1) + " 2 " + std::to_string(quality) + "\n";
      } else {
        const uint8_t n = 3;
        put_bytes(out, &n, 1, be);
        for (int k : idx) put_bytes(out, &k, 4, be);
        put_bytes(out, &quality, 4, be);
      }
    }
  };
  if (L.face_before) faces();
  for (size_t i = 0; i < s.size(); ++i) {
    auto props = gaussian_properties(s, i);
    if (L.reverse_order) std::reverse(props.begin(), props.end());
    if (L.extra_property) {
      const uint8_t label = uint8_t(i % 251);
      if (ascii) out += std::to_string(label) + " ";
      else put_bytes(out, &label, 1, be);
    }
    for (auto& [name, v] : props) {
      if (ascii) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.9g ", double(v));
        out += buf;
      } else if (L.doubles) {
        const double d = v;
        put_bytes(out, &d, 8, be);
      } else {
        put_bytes(out, &v, 4, be);
      }
    }
    if (ascii) out += "\n";
  }
  if (L.face_after) faces();
  return out;
}

inline void write_bytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), std::streamsize(bytes.size()));
}

// `text` with its first `from` replaced by `to`, for damaging a fixture; a `from` that is not there
// fails the test (the edit would silently test nothing).
inline std::string replace_first(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' is not in the fixture";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

inline std::string read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Writes `bytes` to `path` and expects read_splat_file to fail with a message naming the file and `part`.
inline void expect_read_error(const std::filesystem::path& path, const std::string& bytes, const std::string& part) {
  write_bytes(path, bytes);
  auto r = read_splat_file(path);
  ASSERT_FALSE(r.ok()) << path;
  EXPECT_NE(r.message().find(path.filename().string()), std::string::npos) << r.message();
  EXPECT_NE(r.message().find(part), std::string::npos) << r.message();
}

template <class T>
bool bitwise_equal(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

inline bool scenes_bitwise_equal(const SplatScene& a, const SplatScene& b) {
  return a.sh_degree == b.sh_degree && bitwise_equal(a.positions, b.positions) &&
         bitwise_equal(a.log_scales, b.log_scales) && bitwise_equal(a.rotations, b.rotations) &&
         bitwise_equal(a.opacity_logits, b.opacity_logits) && bitwise_equal(a.sh, b.sh);
}

}  // namespace cine::test
