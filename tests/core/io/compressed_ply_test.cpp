#include <gtest/gtest.h>

#include <cmath>

#include "cine/io/ply.h"
#include "core/io/ply_fixture.h"
#include "test_support.h"
#include "cine/sh.h"

namespace cine {
namespace {

uint32_t quantise(double t, int bits) { return uint32_t(std::lround(t * double((1u << bits) - 1))); }

// A one-chunk compressed PLY written by hand from the format's description.
struct Tiny {
  float bounds[18] = {-1, 0, 2,  3, 4, 6,  -5, -4, -3,  -1, -2, 0,  0.1f, 0.2f, 0.3f,  0.9f, 0.8f, 0.7f};
  std::string bytes(const std::vector<std::array<uint32_t, 4>>& packed, bool with_sh, int chunks = 1) const {
    std::string h = "ply\nformat binary_little_endian 1.0\nelement chunk " + std::to_string(chunks) + "\n";
    for (const char* n : {"min_x", "min_y", "min_z", "max_x", "max_y", "max_z", "min_scale_x", "min_scale_y",
                          "min_scale_z", "max_scale_x", "max_scale_y", "max_scale_z", "min_r", "min_g", "min_b",
                          "max_r", "max_g", "max_b"})
      h += std::string("property float ") + n + "\n";
    h += "element vertex " + std::to_string(packed.size()) + "\n";
    for (const char* n : {"packed_position", "packed_rotation", "packed_scale", "packed_color"})
      h += std::string("property uint ") + n + "\n";
    if (with_sh) {
      h += "element sh " + std::to_string(packed.size()) + "\n";
      for (int r = 0; r < 9; ++r) h += "property uchar f_rest_" + std::to_string(r) + "\n";
    }
    h += "end_header\n";
    for (int c = 0; c < chunks; ++c) h.append(reinterpret_cast<const char*>(bounds), sizeof bounds);
    for (const auto& p : packed) h.append(reinterpret_cast<const char*>(p.data()), 16);
    if (with_sh)
      for (size_t i = 0; i < packed.size(); ++i)
        for (int r = 0; r < 9; ++r) h.push_back(char(uint8_t(r * 30 + i)));
    return h;
  }
};

TEST(CompressedPly, DecodesHandPackedSplat) {
  // Position at (max_x, min_y, 1023/2047 of z), log-scale at (min, max, mid), a quaternion whose
  // largest component is y (rot_2), colour r at max, g at min, b at 128/255, alpha 64/255.
  const uint32_t pos = (2047u << 21) | (0u << 11) | 1023u;
  const uint32_t scl = (0u << 21) | (1023u << 11) | 1024u;
  const double q[4] = {0.1, -0.2, 0.9, std::sqrt(1.0 - 0.01 - 0.04 - 0.81)};
  auto enc = [](double v) { return quantise(v / std::sqrt(2.0) + 0.5, 10); };
  const uint32_t rot = (2u << 30) | (enc(q[0]) << 20) | (enc(q[1]) << 10) | enc(q[3]);
  const uint32_t col = (255u << 24) | (0u << 16) | (128u << 8) | 64u;
  Tiny tiny;
  const auto dir = test::scratch_dir("compressed_tiny");
  test::write_bytes(dir / "t.ply", tiny.bytes({{pos, rot, scl, col}, {0, 0, 0, 0xffffffffu}}, true));
  PlyReadInfo info;
  auto s = read_splat_ply(dir / "t.ply", &info);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(info.layout, "compressed");
  ASSERT_EQ(s->size(), 2u);
  EXPECT_EQ(s->sh_degree, 1);
  EXPECT_FLOAT_EQ(s->positions[0], 3.f);
  EXPECT_FLOAT_EQ(s->positions[1], 0.f);
  EXPECT_NEAR(s->positions[2], 2 + 4 * 1023.0 / 2047.0, 1e-6);
  EXPECT_FLOAT_EQ(s->log_scales[0], -5.f);
  EXPECT_FLOAT_EQ(s->log_scales[1], -2.f);
  EXPECT_NEAR(s->log_scales[2], -3 + 3 * 1024.0 / 2047.0, 1e-6);
  for (int a = 0; a < 4; ++a) EXPECT_NEAR(s->rotations[a], q[a], 2e-3) << a;
  const int K = 4;
  EXPECT_NEAR(s->sh[0 * K], (0.9 - 0.5) / cine::kShC0Double, 1e-5);
  EXPECT_NEAR(s->sh[1 * K], (0.2 - 0.5) / cine::kShC0Double, 1e-5);
  EXPECT_NEAR(s->sh[2 * K], (0.3 + 0.4 * 128.0 / 255.0 - 0.5) / cine::kShC0Double, 1e-5);
  EXPECT_NEAR(sigmoid(s->opacity_logits[0]), 64.0 / 255.0, 1e-6);
  // SH rest: byte b -> (b/256 - 0.5) * 8, f_rest_r channel-major.
  EXPECT_NEAR(s->sh[0 * K + 1], (0 / 256.0 - 0.5) * 8, 1e-6);
  EXPECT_NEAR(s->sh[1 * K + 2], (4 * 30 / 256.0 - 0.5) * 8, 1e-6);  // f_rest_4 = green, k = 2
  // The second splat: all-zero position, alpha 255 -> a finite, large logit, and rotation with w largest.
  EXPECT_FLOAT_EQ(s->positions[3], -1.f);
  EXPECT_TRUE(std::isfinite(s->opacity_logits[1]));
  EXPECT_GT(s->opacity_logits[1], 10.f);
  EXPECT_NEAR(s->sh[(3 + 2) * K + 3], ((8 * 30 + 1) / 256.0 - 0.5) * 8, 1e-6);  // splat 1, f_rest_8
}

TEST(CompressedPly, RejectsTooFewChunks) {
  Tiny tiny;
  std::vector<std::array<uint32_t, 4>> packed(257, {0, 0, 0, 0});
  const auto dir = test::scratch_dir("compressed_chunks");
  test::write_bytes(dir / "c.ply", tiny.bytes(packed, false));
  auto s = read_splat_ply(dir / "c.ply");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("1 chunks of 256 cannot hold 257 splats"), std::string::npos) << s.message();
}

TEST(CompressedPly, ReadsRealSuperSplatFile) {
  CINE_REQUIRE_SHARED(src, "ply/guitar.compressed.ply");
  PlyReadInfo info;
  auto s = read_splat_ply(src, &info);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(info.layout, "compressed");
  EXPECT_EQ(s->size(), 90854u);
  EXPECT_EQ(s->sh_degree, 0);
  double mean_opacity = 0;
  for (size_t i = 0; i < s->size(); ++i) {
    const Vec4f q = s->rotation(i);
    ASSERT_NEAR(q.norm(), 1.f, 1e-5) << i;
    for (int a = 0; a < 3; ++a) {
      ASSERT_TRUE(std::isfinite(s->positions[3 * i + a]));
      ASSERT_LT(s->log_scales[3 * i + a], 3.f) << i;  // no Gaussian larger than e^3 scene units
    }
    mean_opacity += sigmoid(s->opacity_logits[i]);
  }
  mean_opacity /= double(s->size());
  EXPECT_GT(mean_opacity, 0.05);
  EXPECT_LT(mean_opacity, 1.0);
  // A trained object: its colours are mostly in [0, 1] once decoded.
  size_t in_range = 0;
  for (size_t i = 0; i < s->size(); ++i) {
    const float c = 0.5f + float(cine::kShC0Double) * s->sh[3 * i];
    in_range += c >= -0.05f && c <= 1.05f;
  }
  EXPECT_GT(double(in_range) / double(s->size()), 0.95);
  // Our PLY writer turns it into a standard file that reads back to the same values.
  const auto dir = test::scratch_dir("compressed_real");
  ASSERT_TRUE(write_splat_ply(dir / "g.ply", *s).ok());
  auto back = read_splat_ply(dir / "g.ply");
  ASSERT_TRUE(back.ok()) << back.message();
  EXPECT_TRUE(test::scenes_bitwise_equal(*s, *back));
}

}  // namespace
}  // namespace cine
