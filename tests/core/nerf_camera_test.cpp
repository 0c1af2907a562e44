#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "cine/nerf_camera.h"
#include "test_support.h"

namespace cine {
namespace {

TEST(NerfCamera, LegoFrameZeroFromRealFile) {
  CINE_REQUIRE_SHARED(json, "nerf_synthetic/lego/transforms_train.json");
  auto cam = nerf_camera(json, 0);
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
  auto small = nerf_camera(json, 0, 200, 100);
  ASSERT_TRUE(small.ok());
  EXPECT_NEAR(small->fx, cam->fx / 4, 1e-3);
  EXPECT_FLOAT_EQ(small->cy, 50.f);
}

TEST(NerfCamera, ErrorsNameFileAndJsonPath) {
  const auto dir = test::scratch_dir("nerf_camera_errors");
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return dir / name;
  };
  auto bad_json = nerf_camera(write("a.json", "{\"camera_angle_x\": 0.7, \"frames\": ["), 0);
  ASSERT_FALSE(bad_json.ok());
  EXPECT_NE(bad_json.message().find("a.json: not valid JSON"), std::string::npos) << bad_json.message();
  auto no_frame = nerf_camera(write("b.json", "{\"camera_angle_x\": 0.7, \"frames\": []}"), 3);
  ASSERT_FALSE(no_frame.ok());
  EXPECT_NE(no_frame.message().find("frames[3]: no such frame (the file has 0)"), std::string::npos) << no_frame.message();
  auto bad_matrix = nerf_camera(
      write("c.json", "{\"camera_angle_x\": 0.7, \"frames\": [{\"transform_matrix\": [[1,0,0,0],[0,1,0,0],[0,0,\"x\",0],[0,0,0,1]]}]}"), 0);
  ASSERT_FALSE(bad_matrix.ok());
  EXPECT_NE(bad_matrix.message().find("frames[0].transform_matrix[2][2]: expected a number"), std::string::npos)
      << bad_matrix.message();
  auto no_angle = nerf_camera(write("d.json", "{\"frames\": []}"), 0);
  ASSERT_FALSE(no_angle.ok());
  EXPECT_NE(no_angle.message().find("camera_angle_x"), std::string::npos);
  // No image next to it: 800 x 800.
  auto ok = nerf_camera(write("e.json", "{\"camera_angle_x\": 0.7, \"frames\": [{\"file_path\": \"./none\", "
                                        "\"transform_matrix\": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}]}"), 0);
  ASSERT_TRUE(ok.ok()) << ok.message();
  EXPECT_EQ(ok->width, 800);
}

}  // namespace
}  // namespace cine
