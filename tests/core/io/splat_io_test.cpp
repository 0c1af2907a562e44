#include <gtest/gtest.h>

#include <cmath>

#include "cine/io/dot_splat.h"
#include "cine/io/splat_io.h"
#include "core/io/ply_fixture.h"
#include "test_support.h"
#include "cine/sh.h"

namespace cine {
namespace {

TEST(DotSplat, RoundTripWithinQuantisation) {
  SplatScene s = test::random_scene(200, 2);
  const auto dir = test::scratch_dir("dot_splat_rt");
  ASSERT_TRUE(write_splat_file(dir / "a.splat", s).ok());
  EXPECT_EQ(std::filesystem::file_size(dir / "a.splat"), 200u * 32);
  SplatFileInfo info;
  auto r = read_splat_file(dir / "a.splat", &info);
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(info.format, "splat");
  ASSERT_EQ(r->size(), 200u);
  EXPECT_EQ(r->sh_degree, 0);
  const int K = s.sh_per_channel();
  for (size_t i = 0; i < 200; ++i) {
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(r->positions[3 * i + a], s.positions[3 * i + a]);
      EXPECT_NEAR(r->log_scales[3 * i + a], s.log_scales[3 * i + a], 1e-5);
      const float c = std::clamp(0.5f + cine::kShC0 * s.sh_of(i)[a * K], 0.f, 1.f);
      EXPECT_NEAR(0.5f + cine::kShC0 * r->sh[3 * i + a], c, 0.5f / 255 + 1e-6f);
    }
    EXPECT_NEAR(sigmoid(r->opacity_logits[i]), sigmoid(s.opacity_logits[i]), 0.5f / 255 + 1e-6f);
    // Quantised to 1/128 per component: the rotation is the same up to the sign of q.
    const float dot = std::abs(r->rotation(i).dot(s.rotation(i)));
    EXPECT_GT(dot, 0.999f) << i;
  }
  // A second trip through the format changes nothing but the quaternion bytes' rounding.
  ASSERT_TRUE(write_splat_file(dir / "b.splat", *r).ok());
  const std::string a = test::read_bytes(dir / "a.splat"), b = test::read_bytes(dir / "b.splat");
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < 200; ++i) EXPECT_EQ(a.substr(32 * i, 28), b.substr(32 * i, 28)) << i;
}

TEST(DotSplat, RealSceneConverts) {
  CINE_REQUIRE_SHARED(src, "ply/train-1000.ply");
  auto s = read_splat_file(src);
  ASSERT_TRUE(s.ok()) << s.message();
  const auto dir = test::scratch_dir("dot_splat_real");
  ASSERT_TRUE(write_splat_file(dir / "t.splat", *s).ok());
  auto r = read_splat_file(dir / "t.splat");
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(r->size(), 1000u);
  EXPECT_TRUE(test::bitwise_equal(r->positions, s->positions));
}

TEST(DotSplat, BadFilesGiveClearErrors) {
  const auto dir = test::scratch_dir("dot_splat_bad");
  test::write_bytes(dir / "short.splat", std::string(33, '\x01'));
  auto r = read_splat_file(dir / "short.splat");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("short.splat"), std::string::npos);
  EXPECT_NE(r.message().find("33 bytes is not a multiple of the 32-byte record"), std::string::npos) << r.message();

  test::write_bytes(dir / "empty.splat", "");
  r = read_splat_file(dir / "empty.splat");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("empty"), std::string::npos) << r.message();

  SplatScene s = test::random_scene(3, 0);
  ASSERT_TRUE(write_dot_splat(dir / "q.splat", s).ok());
  std::string bytes = test::read_bytes(dir / "q.splat");
  for (int k = 0; k < 4; ++k) bytes[32 * 2 + 28 + k] = char(128);
  test::write_bytes(dir / "zeroquat.splat", bytes);
  r = read_splat_file(dir / "zeroquat.splat");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("record 2 (byte 64): rotation quaternion is zero"), std::string::npos) << r.message();

  bytes = test::read_bytes(dir / "q.splat");
  const float zero = 0.f;
  std::memcpy(&bytes[32 + 16], &zero, 4);
  test::write_bytes(dir / "zeroscale.splat", bytes);
  r = read_splat_file(dir / "zeroscale.splat");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("record 1 (byte 32): scale 1 is 0"), std::string::npos) << r.message();
}

TEST(SplatIo, DispatchesByContentAndExtension) {
  const SplatScene s = test::random_scene(5, 1);
  const auto dir = test::scratch_dir("splat_io_dispatch");
  ASSERT_TRUE(write_splat_file(dir / "a.ply", s).ok());
  // A PLY is recognised by its content whatever its name.
  std::filesystem::copy_file(dir / "a.ply", dir / "misnamed.splat");
  SplatFileInfo info;
  auto r = read_splat_file(dir / "misnamed.splat", &info);
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(info.format, "ply");
  EXPECT_EQ(info.encoding, "binary_little_endian");
  EXPECT_TRUE(test::scenes_bitwise_equal(s, *r));

  auto st = write_splat_file(dir / "x.compressed.ply", s);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("read-only"), std::string::npos) << st.message();
  EXPECT_FALSE(std::filesystem::exists(dir / "x.compressed.ply"));
  st = write_splat_file(dir / "x.txt", s);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("use .ply, .spz or .splat"), std::string::npos) << st.message();

  test::write_bytes(dir / "x.bin", "hello");
  r = read_splat_file(dir / "x.bin");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("unknown splat file format"), std::string::npos) << r.message();
  r = read_splat_file(dir / "absent.ply");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("cannot open"), std::string::npos) << r.message();
}

TEST(SplatIo, CompressedPlyIsDetected) {
  CINE_REQUIRE_SHARED(src, "ply/guitar.compressed.ply");
  SplatFileInfo info;
  auto r = read_splat_file(src, &info);
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(info.format, "compressed-ply");
  EXPECT_EQ(r->size(), 90854u);
}

}  // namespace
}  // namespace cine
