// .ksplat (cine/io/ksplat.h): files written by mkkellogg's own converter (tests/data/ksplat/, its
// README says how) decoded against the PLY they were made from, within each compression level's
// quantisation, and truncated or hostile headers refused before anything is allocated.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>

#include "cine/io/ksplat.h"
#include "cine/io/splat_io.h"
#include "core/io/ply_fixture.h"
#include "test_support.h"
#include "cine/sh.h"

namespace cine {
namespace {

namespace fs = std::filesystem;
// Level 1 and 2 positions: uint16 offsets from the bucket's centre in steps of (block / 2) / 32767,
// the converter's default block of 5 units; rounded to the nearest step.
constexpr double kPositionStep = 2.5 / 32767;

fs::path fixture(const std::string& name) { return test::source_path("tests/data/ksplat/" + name); }

float header_float(const fs::path& path, size_t at) {
  const std::string bytes = test::read_bytes(path);
  float v = 0;
  if (bytes.size() >= at + 4) std::memcpy(&v, bytes.data() + at, 4);
  return v;
}

// Every ksplat splat is some source Gaussian (the converter reorders them by distance and bucket):
// the nearest by position, a different one for each.
std::vector<size_t> match_by_position(const SplatScene& source, const SplatScene& read) {
  std::vector<size_t> match(read.size());
  std::vector<bool> used(source.size(), false);
  for (size_t i = 0; i < read.size(); ++i) {
    double best = std::numeric_limits<double>::max();
    for (size_t j = 0; j < source.size(); ++j) {
      const double d = (source.position(j) - read.position(i)).cast<double>().squaredNorm();
      if (d < best) best = d, match[i] = j;
    }
    EXPECT_FALSE(used[match[i]]) << "source Gaussian " << match[i] << " matched twice";
    used[match[i]] = true;
  }
  return match;
}

// The decoded scene against its source, attribute by attribute, within the level's quantisation
// (docs/formats.md states the same bounds).
void expect_decodes_source(const SplatScene& source, const fs::path& path, int level, int degree) {
  SCOPED_TRACE(path.filename().string());
  SplatFileInfo info;
  auto r = read_splat_file(path, &info);
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(info.format, "ksplat");
  EXPECT_EQ(info.encoding, "compression level " + std::to_string(level) + ", version 0.1");
  ASSERT_EQ(r->size(), source.size());
  ASSERT_EQ(r->sh_degree, degree);
  ASSERT_TRUE(r->consistent());
  const std::vector<size_t> match = match_by_position(source, *r);
  const float sh_min = header_float(path, 36), sh_max = header_float(path, 40);
  const int K = r->sh_per_channel(), Ks = source.sh_per_channel();
  for (size_t i = 0; i < r->size(); ++i) {
    const size_t j = match[i];
    SCOPED_TRACE("splat " + std::to_string(i) + " = source Gaussian " + std::to_string(j));
    for (int a = 0; a < 3; ++a) {
      const float p = source.positions[3 * j + a], q = r->positions[3 * i + a];
      if (level == 0) EXPECT_EQ(p, q);
      else EXPECT_NEAR(q, p, 0.5 * kPositionStep + 4e-7 * (1 + std::abs(p)));
      // Linear scales: float32 at level 0, float16 above: one step, 1/1024 relative (three.js truncates),
      // 2^-24 for subnormals.
      const double s = std::exp(double(source.log_scales[3 * j + a])), t = std::exp(double(r->log_scales[3 * i + a]));
      if (level == 0) EXPECT_NEAR(t, s, 1e-6 * s);
      else EXPECT_NEAR(t, s, std::max(s / 1024, std::ldexp(1.0, -24)));
    }
    const double dot = std::abs(r->rotation(i).cast<double>().dot(source.rotation(j).cast<double>().normalized()));
    EXPECT_GT(dot, level == 0 ? 1 - 1e-6 : 1 - 1e-5);
    // Colour and opacity: floor(value * 255) in a byte, read back as byte / 255 (what the viewer
    // shows), so the decoded value lies within one step below the source, once clamped to [0, 1].
    for (int c = 0; c < 3; ++c) {
      const double colour = std::clamp(0.5 + cine::kShC0Double * source.sh_of(j)[c * Ks], 0.0, 1.0);
      const double decoded = 0.5 + cine::kShC0Double * r->sh_of(i)[c * K];
      EXPECT_GE(colour - decoded, -1e-6);
      EXPECT_LT(colour - decoded, 1 / 255.0 + 1e-6);
    }
    const double alpha = sigmoid(source.opacity_logits[j]), decoded_alpha = sigmoid(r->opacity_logits[i]);
    EXPECT_GE(alpha - decoded_alpha, -2e-6);
    EXPECT_LT(alpha - decoded_alpha, 1 / 255.0 + 2e-6);
    // SH bands 1..degree (the source may hold more): float32 exact, float16 to one step, or at level
    // 2 floor into 255 steps of the header's range (values outside it clamped).
    for (int c = 0; c < 3; ++c)
      for (int k = 1; k < K; ++k) {
        const float v = source.sh_of(j)[c * Ks + k], w = r->sh_of(i)[c * K + k];
        if (level == 0) EXPECT_EQ(w, v) << "channel " << c << " coefficient " << k;
        else if (level == 1) EXPECT_NEAR(w, v, std::max(std::abs(v) / 1024, 6e-8f)) << "channel " << c << " coefficient " << k;
        else {
          const double clamped = std::clamp(double(v), double(sh_min), double(sh_max)), step = (sh_max - sh_min) / 255.0;
          EXPECT_GE(clamped - w, -1e-6) << "channel " << c << " coefficient " << k;
          EXPECT_LT(clamped - w, step + 1e-6) << "channel " << c << " coefficient " << k;
        }
      }
  }
}

TEST(Ksplat, TheViewersFilesOfTheSharedSceneDecodeToItsPly) {
  CINE_REQUIRE_SHARED(src, "ply/train-1000.ply");
  auto ply = read_splat_file(src);
  ASSERT_TRUE(ply.ok()) << ply.message();
  expect_decodes_source(*ply, fixture("train-1000.l0.sh2.ksplat"), 0, 2);
  expect_decodes_source(*ply, fixture("train-1000.l1.sh2.ksplat"), 1, 2);
  expect_decodes_source(*ply, fixture("train-1000.l2.sh2.ksplat"), 2, 2);
  expect_decodes_source(*ply, fixture("train-1000.l2.sh1.ksplat"), 2, 1);
}

// The demo plant's every 48th Gaussian (as make_fixtures.sh took them), at the three levels, one of
// them in three sections (each with full and partly filled buckets).
TEST(Ksplat, TheViewersFilesOfThePlantDecodeToItsPly) {
  auto plant = read_splat_file(test::source_path("assets/plant.ply"));
  ASSERT_TRUE(plant.ok()) << plant.message();
  SplatScene every48;
  const size_t n = (plant->size() + 47) / 48;
  every48.resize(n, plant->sh_degree);
  const int K = plant->sh_per_channel();
  for (size_t i = 0; i < n; ++i) {
    const size_t j = 48 * i;
    std::copy_n(&plant->positions[3 * j], 3, &every48.positions[3 * i]);
    std::copy_n(&plant->log_scales[3 * j], 3, &every48.log_scales[3 * i]);
    std::copy_n(&plant->rotations[4 * j], 4, &every48.rotations[4 * i]);
    std::copy_n(plant->sh_of(j), 3 * K, every48.sh_of(i));
    every48.opacity_logits[i] = plant->opacity_logits[j];
  }
  expect_decodes_source(every48, fixture("plant-every48.l0.ksplat"), 0, 0);
  expect_decodes_source(every48, fixture("plant-every48.l1.3sections.ksplat"), 1, 0);
  expect_decodes_source(every48, fixture("plant-every48.l2.ksplat"), 2, 0);
  KsplatReadInfo info;
  auto r = read_ksplat(fixture("plant-every48.l1.3sections.ksplat"), &info);
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(info.sections, 3u);
}

template <class T>
std::string with(std::string bytes, size_t at, T value) {
  std::memcpy(bytes.data() + at, &value, sizeof value);
  return bytes;
}

TEST(Ksplat, TruncatedAndHostileHeadersAreRefusedBeforeAllocating) {
  const auto dir = test::scratch_dir("ksplat_bad");
  auto expect_error = [&](const std::string& name, const std::string& bytes, const std::string& part) {
    test::expect_read_error(dir / (name + ".ksplat"), bytes, part);
  };
  // Level 1, three sections of 700, 700 and 636 splats, each with 2 full buckets and 1 partly filled.
  const std::string l1 = test::read_bytes(fixture("plant-every48.l1.3sections.ksplat"));
  ASSERT_EQ(l1.size(), 56152u);
  const size_t sec0 = 4096, sec2 = 4096 + 2 * 1024;
  expect_error("empty", "", "shorter than its 4096-byte header");
  expect_error("header_cut", l1.substr(0, 4000), "4000 bytes, shorter than its 4096-byte header");
  expect_error("one_byte_short", l1.substr(0, l1.size() - 1), "section 2 header (byte 6144): 636 splats and 3 buckets need");
  expect_error("one_byte_more", l1 + "x", "1 bytes more than its sections hold");
  expect_error("version_0_0", with<uint8_t>(l1, 1, 0), "version 0.0, expected 0.1");
  expect_error("level_3", with<uint16_t>(l1, 20, 3), "compression level 3, expected 0, 1 or 2");
  expect_error("no_sections", with<uint32_t>(l1, 4, 0), "holds no sections");
  // 2^32 - 1 sections would be 4 TiB of section headers: refused from the first 4096 bytes.
  expect_error("huge_sections", with<uint32_t>(l1, 4, 0xffffffffu), "promises 4294967295 sections");
  expect_error("loaded_sections", with<uint32_t>(l1, 8, 4), "4 sections loaded of at most 3");
  // A section claiming 2^32 - 1 splats (96 GiB at 24 bytes each) in a 55 KiB file.
  expect_error("huge_splats", with<uint32_t>(l1, sec0 + 4, 0xffffffffu), "section 0 header (byte 4096): 4294967295 splats");
  expect_error("huge_buckets", with<uint32_t>(l1, sec0 + 12, 0xfffffff0u), "buckets in all");
  expect_error("splat_total", with<uint32_t>(with<uint32_t>(l1, 12, 2035), 16, 2035), "says 2035 splats, its sections hold 2036");
  expect_error("sh_degree_3", with<uint16_t>(l1, sec2 + 40, 3), "section 2 header (byte 6144): SH degree 3");
  expect_error("bucket_storage", with<uint16_t>(l1, sec0 + 20, 16), "bucket storage 16 bytes, expected 12");
  expect_error("block_nan", with<float>(l1, sec0 + 16, std::nanf("")), "bucket block size nan");
  // Section 0's bucket table starts at byte 7168 with its one partial length (700 - 2 x 256 = 188).
  expect_error("partial_length", with<uint32_t>(l1, 7168, 189), "section 0: its buckets hold 701 splats");
  expect_error("bucket_centre", with<float>(l1, 7168 + 4, std::numeric_limits<float>::infinity()),
               "bucket 0 has a centre that is not finite");

  // Level 0: 44-byte records from byte 5120; scale at +12, rotation at +24.
  const std::string l0 = test::read_bytes(fixture("plant-every48.l0.ksplat"));
  const size_t rec = 5120 + 44 * 5;
  expect_error("position_nan", with<float>(l0, rec, std::nanf("")), "section 0: splat 5 (byte 5340): position is not finite");
  expect_error("negative_scale", with<float>(l0, rec + 12, -1.f), "splat 5 (byte 5340): scale 0 is -1");
  expect_error("zero_rotation", with<std::array<float, 4>>(l0, rec + 24, {0, 0, 0, 0}), "rotation quaternion is zero");
  expect_error("level0_buckets", with<uint32_t>(l0, sec0 + 12, 1), "1 buckets at compression level 0");
  expect_error("sh_range", with<float>(test::read_bytes(fixture("plant-every48.l2.ksplat")), 36, -INFINITY),
               "SH range is not finite");
  // Refused by the writer too: .ksplat is read only.
  auto w = write_splat_file(dir / "out.ksplat", test::random_scene(3, 0));
  ASSERT_FALSE(w.ok());
  EXPECT_NE(w.message().find("read-only"), std::string::npos) << w.message();
}

// A zero scale (float16 flushes scales below 2^-25 to zero) reads as the smallest float16, 2^-24.
TEST(Ksplat, ZeroScaleReadsAsTheSmallestHalfFloat) {
  const auto dir = test::scratch_dir("ksplat_zero_scale");
  const std::string l1 = test::read_bytes(fixture("plant-every48.l1.3sections.ksplat"));
  const size_t first_splat = 4096 + 3 * 1024 + 4 + 3 * 12;  // section 0: one partial length, 3 centres
  test::write_bytes(dir / "zero.ksplat", with<uint16_t>(l1, first_splat + 6 + 2, 0));  // scale y of splat 0
  auto r = read_ksplat(dir / "zero.ksplat");
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_FLOAT_EQ(r->log_scales[1], std::log(std::ldexp(1.f, -24)));
}

}  // namespace
}  // namespace cine
