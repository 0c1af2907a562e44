#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "cine/io/ply.h"
#include "core/io/ply_fixture.h"
#include "test_support.h"

namespace cine {
namespace {

using test::read_bytes;
using test::write_bytes;

TEST(Ply, RealSceneRoundTripsBitIdentical) {
  CINE_REQUIRE_SHARED(src, "ply/train-1000.ply");
  PlyReadInfo info;
  auto scene = read_splat_ply(src, &info);
  ASSERT_TRUE(scene.ok()) << scene.message();
  EXPECT_EQ(scene->size(), 1000u);
  EXPECT_EQ(scene->sh_degree, 3);
  EXPECT_EQ(info.format, "binary_little_endian");
  EXPECT_TRUE(info.has_normals);
  EXPECT_TRUE(info.ignored_properties.empty());

  const auto dir = test::scratch_dir("ply_roundtrip");
  ASSERT_TRUE(write_splat_ply(dir / "a.ply", *scene).ok());
  ASSERT_TRUE(write_splat_ply(dir / "b.ply", *scene).ok());
  const std::string a = read_bytes(dir / "a.ply");
  EXPECT_EQ(a, read_bytes(dir / "b.ply"));
  // The standard layout: 62 floats per vertex at degree 3.
  const size_t header = a.find("end_header\n") + 11;
  EXPECT_EQ(a.size() - header, 1000u * 62 * 4);

  auto again = read_splat_ply(dir / "a.ply");
  ASSERT_TRUE(again.ok()) << again.message();
  EXPECT_TRUE(test::scenes_bitwise_equal(*scene, *again));
  // And the stored values other than the quaternions are the original file's bits.
  for (size_t i = 0; i < 1000; i += 97) {
    float x;
    std::memcpy(&x, a.data() + header + i * 62 * 4, 4);
    EXPECT_EQ(std::memcmp(&x, &scene->positions[3 * i], 4), 0);
  }
}

TEST(Ply, ShDegreeZeroWithoutNormals) {
  CINE_REQUIRE_SHARED(src, "ply/donut-sh0.ply");
  PlyReadInfo info;
  auto scene = read_splat_ply(src, &info);
  ASSERT_TRUE(scene.ok()) << scene.message();
  EXPECT_EQ(scene->size(), 45624u);
  EXPECT_EQ(scene->sh_degree, 0);
  EXPECT_FALSE(info.has_normals);
  EXPECT_EQ(scene->sh.size(), 45624u * 3);
  const auto dir = test::scratch_dir("ply_sh0");
  ASSERT_TRUE(write_splat_ply(dir / "d.ply", *scene).ok());
  const std::string d = read_bytes(dir / "d.ply");
  EXPECT_EQ(d.size() - (d.find("end_header\n") + 11), 45624u * 17 * 4);  // 17 floats at degree 0
}

struct LayoutCase {
  const char* name;
  test::PlyLayout layout;
  int degree;
};

class PlyLayouts : public ::testing::TestWithParam<LayoutCase> {};

TEST_P(PlyLayouts, ReadsBackExactly) {
  const LayoutCase& c = GetParam();
  const SplatScene scene = test::random_scene(37, c.degree);
  const auto dir = test::scratch_dir(std::string("ply_layout_") + c.name);
  write_bytes(dir / "in.ply", test::write_test_ply(scene, c.layout));
  PlyReadInfo info;
  auto read = read_splat_ply(dir / "in.ply", &info);
  ASSERT_TRUE(read.ok()) << read.message();
  EXPECT_EQ(info.format, c.layout.format);
  EXPECT_TRUE(test::scenes_bitwise_equal(scene, *read));
  if (c.layout.extra_property) {
    ASSERT_EQ(info.ignored_properties.size(), 1u);
    EXPECT_EQ(info.ignored_properties[0], "label");
  }
  EXPECT_EQ(info.skipped_elements.size(), size_t(c.layout.face_before) + size_t(c.layout.face_after));
}

INSTANTIATE_TEST_SUITE_P(
    All, PlyLayouts,
    ::testing::Values(
        LayoutCase{"le", {}, 3}, LayoutCase{"be", {"binary_big_endian"}, 2},
        LayoutCase{"ascii", {"ascii"}, 1}, LayoutCase{"doubles_be", {"binary_big_endian", true}, 0},
        LayoutCase{"reversed", {"binary_little_endian", false, true}, 3},
        LayoutCase{"extra", {"binary_little_endian", false, false, true}, 1},
        LayoutCase{"faces_before", {"binary_little_endian", false, false, true, true}, 0},
        LayoutCase{"faces_before_be", {"binary_big_endian", true, true, false, true, true}, 2},
        LayoutCase{"faces_ascii", {"ascii", false, true, true, true, true}, 1}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(Ply, NormalisesQuaternionsOnLoad) {
  SplatScene s = test::random_scene(3, 0);
  for (int a = 0; a < 4; ++a) s.rotations[4 + a] = float(a + 1);  // |q| = sqrt(30)
  const auto dir = test::scratch_dir("ply_quat");
  write_bytes(dir / "q.ply", test::write_test_ply(s, {}));
  auto read = read_splat_ply(dir / "q.ply");
  ASSERT_TRUE(read.ok()) << read.message();
  for (int a = 0; a < 4; ++a) EXPECT_NEAR(read->rotations[4 + a], (a + 1) / std::sqrt(30.f), 1e-7);
}

// Writes `bytes` to a scratch file, reads it, and returns the error message ("" if it loaded).
std::string read_error(const std::string& name, const std::string& bytes) {
  const auto path = test::scratch_dir("ply_bad") / name;
  write_bytes(path, bytes);
  auto r = read_splat_ply(path);
  return r.ok() ? "" : r.message();
}

TEST(Ply, BadInputGivesClearErrors) {
  const SplatScene s = test::random_scene(4, 0);
  const std::string good = test::write_test_ply(s, {});
  const size_t header = good.find("end_header\n") + 11;

  std::string e = read_error("truncated.ply", good.substr(0, header + 100));
  EXPECT_NE(e.find("truncated.ply"), std::string::npos) << e;
  EXPECT_NE(e.find("byte " + std::to_string(header + 100)), std::string::npos) << e;
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;

  e = read_error("huge.ply", test::replace_first(good, "element vertex 4", "element vertex 1000000000000"));
  EXPECT_NE(e.find("promises 1000000000000 rows"), std::string::npos) << e;

  e = read_error("list.ply", test::replace_first(good, "property float x\n", "property list uchar float x\n"));
  EXPECT_NE(e.find("vertex property 'x' is a list"), std::string::npos) << e;

  SplatScene nan_scene = s;
  nan_scene.positions[3 * 2 + 1] = std::numeric_limits<float>::quiet_NaN();
  e = read_error("nan.ply", test::write_test_ply(nan_scene, {}));
  EXPECT_NE(e.find("vertex 2: property 'y' is NaN"), std::string::npos) << e;

  SplatScene inf_scene = s;
  inf_scene.log_scales[3] = std::numeric_limits<float>::infinity();
  e = read_error("inf.ply", test::write_test_ply(inf_scene, {"ascii"}));
  EXPECT_NE(e.find("vertex 1: property 'scale_0' is infinite"), std::string::npos) << e;

  SplatScene zero = s;
  for (int a = 0; a < 4; ++a) zero.rotations[4 * 3 + a] = 0.f;
  e = read_error("zeroquat.ply", test::write_test_ply(zero, {}));
  EXPECT_NE(e.find("vertex 3: rotation quaternion (rot_0..rot_3) is zero"), std::string::npos) << e;

  e = read_error("magic.ply", "plx\n" + good.substr(4));
  EXPECT_NE(e.find("not a PLY file"), std::string::npos) << e;

  std::string no_end = good.substr(0, header - 11);
  e = read_error("noend.ply", no_end);
  EXPECT_NE(e.find("not terminated by 'end_header'"), std::string::npos) << e;

  e = read_error("missing.ply", test::replace_first(good, "property float opacity\n", "property float opacitx\n"));
  EXPECT_NE(e.find("vertex properties missing: opacity"), std::string::npos) << e;

  e = read_error("badtype.ply", test::replace_first(good, "property float x\n", "property flaot x\n"));
  EXPECT_NE(e.find("header line"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown property type 'flaot'"), std::string::npos) << e;

  const SplatScene d1 = test::random_scene(2, 1);
  e = read_error("rest.ply", test::replace_first(test::write_test_ply(d1, {"ascii"}), "property float f_rest_8\n", ""));
  EXPECT_NE(e.find("8 f_rest properties do not match"), std::string::npos) << e;

  std::string ascii = test::write_test_ply(s, {"ascii"});
  ascii.replace(ascii.rfind("\n", ascii.size() - 2) + 1, 1, "q");
  e = read_error("word.ply", ascii);
  EXPECT_NE(e.find("line "), std::string::npos) << e;
  EXPECT_NE(e.find("expected a number"), std::string::npos) << e;
}

TEST(Ply, AsciiRowsAreOneLineEach) {
  const SplatScene s = test::random_scene(3, 0);
  const std::string good = test::write_test_ply(s, {"ascii"});
  const size_t data = good.find("end_header\n") + 11;
  const size_t row1 = good.find('\n', data) + 1;  // start of vertex row 1
  // Row 0 loses its last value: the reader must not borrow the first value of row 1.
  std::string fewer = good;
  const size_t last_space = fewer.rfind(' ', row1 - 3);
  fewer.erase(last_space, row1 - 1 - last_space);
  std::string e = read_error("fewer.ply", fewer);
  EXPECT_NE(e.find("element 'vertex' row 0: line ends before property 'rot_3'"), std::string::npos) << e;
  std::string more = good;
  more.insert(row1 - 1, " 7");
  e = read_error("more.ply", more);
  EXPECT_NE(e.find("row 0 has more values than its 14 properties"), std::string::npos) << e;
  const size_t header_lines = size_t(std::count(good.begin(), good.begin() + long(data), '\n'));
  EXPECT_NE(e.find("line " + std::to_string(header_lines + 1) + ":"), std::string::npos) << e;
  // Blank lines and CRLF line ends are fine.
  std::string crlf;
  for (char c : good.substr(data)) crlf += c == '\n' ? std::string("\r\n\n") : std::string(1, c);
  const auto dir = test::scratch_dir("ply_crlf");
  test::write_bytes(dir / "crlf.ply", good.substr(0, data) + crlf);
  auto r = read_splat_ply(dir / "crlf.ply");
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_TRUE(test::scenes_bitwise_equal(s, *r));
}

TEST(Ply, FaceListLengthIsNotAllocated) {
  // A face element before the vertices whose list claims 2^32-1 items must fail as truncated.
  std::string bytes = "ply\nformat binary_little_endian 1.0\nelement face 1\nproperty list uint uchar idx\n";
  const SplatScene s = test::random_scene(1, 0);
  std::string vertex = test::write_test_ply(s, {});
  vertex = vertex.substr(vertex.find("element vertex"));
  bytes += vertex.substr(0, vertex.find("end_header\n") + 11);
  const uint32_t len = 0xffffffffu;
  bytes.append(reinterpret_cast<const char*>(&len), 4);
  bytes += std::string(80, '\0');
  const std::string e = read_error("facelist.ply", bytes);
  EXPECT_NE(e.find("truncated inside element 'face'"), std::string::npos) << e;
}

TEST(Ply, WriterRefusesInconsistentScene) {
  SplatScene s = test::random_scene(3, 1);
  s.sh.pop_back();
  auto st = write_splat_ply(test::scratch_dir("ply_incons") / "x.ply", s);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("do not match"), std::string::npos);
}

}  // namespace
}  // namespace cine
