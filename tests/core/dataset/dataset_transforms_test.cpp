#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <fstream>

#include "cine/dataset/dataset.h"
#include "test_support.h"

namespace cine {
namespace {

void write_text(const std::filesystem::path& p, const std::string& s) { std::ofstream(p) << s; }

TEST(NerfSynthetic, LegoCamerasLookAtTheObject) {
  CINE_REQUIRE_SHARED(root, "nerf_synthetic/lego");
  auto d = load_dataset(root);
  ASSERT_TRUE(d.ok()) << d.message();
  EXPECT_EQ(d->kind, "nerf_synthetic");
  EXPECT_EQ(d->views.size(), 87u);  // every 8th training view is absent from the json and the folder
  EXPECT_EQ(d->missing_images, 0u);
  EXPECT_EQ(d->views[0].name, "r_1");
  EXPECT_EQ(d->views[0].image_path, std::filesystem::absolute(root / "train/r_1.png").lexically_normal());
  for (const DatasetView& v : d->views) {
    const Camera& c = v.camera;
    EXPECT_EQ(c.width, 800);
    EXPECT_NEAR(c.fx, 0.5 * 800 / std::tan(0.5 * 0.6911112070083618), 1e-2);
    EXPECT_FLOAT_EQ(c.cx, 400.f);
    // The Blender cameras sit on a sphere of radius ~4 and look at the origin: in OpenCV axes the
    // origin is straight ahead (positive z, near the image centre).
    EXPECT_NEAR(c.center().norm(), 4.03f, 0.05f) << v.name;
    const Eigen::Vector3f o = c.to_camera(Eigen::Vector3f::Zero());
    EXPECT_GT(o.z(), 3.9f) << v.name;
    EXPECT_NEAR(c.fx * o.x() / o.z() + c.cx, 400.f, 2.f) << v.name;
    EXPECT_NEAR(c.fy * o.y() / o.z() + c.cy, 400.f, 2.f) << v.name;
    EXPECT_NEAR(c.R.determinant(), 1.f, 1e-4);
  }
  // r_1: world z is up; the camera is above the ground plane, so world up points up in the image (-y).
  const Eigen::Vector3f up_in_cam = d->views[0].camera.R * Eigen::Vector3f::UnitZ();
  EXPECT_LT(up_in_cam.y(), 0.f);
}

TEST(NerfSynthetic, ImageCompositedAndDownscaled) {
  CINE_REQUIRE_SHARED(root, "nerf_synthetic/lego");
  DatasetOptions opt;
  opt.downscale = 8;
  opt.background = Eigen::Vector3f(0.f, 0.25f, 1.f);
  auto d = load_dataset(root / "transforms_train.json", opt);
  ASSERT_TRUE(d.ok()) << d.message();
  EXPECT_EQ(d->views[0].camera.width, 100);
  EXPECT_NEAR(d->views[0].camera.fx, 1111.11f / 8, 0.01f);
  auto img = load_view_image(*d, d->views[0]);
  ASSERT_TRUE(img.ok()) << img.message();
  EXPECT_EQ(img->width, 100);
  EXPECT_EQ(img->channels, 3);
  // The corner is transparent in the PNG: it shows the background.
  EXPECT_NEAR(img->at(0, 0, 0), 0.f, 1e-3);
  EXPECT_NEAR(img->at(0, 0, 1), 0.25f, 1e-3);
  EXPECT_NEAR(img->at(0, 0, 2), 1.f, 1e-3);
  // The centre is the (opaque) model, not the background.
  EXPECT_GT(std::abs(img->at(50, 50, 2) - 1.f), 0.05f);
}

TEST(NerfSynthetic, MissingSplitIsNamed) {
  CINE_REQUIRE_SHARED(root, "nerf_synthetic/lego");
  DatasetOptions opt;
  opt.split = "test";
  auto d = load_dataset(root, opt);
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.message().find("no transforms_test.json"), std::string::npos) << d.message();
}

// A tiny instant-ngp folder: 3 frames, one of whose images is missing, one with its own focal length.
std::filesystem::path make_ngp(const std::string& name, const std::string& extra_top = "") {
  const auto dir = test::scratch_dir(name);
  std::filesystem::create_directories(dir / "images");
  for (const char* f : {"a.png", "c.png"}) {
    Image im(8, 6, 4, 0.5f);
    (void)write_png(dir / "images" / f, im);
  }
  write_text(dir / "transforms.json", R"({
    "fl_x": 10.0, "fl_y": 11.0, "cx": 4.5, "cy": 2.5, "w": 8, "h": 6, )" + extra_top + R"(
    "frames": [
      {"file_path": "images/a.png", "transform_matrix": [[1,0,0,0],[0,1,0,0],[0,0,1,5],[0,0,0,1]]},
      {"file_path": "images/b.png", "transform_matrix": [[1,0,0,0],[0,1,0,0],[0,0,1,5],[0,0,0,1]]},
      {"file_path": "images/c.png", "fl_x": 20.0, "transform_matrix": [[1,0,0,1],[0,1,0,0],[0,0,1,5],[0,0,0,1]]}
    ]})");
  return dir;
}

// Loads with skip_missing_images (make_ngp's b.png is missing).
Result<Dataset> load_skipping(const std::filesystem::path& path) {
  DatasetOptions opt;
  opt.skip_missing_images = true;
  return load_dataset(path, opt);
}

TEST(InstantNgp, IntrinsicsOverridesAndMissingImages) {
  const auto dir = make_ngp("ngp_basic");
  auto refused = load_dataset(dir);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.message().find("transforms.json: 1 of 3 listed images are missing: " + (dir / "images/b.png").string()),
            std::string::npos) << refused.message();
  auto d = load_skipping(dir);
  ASSERT_TRUE(d.ok()) << d.message();
  EXPECT_EQ(d->kind, "instant_ngp");
  ASSERT_EQ(d->views.size(), 2u);
  EXPECT_EQ(d->missing_images, 1u);
  const Camera& a = d->views[0].camera;
  EXPECT_FLOAT_EQ(a.fx, 10.f);
  EXPECT_FLOAT_EQ(a.fy, 11.f);
  EXPECT_FLOAT_EQ(a.cx, 4.5f);
  EXPECT_FLOAT_EQ(a.cy, 2.5f);
  EXPECT_EQ(a.width, 8);
  // OpenGL c2w at z = 5 looking down -z: the world origin is 5 units in front (OpenCV +z).
  EXPECT_NEAR(a.to_camera(Eigen::Vector3f::Zero()).z(), 5.f, 1e-6);
  EXPECT_FLOAT_EQ(d->views[1].camera.fx, 20.f);
  EXPECT_NEAR(d->views[1].camera.center().x(), 1.f, 1e-6);
  auto img = load_view_image(*d, d->views[1]);
  ASSERT_TRUE(img.ok()) << img.message();
  EXPECT_NEAR(img->at(3, 3, 0), 0.5f * 0.5f + 0.5f, 3e-3);  // 0.5 grey at alpha 0.5 on white
}

TEST(InstantNgp, DistortedFramesBecomePinholeViews) {
  const auto dir = make_ngp("ngp_distorted", "\"k1\": -0.05, \"p1\": 0.001,");
  auto d = load_skipping(dir);
  ASSERT_TRUE(d.ok()) << d.message();
  const DatasetView& v = d->views[0];
  ASSERT_TRUE(v.undistortion.has_value());
  EXPECT_EQ(v.undistortion->source.lens.kind, LensDistortion::Kind::radial_tangential);
  EXPECT_DOUBLE_EQ(v.undistortion->source.lens.k[0], -0.05);
  EXPECT_DOUBLE_EQ(v.undistortion->source.lens.p1, 0.001);
  EXPECT_FLOAT_EQ(v.camera.fx, float(v.undistortion->pinhole.fx));
  auto img = load_view(*d, v);
  ASSERT_TRUE(img.ok()) << img.message();
  EXPECT_EQ(img->image.width, 8);
  ASSERT_EQ(img->weight.width, 8);  // undistorted views carry the weights of valid pixels
  // The frame camera a render uses is the same pinhole.
  auto frame = transforms_frame_camera(dir / "transforms.json", 0);
  ASSERT_TRUE(frame.ok()) << frame.message();
  EXPECT_FLOAT_EQ(frame->fx, v.camera.fx);
  EXPECT_FLOAT_EQ(frame->cy, v.camera.cy);

  const auto fish = make_ngp("ngp_fisheye", "\"is_fisheye\": true, \"k1\": 0.01, \"k2\": -0.002,");
  d = load_skipping(fish);
  ASSERT_TRUE(d.ok()) << d.message();
  ASSERT_TRUE(d->views[0].undistortion.has_value());
  EXPECT_EQ(d->views[0].undistortion->source.lens.kind, LensDistortion::Kind::fisheye);

  const auto bad = make_ngp("ngp_bad_model", "\"camera_model\": \"EQUIRECTANGULAR\",");
  d = load_skipping(bad);
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.message().find("transforms.json: /camera_model: unknown camera model 'EQUIRECTANGULAR'"), std::string::npos)
      << d.message();
  const auto tangential_fisheye = make_ngp("ngp_bad_fisheye", "\"is_fisheye\": true, \"p2\": 0.1,");
  d = load_skipping(tangential_fisheye);
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.message().find("p1/p2 (tangential distortion) are set on a fisheye camera"), std::string::npos) << d.message();
}

TEST(InstantNgp, FramesOfDifferentSizesAreNamed) {
  const auto dir = make_ngp("ngp_sizes");
  write_text(dir / "transforms.json", R"({"fl_x": 10.0,
    "frames": [
      {"file_path": "images/a.png", "transform_matrix": [[1,0,0,0],[0,1,0,0],[0,0,1,5],[0,0,0,1]]},
      {"file_path": "images/c.png", "w": 16, "h": 12, "transform_matrix": [[1,0,0,0],[0,1,0,0],[0,0,1,5],[0,0,0,1]]}
    ]})");
  auto d = load_dataset(dir);
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.message().find("transforms.json: /frames/1: frame is 16x12"), std::string::npos) << d.message();
  EXPECT_NE(d.message().find("but /frames/0 is 8x6"), std::string::npos) << d.message();
}

TEST(Transforms, JsonErrorsNameFileAndPath) {
  const auto dir = test::scratch_dir("transforms_bad");
  write_text(dir / "transforms_train.json", R"({"camera_angle_x": 0.7, "frames": [)"
                                            R"({"file_path": "a", "transform_matrix": [[1,0,0,0],[0,1,0,0],[0,0,1,0]]}]})");
  auto d = load_dataset(dir);
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.message().find("transforms_train.json: /frames/0/transform_matrix: expected a 4x4 array of numbers"),
            std::string::npos) << d.message();

  write_text(dir / "transforms_train.json", R"({"camera_angle_x": "wide", "frames": []})");
  d = load_dataset(dir);
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.message().find("no usable frames"), std::string::npos) << d.message();

  write_text(dir / "transforms_train.json", R"({"camera_angle_x": 0.7, "frames": [{"file_path": 3}]})");
  d = load_dataset(dir);
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.message().find("/frames/0/file_path: expected a string, found number"), std::string::npos) << d.message();

  write_text(dir / "transforms_train.json", "{\"frames\": [\n  {\"file_path\": \"a\",}\n]}");
  d = load_dataset(dir);
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.message().find("transforms_train.json: malformed JSON at byte"), std::string::npos) << d.message();
}

// One frame's camera for rendering (cinesplat-cli render --transforms F --frame N).
TEST(TransformsFrameCamera, LegoFrameZeroFromRealFile) {
  CINE_REQUIRE_SHARED(json, "nerf_synthetic/lego/transforms_train.json");
  auto cam = transforms_frame_camera(json, 0);
  ASSERT_TRUE(cam.ok()) << cam.message();
  EXPECT_EQ(cam->width, 800);  // from the PNG header of ./train/r_1.png
  EXPECT_EQ(cam->height, 800);
  const double angle_x = 0.6911112070083618;
  EXPECT_NEAR(cam->fx, 0.5 * 800 / std::tan(0.5 * angle_x), 1e-3);
  EXPECT_FLOAT_EQ(cam->cx, 400.f);
  // transform_matrix of frame 0: the camera centre is its last column, it looks along -(third column).
  EXPECT_NEAR(cam->center().x(), -1.398659110069275, 1e-5);
  EXPECT_NEAR(cam->center().y(), 3.5542497634887695, 1e-5);
  EXPECT_NEAR(cam->center().z(), 1.2888214588165283, 1e-5);
  const Eigen::Vector3f forward = cam->R.row(2).transpose();
  EXPECT_NEAR(forward.x(), 0.34696459770202637, 1e-5);
  EXPECT_NEAR(forward.y(), -0.8817007541656494, 1e-5);
  // A requested size overrides the PNG's and scales the focal length with the width.
  auto small = transforms_frame_camera(json, 0, 200, 100);
  ASSERT_TRUE(small.ok());
  EXPECT_NEAR(small->fx, cam->fx / 4, 1e-3);
  EXPECT_FLOAT_EQ(small->cy, 50.f);
}

TEST(TransformsFrameCamera, ErrorsNameFileAndJsonPath) {
  const auto dir = test::scratch_dir("frame_camera_errors");
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return dir / name;
  };
  auto bad_json = transforms_frame_camera(write("a.json", "{\"camera_angle_x\": 0.7, \"frames\": ["), 0);
  ASSERT_FALSE(bad_json.ok());
  EXPECT_NE(bad_json.message().find("a.json: malformed JSON at byte"), std::string::npos) << bad_json.message();
  auto no_frame = transforms_frame_camera(write("b.json", "{\"camera_angle_x\": 0.7, \"frames\": []}"), 3);
  ASSERT_FALSE(no_frame.ok());
  EXPECT_NE(no_frame.message().find("b.json: /frames/3: no such frame (the file has 0 frames)"), std::string::npos) << no_frame.message();
  auto bad_matrix = transforms_frame_camera(
      write("c.json", "{\"camera_angle_x\": 0.7, \"frames\": [{\"transform_matrix\": [[1,0,0,0],[0,1,0,0],[0,0,\"x\",0],[0,0,0,1]]}]}"), 0);
  ASSERT_FALSE(bad_matrix.ok());
  EXPECT_NE(bad_matrix.message().find("c.json: /frames/0/transform_matrix/2/2: expected a number"), std::string::npos)
      << bad_matrix.message();
  auto no_angle = transforms_frame_camera(
      write("d.json", "{\"frames\": [{\"transform_matrix\": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}]}"), 0);
  ASSERT_FALSE(no_angle.ok());
  EXPECT_NE(no_angle.message().find("d.json: /frames/0: no focal length: expected fl_x or camera_angle_x"), std::string::npos)
      << no_angle.message();
  // No image next to it: 800 x 800.
  auto ok = transforms_frame_camera(write("e.json", "{\"camera_angle_x\": 0.7, \"frames\": [{\"file_path\": \"./none\", "
                                        "\"transform_matrix\": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}]}"), 0);
  ASSERT_TRUE(ok.ok()) << ok.message();
  EXPECT_EQ(ok->width, 800);
}

// instant-ngp intrinsics in pixels belong to the file's w x h; a frame whose image is absent still has a camera.
TEST(TransformsFrameCamera, PixelIntrinsicsScaleWithTheRequestedSize) {
  const auto json = make_ngp("ngp_frame_camera") / "transforms.json";
  auto own = transforms_frame_camera(json, 1);  // images/b.png is missing
  ASSERT_TRUE(own.ok()) << own.message();
  EXPECT_EQ(own->width, 8);
  EXPECT_EQ(own->height, 6);
  EXPECT_FLOAT_EQ(own->fx, 10.f);
  EXPECT_FLOAT_EQ(own->cy, 2.5f);
  auto twice = transforms_frame_camera(json, 2, 16, 12);
  ASSERT_TRUE(twice.ok()) << twice.message();
  EXPECT_FLOAT_EQ(twice->fx, 40.f);  // the frame's own fl_x 20, at twice the size
  EXPECT_FLOAT_EQ(twice->fy, 22.f);
  EXPECT_FLOAT_EQ(twice->cx, 9.f);
}

}  // namespace
}  // namespace cine
