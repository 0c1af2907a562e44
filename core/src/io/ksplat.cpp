#include "cine/io/ksplat.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "io/byte_colour.h"

namespace cine {
namespace {

constexpr uint64_t kHeaderBytes = 4096, kSectionHeaderBytes = 1024;
constexpr uint64_t kBucketBytes = 12;               // float32 centre x y z
constexpr uint32_t kDefaultScaleRange[3] = {1, 32767, 32767};
constexpr float kDefaultShHalfRange = 1.5f;         // the viewer's SphericalHarmonics8BitCompressionRange / 2
constexpr float kSmallestHalf = 5.9604644775390625e-8f;  // 2^-24, the smallest positive float16
constexpr size_t kChunk = 4096;                     // splats read per step

// Bytes of each part of a splat record at a compression level (the viewer's CompressionLevels).
struct Level {
  uint64_t center, scale, rotation, color, sh_component;
};
constexpr Level kLevels[3] = {{12, 12, 16, 4, 4}, {6, 6, 8, 4, 2}, {6, 6, 8, 4, 1}};

int sh_components(int degree) { return degree == 0 ? 0 : degree == 1 ? 9 : 24; }
uint64_t bytes_per_splat(int level, int degree) {
  const Level& L = kLevels[level];
  return L.center + L.scale + L.rotation + L.color + L.sh_component * uint64_t(sh_components(degree));
}

template <class T>
T get(const unsigned char* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

float half_to_float(uint16_t h) {
  const uint32_t sign = uint32_t(h & 0x8000u) << 16;
  const uint32_t exponent = (h >> 10) & 0x1fu, mantissa = h & 0x3ffu;
  if (exponent == 0) {  // zero or subnormal: mantissa * 2^-24
    const float v = std::ldexp(float(mantissa), -24);
    return sign ? -v : v;
  }
  if (exponent == 31) return std::bit_cast<float>(sign | 0x7f800000u | (mantissa << 13));  // inf, NaN
  return std::bit_cast<float>(sign | ((exponent + 112u) << 23) | (mantissa << 13));
}

// One section's header, as the viewer's parseSectionHeaders reads it.
struct Section {
  uint32_t splats = 0, bucket_size = 0, bucket_count = 0, full_buckets = 0, partial_buckets = 0;
  uint32_t scale_range = 0;
  uint16_t bucket_storage = 0;
  float block_size = 0;
  int sh_degree = 0;
  uint64_t offset = 0;  // of the section's bucket table, then its splats
  uint64_t bytes = 0;   // bucket table + splats
};

// A double that fits in a float (finite, within its range; casting one that does not is undefined).
bool as_float(double v, float& out) {
  if (!(std::abs(v) <= double(std::numeric_limits<float>::max()))) return false;
  out = float(v);
  return true;
}

bool read_at(std::ifstream& in, uint64_t offset, void* dst, uint64_t n) {
  in.seekg(std::streamoff(offset));
  in.read(static_cast<char*>(dst), std::streamsize(n));
  return uint64_t(in.gcount()) == n;
}

}  // namespace

Result<SplatScene> read_ksplat(const std::filesystem::path& path, KsplatReadInfo* info) {
  static_assert(std::endian::native == std::endian::little, ".ksplat reader assumes a little-endian host");
  const std::string file = path.string();
  std::error_code ec;
  const uint64_t size = std::filesystem::file_size(path, ec);
  if (ec) return fail(file, ": cannot open file: ", ec.message());
  if (size < kHeaderBytes)
    return fail(file, ": .ksplat file is ", size, " bytes, shorter than its 4096-byte header (truncated or not a .ksplat file)");
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(file, ": cannot open file");
  std::vector<unsigned char> header(kHeaderBytes);
  if (!read_at(in, 0, header.data(), kHeaderBytes)) return fail(file, ": cannot read the 4096-byte header");

  const int major = header[0], minor = header[1];
  if (major != 0 || minor < 1)
    return fail(file, ": .ksplat version ", major, ".", minor, ", expected 0.1 (GaussianSplats3D's SplatBuffer; older files must be converted again)");
  const uint32_t max_sections = get<uint32_t>(&header[4]), section_count = get<uint32_t>(&header[8]);
  const uint32_t max_splats = get<uint32_t>(&header[12]), splat_count = get<uint32_t>(&header[16]);
  const int level = get<uint16_t>(&header[20]);
  if (level > 2) return fail(file, ": header (byte 20): compression level ", level, ", expected 0, 1 or 2");
  if (max_sections == 0) return fail(file, ": header (byte 4): the file holds no sections");
  if (section_count > max_sections)
    return fail(file, ": header (byte 8): ", section_count, " sections loaded of at most ", max_sections);
  if (splat_count > max_splats)
    return fail(file, ": header (byte 16): ", splat_count, " splats loaded of at most ", max_splats);
  // Checked before the section headers are read: each takes 1024 bytes of the file.
  const uint64_t data_start = kHeaderBytes + kSectionHeaderBytes * max_sections;
  if (data_start > size)
    return fail(file, ": header (byte 4) promises ", max_sections, " sections, whose 1024-byte headers need ", data_start,
                " bytes; the file has ", size);
  float sh_min = get<float>(&header[36]), sh_max = get<float>(&header[40]);
  if (sh_min == 0 || std::isnan(sh_min)) sh_min = -kDefaultShHalfRange;  // as the viewer: `value || default`
  if (sh_max == 0 || std::isnan(sh_max)) sh_max = kDefaultShHalfRange;
  if (level == 2 && !(std::isfinite(sh_min) && std::isfinite(sh_max)))
    return fail(file, ": header (byte 36): the SH range is not finite");

  std::vector<unsigned char> section_headers(kSectionHeaderBytes * max_sections);
  if (!read_at(in, kHeaderBytes, section_headers.data(), section_headers.size()))
    return fail(file, ": cannot read the section headers");
  std::vector<Section> sections(max_sections);
  uint64_t offset = data_start, total_splats = 0;
  int degree = 0;
  for (uint32_t s = 0; s < max_sections; ++s) {
    const unsigned char* h = &section_headers[kSectionHeaderBytes * s];
    const uint64_t at = kHeaderBytes + kSectionHeaderBytes * s;
    auto where = [&] { return file + ": section " + std::to_string(s) + " header (byte " + std::to_string(at) + "): "; };
    Section& sec = sections[s];
    const uint32_t loaded = get<uint32_t>(h);
    sec.splats = get<uint32_t>(h + 4);
    sec.bucket_size = get<uint32_t>(h + 8);
    sec.bucket_count = get<uint32_t>(h + 12);
    sec.block_size = get<float>(h + 16);
    sec.bucket_storage = get<uint16_t>(h + 20);
    sec.scale_range = get<uint32_t>(h + 24);
    if (sec.scale_range == 0) sec.scale_range = kDefaultScaleRange[level];
    sec.full_buckets = get<uint32_t>(h + 32);
    sec.partial_buckets = get<uint32_t>(h + 36);
    sec.sh_degree = get<uint16_t>(h + 40);
    if (loaded > sec.splats) return fail(where(), loaded, " splats loaded of at most ", sec.splats);
    if (sec.sh_degree > 2) return fail(where(), "SH degree ", sec.sh_degree, ", expected 0, 1 or 2");
    if (level == 0) {
      if (sec.bucket_count != 0 || sec.partial_buckets != 0)
        return fail(where(), sec.bucket_count, " buckets at compression level 0, which has none");
    } else {
      if (sec.bucket_storage != kBucketBytes)
        return fail(where(), "bucket storage ", sec.bucket_storage, " bytes, expected 12 (float32 x y z)");
      if (uint64_t(sec.full_buckets) + sec.partial_buckets != sec.bucket_count)
        return fail(where(), sec.full_buckets, " full and ", sec.partial_buckets, " partly filled buckets, but ",
                    sec.bucket_count, " buckets in all");
      if (!(std::isfinite(sec.block_size) && sec.block_size > 0))
        return fail(where(), "bucket block size ", sec.block_size, ", expected a positive number");
    }
    sec.offset = offset;
    sec.bytes = uint64_t(sec.bucket_storage) * sec.bucket_count + 4ull * sec.partial_buckets +
                bytes_per_splat(level, sec.sh_degree) * sec.splats;
    // offset <= size here and sec.bytes < 2^50, so the sum cannot wrap.
    if (sec.bytes > size - offset)
      return fail(where(), sec.splats, " splats and ", sec.bucket_count, " buckets need ", sec.bytes, " bytes from byte ",
                  offset, "; the file has ", size, " (truncated?)");
    offset += sec.bytes;
    total_splats += sec.splats;
    degree = std::max(degree, sec.sh_degree);
  }
  if (total_splats != max_splats)
    return fail(file, ": header (byte 12) says ", max_splats, " splats, its sections hold ", total_splats);
  if (total_splats == 0) return fail(file, ": the file holds no splats");
  if (offset != size)
    return fail(file, ": the headers describe ", offset, " bytes, the file has ", size, " (", size - offset,
                " bytes more than its sections hold)");

  // total_splats <= size / 24 (the smallest record), so the scene is bounded by the file.
  SplatScene scene;
  scene.resize(size_t(total_splats), degree);
  const int K = scene.sh_per_channel();
  const Level& L = kLevels[level];
  const uint64_t scale_at = L.center, rotation_at = scale_at + L.scale, color_at = rotation_at + L.rotation,
                 sh_at = color_at + L.color;
  auto component = [&](const unsigned char* p, int k) -> float {  // float32 or float16 by level
    return level == 0 ? get<float>(p + 4 * k) : half_to_float(get<uint16_t>(p + 2 * k));
  };
  std::vector<unsigned char> buf;
  size_t first_splat = 0;
  for (uint32_t s = 0; s < max_sections; ++s) {
    const Section& sec = sections[s];
    const std::string in_section = file + ": section " + std::to_string(s) + ": ";
    // The bucket table: partly filled buckets' lengths, then every bucket's centre.
    std::vector<uint32_t> bucket_splats(sec.bucket_count, sec.bucket_size);
    std::vector<float> centers(3 * size_t(sec.bucket_count));
    if (level > 0) {
      std::vector<uint32_t> partial(sec.partial_buckets);
      if (!read_at(in, sec.offset, partial.data(), 4ull * partial.size()) ||
          !read_at(in, sec.offset + 4ull * partial.size(), centers.data(), kBucketBytes * sec.bucket_count))
        return fail(in_section, "cannot read the bucket table at byte ", sec.offset);
      uint64_t bucketed = uint64_t(sec.full_buckets) * sec.bucket_size;
      for (uint32_t p = 0; p < sec.partial_buckets; ++p) {
        bucket_splats[sec.full_buckets + p] = partial[p];
        bucketed += partial[p];
      }
      if (bucketed != sec.splats)
        return fail(in_section, "its buckets hold ", bucketed, " splats (", sec.full_buckets, " full of ", sec.bucket_size,
                    " and ", sec.partial_buckets, " partly filled), its header says ", sec.splats);
      for (uint32_t b = 0; b < sec.bucket_count; ++b)
        if (!(std::isfinite(centers[3 * b]) && std::isfinite(centers[3 * b + 1]) && std::isfinite(centers[3 * b + 2])))
          return fail(in_section, "bucket ", b, " has a centre that is not finite");
    }
    const double scale_factor = 0.5 * double(sec.block_size) / sec.scale_range, scale_range = sec.scale_range;
    const uint64_t record = bytes_per_splat(level, sec.sh_degree);
    const uint64_t splats_at = sec.offset + uint64_t(sec.bucket_storage) * sec.bucket_count + 4ull * sec.partial_buckets;
    const int components = sh_components(sec.sh_degree);
    uint32_t bucket = 0, left_in_bucket = sec.bucket_count ? bucket_splats[0] : 0;
    for (uint32_t first = 0; first < sec.splats; first += kChunk) {
      const uint32_t count = std::min<uint32_t>(kChunk, sec.splats - first);
      buf.resize(size_t(record * count));
      if (!read_at(in, splats_at + record * first, buf.data(), buf.size()))
        return fail(in_section, "byte ", splats_at + record * first, ": read failed (file changed while reading?)");
      for (uint32_t j = 0; j < count; ++j) {
        const size_t i = first_splat + first + j;
        const unsigned char* r = &buf[size_t(record * j)];
        auto where = [&] {
          return in_section + "splat " + std::to_string(first + j) + " (byte " + std::to_string(splats_at + record * (first + j)) + "): ";
        };
        if (level > 0) {
          while (left_in_bucket == 0) left_in_bucket = bucket_splats[++bucket];  // the counts sum to sec.splats
          --left_in_bucket;
        }
        for (int a = 0; a < 3; ++a) {
          const double p = level == 0 ? get<float>(r + 4 * a)
                                      : (double(get<uint16_t>(r + 2 * a)) - scale_range) * scale_factor + centers[3 * bucket + a];
          if (!as_float(p, scene.positions[3 * i + a])) return fail(where(), "position is not finite");
          const float scale = component(r + scale_at, a);
          if (!(scale >= 0 && std::isfinite(scale))) return fail(where(), "scale ", a, " is ", scale, ", expected a number >= 0");
          scene.log_scales[3 * i + a] = std::log(scale > 0 ? scale : kSmallestHalf);
        }
        double q[4], n2 = 0;
        for (int a = 0; a < 4; ++a) {
          q[a] = component(r + rotation_at, a);  // w x y z
          n2 += q[a] * q[a];
        }
        if (!std::isfinite(n2)) return fail(where(), "rotation is not finite");
        if (n2 == 0) return fail(where(), "rotation quaternion is zero");
        for (int a = 0; a < 4; ++a) scene.rotations[4 * i + a] = float(q[a] / std::sqrt(n2));
        float* sh = scene.sh_of(i);
        for (int c = 0; c < 3; ++c) sh[c * K] = io::sh_dc_of_byte(r[color_at + c]);
        scene.opacity_logits[i] = io::opacity_logit_of_byte(r[color_at + 3]);
        // The file's SH: band 1 as r r r g g g b b b, band 2 as 5 of each channel; ours channel-major.
        for (int n = 0; n < components; ++n) {
          const bool band1 = n < 9;
          const int per = band1 ? 3 : 5, m = band1 ? n : n - 9;
          const int c = m / per, k = (band1 ? 1 : 4) + m % per;
          const double v = level == 2 ? r[sh_at + n] / 255.0 * (double(sh_max) - sh_min) + sh_min : component(r + sh_at, n);
          if (!as_float(v, sh[c * K + k])) return fail(where(), "SH coefficient ", n, " is not finite");
        }
      }
    }
    first_splat += sec.splats;
  }
  if (info) *info = KsplatReadInfo{major, minor, level, max_sections};
  return scene;
}

}  // namespace cine
