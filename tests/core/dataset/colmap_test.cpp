#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdio>
#include <fstream>
#include <map>

#include "cine/dataset/colmap.h"
#include "cine/dataset/dataset.h"
#include "core/io/ply_fixture.h"
#include "test_support.h"

namespace cine {
namespace {

namespace fs = std::filesystem;

// Writes a model in COLMAP's text format (as `colmap model_converter --output_type TXT` would).
void write_text_model(const ColmapModel& m, const fs::path& dir, const std::string& camera_model_override = "") {
  fs::create_directories(dir);
  std::ofstream cams(dir / "cameras.txt"), ims(dir / "images.txt"), pts(dir / "points3D.txt");
  cams.precision(17);
  ims.precision(17);
  pts.precision(17);
  cams << "# Camera list with one line of data per camera:\n";
  for (const auto& c : m.cameras) {
    cams << c.id << " " << (camera_model_override.empty() ? c.model : camera_model_override) << " " << c.width << " " << c.height;
    for (double p : c.params) cams << " " << p;
    if (camera_model_override == "OPENCV") cams << " 0.01 0 0 0";
    cams << "\n";
  }
  ims << "# Image list with two lines of data per image:\n";
  for (const auto& im : m.images) {
    ims << im.id << " " << im.qvec[0] << " " << im.qvec[1] << " " << im.qvec[2] << " " << im.qvec[3] << " "
        << im.tvec[0] << " " << im.tvec[1] << " " << im.tvec[2] << " " << im.camera_id << " " << im.name << "\n";
    for (size_t k = 0; k < im.points2d.size(); ++k)
      ims << (k ? " " : "") << im.points2d[k].x() << " " << im.points2d[k].y() << " " << im.point3d_ids[k];
    ims << "\n";
  }
  for (const auto& p : m.points) {
    pts << p.id << " " << p.xyz.x() << " " << p.xyz.y() << " " << p.xyz.z() << " " << int(p.rgb[0]) << " "
        << int(p.rgb[1]) << " " << int(p.rgb[2]) << " " << p.error;
    for (auto [i, k] : p.track) pts << " " << i << " " << k;
    pts << "\n";
  }
}

TEST(Colmap, ProjectedPointsMatchTheirObservations) {
  CINE_REQUIRE_SHARED(root, "colmap/house23");
  auto m = read_colmap_model(root / "sparse/0");
  ASSERT_TRUE(m.ok()) << m.message();
  EXPECT_EQ(m->format, "binary");
  EXPECT_EQ(m->images.size(), 23u);
  EXPECT_EQ(m->points.size(), 1443u);
  auto d = load_dataset(root);
  ASSERT_TRUE(d.ok()) << d.message();
  EXPECT_EQ(d->kind, "colmap");
  ASSERT_EQ(d->views.size(), 23u);
  EXPECT_EQ(d->points.size(), 3u * 1443);
  EXPECT_EQ(d->point_colors.size(), 3u * 1443);

  std::map<uint32_t, size_t> view_of_image;
  for (size_t i = 0; i < m->images.size(); ++i) view_of_image[m->images[i].id] = i;  // views keep file order
  std::vector<double> errors;
  for (const ColmapPoint& p : m->points)
    for (auto [image_id, index] : p.track) {
      const size_t v = view_of_image.at(image_id);
      const ColmapImage& im = m->images[v];
      ASSERT_LT(index, im.points2d.size());
      EXPECT_EQ(im.point3d_ids[index], int64_t(p.id));
      const Camera& c = d->views[v].camera;
      const Eigen::Vector3f x = c.to_camera(p.xyz.cast<float>());
      ASSERT_GT(x.z(), 0.f);
      const Eigen::Vector2d uv(c.fx * x.x() / x.z() + c.cx, c.fy * x.y() / x.z() + c.cy);
      errors.push_back((uv - im.points2d[index]).norm());
    }
  ASSERT_GT(errors.size(), 1443u * 2);
  const double med = test::median(errors);
  EXPECT_LT(med, 1.0) << "median reprojection error in pixels";
  std::printf("house23: %zu observations, median reprojection error %.3f px\n", errors.size(), med);
  std::sort(errors.begin(), errors.end());
  EXPECT_LT(errors[errors.size() * 95 / 100], 4.0);
}

TEST(Colmap, TextModelLoadsLikeTheBinaryOneAndDownscales) {
  CINE_REQUIRE_SHARED(root, "colmap/house23");
  auto m = read_colmap_model(root / "sparse/0");
  ASSERT_TRUE(m.ok()) << m.message();
  const fs::path dir = test::scratch_dir("colmap_text");
  write_text_model(*m, dir / "sparse");
  fs::create_directory_symlink(fs::absolute(root / "images"), dir / "images");
  DatasetOptions opt;
  opt.downscale = 4;
  auto t = load_dataset(dir, opt);
  ASSERT_TRUE(t.ok()) << t.message();
  auto b = load_dataset(root, opt);
  ASSERT_TRUE(b.ok()) << b.message();
  ASSERT_EQ(t->views.size(), b->views.size());
  for (size_t i = 0; i < t->views.size(); ++i) {
    EXPECT_EQ(t->views[i].name, b->views[i].name);
    EXPECT_TRUE(t->views[i].camera.R.isApprox(b->views[i].camera.R, 1e-6f));
    EXPECT_FLOAT_EQ(t->views[i].camera.fx, b->views[i].camera.fx);
  }
  EXPECT_TRUE(test::bitwise_equal(t->points, b->points));
  EXPECT_EQ(b->views[0].camera.width, m->cameras[0].width / 4);
  auto img = load_view_image(*b, b->views[0]);
  ASSERT_TRUE(img.ok()) << img.message();
  EXPECT_EQ(img->width, b->views[0].camera.width);
  EXPECT_EQ(img->height, b->views[0].camera.height);
}

TEST(Colmap, DistortedCameraIsUndistortedAndBadModelsAndTruncationReported) {
  CINE_REQUIRE_SHARED(root, "colmap/house23");
  auto m = read_colmap_model(root / "sparse/0");
  ASSERT_TRUE(m.ok()) << m.message();
  const fs::path dir = test::scratch_dir("colmap_radial");
  write_text_model(*m, dir / "sparse" / "0", "OPENCV");  // k1 = 0.01
  fs::create_directory_symlink(fs::absolute(root / "images"), dir / "images");
  DatasetOptions opt;
  opt.downscale = 4;
  auto d = load_dataset(dir, opt);
  ASSERT_TRUE(d.ok()) << d.message();
  ASSERT_TRUE(d->views[0].undistortion.has_value());
  EXPECT_DOUBLE_EQ(d->views[0].undistortion->source.lens.k[0], 0.01);
  // Pincushion (k1 > 0): the pinhole that keeps the photo's border zooms in slightly.
  EXPECT_GT(d->views[0].camera.fx, m->cameras[0].params[0] / 4);
  auto img = load_view(*d, d->views[0]);
  ASSERT_TRUE(img.ok()) << img.message();
  EXPECT_EQ(img->image.width, d->views[0].camera.width);
  ASSERT_EQ(img->weight.width, d->views[0].camera.width);
  size_t valid = 0;
  for (float w : img->weight.pixels) valid += w > 0.999f;
  EXPECT_GT(double(valid), 0.99 * double(img->weight.pixels.size()));

  // An unsupported model names the file, the camera and the model.
  std::string cams = test::read_bytes(dir / "sparse/0/cameras.txt");
  for (size_t at; (at = cams.find("OPENCV")) != std::string::npos;) cams.replace(at, 6, "FOV");
  test::write_bytes(dir / "sparse/0/cameras.txt", cams);
  d = load_dataset(dir);
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.message().find("cameras.txt: camera 1 uses the camera model FOV, which is not supported"), std::string::npos)
      << d.message();

  const fs::path cut = test::scratch_dir("colmap_truncated");
  for (const char* f : {"images.bin", "points3D.bin"}) fs::copy_file(root / "sparse/0" / f, cut / f);
  test::write_bytes(cut / "cameras.bin", test::read_bytes(root / "sparse/0/cameras.bin").substr(0, 30));
  d = load_dataset(cut);
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.message().find("cameras.bin: byte 8: 23 cameras are declared but the file ends at byte 30"),
            std::string::npos) << d.message();
  EXPECT_NE(d.message().find("truncated"), std::string::npos) << d.message();
  // Cut inside the first camera's parameters instead: the offset of the missing value is named.
  std::string one_camera = test::read_bytes(root / "sparse/0/cameras.bin").substr(0, 8 + 24 + 20);
  one_camera[0] = 1;  // declares one camera (count is a little-endian uint64)
  for (int k = 1; k < 8; ++k) one_camera[size_t(k)] = 0;
  test::write_bytes(cut / "cameras.bin", one_camera);
  auto one = read_colmap_model(cut);
  ASSERT_FALSE(one.ok());
  EXPECT_NE(one.message().find("cameras.bin: byte 52: file is truncated (expected the parameters of camera"),
            std::string::npos) << one.message();
}

}  // namespace
}  // namespace cine
