// The export camera paths: the project camera unchanged, a given view, an orbit that turns at
// constant speed around the target and would be back at its start one frame after the end, a
// swing and a dolly that return, and the range checks.
#include "cine/project/export_camera.h"

#include <gtest/gtest.h>

#include "cine/default_view.h"
#include "hand_scene.h"

namespace cine {
namespace {

SplatScene cube_of_points() {
  SplatScene s;
  for (int i = 0; i < 27; ++i)
    test::add_splat(s, {float(i % 3), float(i / 3 % 3), float(i / 9)}, {0.1f, 0.1f, 0.1f}, 0.5f, {0.5f, 0.5f, 0.5f});
  return s;
}

void expect_same_camera(const Camera& a, const Camera& b, float tol) {
  EXPECT_LT((a.center() - b.center()).norm(), tol);
  EXPECT_LT((a.R - b.R).norm(), tol);
  EXPECT_EQ(a.width, b.width);
  EXPECT_FLOAT_EQ(a.fy, b.fy);
}

TEST(ExportCamera, ProjectModeIsTheProjectCameraOnEveryFrame) {
  const SplatScene s = cube_of_points();
  CameraSettings automatic;
  const ExportCameraPath path = export_camera_path({}, automatic, s);
  const Camera expected = three_quarter_view(robust_bounds(s), 90, 60, 40.f, Eigen::Vector3f::UnitZ());
  for (int f : {0, 5}) {
    const Camera c = path.camera(f, 10, 90, 60);
    EXPECT_EQ(c.R, expected.R);
    EXPECT_EQ(c.t, expected.t);
  }
  CameraSettings fixed;
  fixed.automatic = false;
  fixed.eye = {5, 1, 2};
  const Camera c = export_camera_path({}, fixed, s).camera(3, 10, 90, 60);
  expect_same_camera(c, Camera::look_at(fixed.eye, fixed.target, fixed.up, fixed.fov_y_deg, 90, 60), 1e-6f);
}

TEST(ExportCamera, OrbitTurnsAroundTheTargetAtConstantSpeed) {
  const SplatScene s = cube_of_points();
  ExportCameraSettings orbit;
  orbit.mode = ExportCameraSettings::Mode::orbit;
  const ExportCameraPath path = export_camera_path(orbit, CameraSettings{}, s);
  const ViewSpec start = project_view(CameraSettings{}, s);
  const int N = 12;
  // Frame 0 is the project's view; every frame keeps distance and height; steps of 30 degrees.
  expect_same_camera(path.camera(0, N, 64, 64), three_quarter_view(robust_bounds(s), 64, 64), 1e-4f);
  const Eigen::Vector3f up = start.up.normalized();
  auto horizontal = [&](const Eigen::Vector3f& eye) {
    const Eigen::Vector3f v = eye - start.target;
    return Eigen::Vector3f(v - v.dot(up) * up);
  };
  for (int f = 0; f < N; ++f) {
    const Eigen::Vector3f a = path.camera(f, N, 64, 64).center(), b = path.camera((f + 1) % N, N, 64, 64).center();
    EXPECT_NEAR((a - start.target).norm(), (start.eye - start.target).norm(), 1e-4f);
    EXPECT_NEAR((a - start.target).dot(up), (start.eye - start.target).dot(up), 1e-4f);
    const float cosang = horizontal(a).normalized().dot(horizontal(b).normalized());
    EXPECT_NEAR(cosang, std::cos(30.f * float(M_PI) / 180.f), 1e-4f) << "frame " << f;
  }
}

TEST(ExportCamera, SwingAndDollyReturnToTheStart) {
  const SplatScene s = cube_of_points();
  ExportCameraSettings swing;
  swing.mode = ExportCameraSettings::Mode::orbit;
  swing.orbit_degrees = 40;
  swing.has_view = true;
  swing.eye = {6, 0, 1};
  swing.target = {1, 1, 1};
  const ExportCameraPath sp = export_camera_path(swing, CameraSettings{}, s);
  const int N = 16;
  const Eigen::Vector3f e0 = sp.camera(0, N, 64, 64).center();
  EXPECT_LT((e0 - swing.eye).norm(), 1e-4f);
  // A quarter in: the swing's extreme, 20 degrees around the vertical axis through the target.
  const Eigen::Vector3f q = sp.camera(N / 4, N, 64, 64).center() - swing.target;
  EXPECT_NEAR((std::atan2(q.y(), q.x()) - std::atan2(-1.f, 5.f)) * 180.f / float(M_PI), 20.f, 1e-3f);
  EXPECT_LT((sp.camera(N - 1, N, 64, 64).center() - e0).norm(), (sp.camera(N / 4, N, 64, 64).center() - e0).norm());

  ExportCameraSettings dolly = swing;
  dolly.mode = ExportCameraSettings::Mode::dolly;
  dolly.dolly = 0.25;
  const ExportCameraPath dp = export_camera_path(dolly, CameraSettings{}, s);
  const float d0 = (swing.eye - swing.target).norm();
  EXPECT_NEAR((dp.camera(0, N, 64, 64).center() - swing.target).norm(), d0, 1e-4f);
  EXPECT_NEAR((dp.camera(N / 2, N, 64, 64).center() - swing.target).norm(), 0.75f * d0, 1e-4f);
  EXPECT_NEAR((dp.camera(N / 4, N, 64, 64).center() - swing.target).norm(), 0.875f * d0, 1e-4f);
  // The view direction never changes in a dolly.
  EXPECT_LT((dp.camera(5, N, 64, 64).R - dp.camera(0, N, 64, 64).R).norm(), 1e-5f);
}

TEST(ExportCamera, GivenViewAndRangeChecks) {
  const SplatScene s = cube_of_points();
  ExportCameraSettings view;
  view.mode = ExportCameraSettings::Mode::view;
  EXPECT_FALSE(check_export_camera(view, "/export/camera").ok());
  EXPECT_NE(check_export_camera(view, "/export/camera").message().find("/export/camera"), std::string::npos);
  view.has_view = true;
  view.eye = {0, -5, 0};
  view.target = {0, 0, 0};
  view.fov_y_deg = 30;
  EXPECT_TRUE(check_export_camera(view, "x").ok());
  expect_same_camera(export_camera_path(view, CameraSettings{}, s).camera(7, 9, 50, 40),
                     Camera::look_at(view.eye, view.target, view.up, 30.f, 50, 40), 1e-6f);
  ExportCameraSettings bad = view;
  bad.dolly = 0.95;
  EXPECT_FALSE(check_export_camera(bad, "x").ok());
  bad = view;
  bad.eye = bad.target;
  EXPECT_FALSE(check_export_camera(bad, "x").ok());
  EXPECT_FALSE(parse_export_camera_mode("spin", "--camera").ok());
  EXPECT_EQ(*parse_export_camera_mode("dolly", "--camera"), ExportCameraSettings::Mode::dolly);
}

}  // namespace
}  // namespace cine
