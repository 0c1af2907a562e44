// Picking on hand-built scenes whose answer is known: which Gaussian first makes the ray half
// opaque, where the surface point is, front-to-back order independent of the array order, misses,
// and a tilted flat disk whose surface point (the ray-plane intersection) is not its centre.
#include "cine/render/pick.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "cine/render/raster_cpu.h"
#include "hand_scene.h"

namespace cine {
namespace {

const Eigen::Vector3f kGrey(0.5f, 0.5f, 0.5f);

TEST(Pick, PixelRayPassesThroughTheProjectedPoint) {
  const Camera cam = Camera::look_at({1, -2, 3}, {0, 0, 0}, {0, 0, 1}, 50.f, 120, 80);
  SplatScene s;
  const Eigen::Vector3f p(0.3f, 0.2f, -0.1f);
  test::add_splat(s, p, {0.01f, 0.01f, 0.01f}, 0.9f, kGrey);
  const ProjectedSplat proj = project_splat(s, 0, cam);
  ASSERT_TRUE(proj.visible());
  const Ray ray = pixel_ray(cam, proj.mean2d[0], proj.mean2d[1]);
  EXPECT_NEAR(ray.direction.norm(), 1.f, 1e-6f);
  EXPECT_LT((ray.origin - cam.center()).norm(), 1e-6f);
  const Eigen::Vector3f to_p = p - ray.origin;
  EXPECT_LT((to_p - to_p.dot(ray.direction) * ray.direction).norm(), 1e-5f);
}

TEST(Pick, OneOpaqueGaussianOnTheAxis) {
  SplatScene s;
  test::add_splat(s, {0, 0, 5}, {0.3f, 0.3f, 0.3f}, 0.95f, kGrey);
  const Camera cam = test::axis_camera(65, 60.f);  // centre pixel 32 is on the optical axis
  for (const PickResult& r : {pick_ray(s, cam, 32, 32), pick_rendered(s, cam, 32, 32)}) {
    ASSERT_TRUE(r.hit);
    EXPECT_EQ(r.gaussian, 0u);
    EXPECT_NEAR(r.depth, 5.f, 1e-4f);
    EXPECT_LT((r.point - Eigen::Vector3f(0, 0, 5)).norm(), 1e-4f);
    EXPECT_NEAR(r.opacity, 0.95f, 2e-3f);  // the peak density on the axis is 1
  }
  // A pixel far outside the Gaussian: nothing there.
  EXPECT_FALSE(pick_ray(s, cam, 1, 1).hit);
  EXPECT_FALSE(pick_rendered(s, cam, 1, 1).hit);
}

TEST(Pick, FirstGaussianToReachHalfOpacityInDepthOrder) {
  const Camera cam = test::axis_camera(65, 60.f);
  for (bool back_first : {false, true}) {  // array order must not matter
    SplatScene s;
    auto add_front = [&] { test::add_splat(s, {0, 0, 3}, {0.2f, 0.2f, 0.2f}, 0.3f, kGrey); };
    auto add_back = [&] { test::add_splat(s, {0, 0, 6}, {0.4f, 0.4f, 0.4f}, 0.9f, kGrey); };
    if (back_first) add_back(), add_front();
    else add_front(), add_back();
    const size_t front = back_first ? 1 : 0, back = 1 - front;
    for (const PickResult& r : {pick_ray(s, cam, 32, 32), pick_rendered(s, cam, 32, 32)}) {
      ASSERT_TRUE(r.hit);
      EXPECT_EQ(r.gaussian, back) << "a 30% veil in front is seen through";
      EXPECT_NEAR(r.depth, 6.f, 1e-3f);
      EXPECT_NEAR(r.opacity, 1.f - 0.7f * 0.1f, 3e-3f);
    }
    PickOptions faint;
    faint.threshold = 0.25f;
    EXPECT_EQ(pick_ray(s, cam, 32, 32, faint).gaussian, front);
    EXPECT_EQ(pick_rendered(s, cam, 32, 32, faint).gaussian, front);
  }
}

TEST(Pick, BehindTheCameraIsNeverPicked) {
  SplatScene s;
  test::add_splat(s, {0, 0, -4}, {0.5f, 0.5f, 0.5f}, 0.99f, kGrey);
  test::add_splat(s, {0, 0, 0.1f}, {0.05f, 0.05f, 0.05f}, 0.99f, kGrey);  // inside the near plane
  test::add_splat(s, {0, 0, 8}, {0.5f, 0.5f, 0.5f}, 0.99f, kGrey);
  const Camera cam = test::axis_camera(65, 60.f);
  EXPECT_EQ(pick_ray(s, cam, 32, 32).gaussian, 2u);
  EXPECT_EQ(pick_rendered(s, cam, 32, 32).gaussian, 2u);
}

TEST(Pick, RayQueryFindsTheSurfaceOfATiltedDisk) {
  // A flat disk (thickness 1 mm) through (0, 0, 5), tilted 40 degrees about x. Off the centre the
  // surface point is the ray-plane intersection, nearer or farther than the centre's depth.
  SplatScene s;
  const Eigen::Quaternionf q(Eigen::AngleAxisf(40.f * float(M_PI) / 180.f, Eigen::Vector3f::UnitX()));
  test::add_splat(s, {0, 0, 5}, {1.f, 1.f, 0.001f}, 0.99f, kGrey, Eigen::Vector4f(q.w(), q.x(), q.y(), q.z()));
  const Camera cam = test::axis_camera(65, 60.f);
  const Eigen::Vector3f normal = q * Eigen::Vector3f::UnitZ();
  for (const int py : {26, 29, 35, 38}) {
    const Ray ray = pixel_ray(cam, 32, float(py));
    const float t = (Eigen::Vector3f(0, 0, 5) - ray.origin).dot(normal) / ray.direction.dot(normal);
    const Eigen::Vector3f expected = ray.origin + t * ray.direction;
    const PickResult r = pick_ray(s, cam, 32, float(py));
    ASSERT_TRUE(r.hit) << py;
    EXPECT_LT((r.point - expected).norm(), 2e-3f) << "pixel row " << py;
    // The rasterizer's pick gives the ray at the centre's depth (5), as the depth map has it, and
    // with surface_point the same point as the ray query.
    const PickResult rr = pick_rendered(s, cam, 32, py);
    ASSERT_TRUE(rr.hit) << py;
    EXPECT_NEAR(rr.depth, 5.f, 1e-4f);
    PickOptions surface;
    surface.surface_point = true;
    const PickResult rs = pick_rendered(s, cam, 32, py, surface);
    EXPECT_EQ(rs.gaussian, 0u);
    EXPECT_LT((rs.point - expected).norm(), 2e-3f) << "pixel row " << py;
    EXPECT_GT(std::abs(expected.z() - 5.f), 0.1f) << "the test must tell the two apart";
  }
}

TEST(Pick, BrushPaintsTheVisibleSurfaceOrThroughIt) {
  // Two opaque Gaussians on the axis (the back one hidden by the front one), one faint veil in
  // front of them, and one beside them outside the brush.
  SplatScene s;
  test::add_splat(s, {0, 0, 6}, {0.4f, 0.4f, 0.4f}, 0.95f, kGrey);         // 0: hidden
  test::add_splat(s, {0, 0, 3}, {0.5f, 0.5f, 0.5f}, 0.99f, kGrey);         // 1: the surface, 10 px sigma
  test::add_splat(s, {0, 0, 2}, {0.2f, 0.2f, 0.2f}, 0.02f, kGrey);         // 2: a 2% veil
  test::add_splat(s, {1.5f, 0, 3}, {0.05f, 0.05f, 0.05f}, 0.95f, kGrey);   // 3: 30 px to the side
  const Camera cam = test::axis_camera(65, 60.f);
  EXPECT_EQ(brush_select(s, cam, 32, 32, 2), std::vector<uint32_t>({1}));
  BrushOptions through;
  through.through = true;
  EXPECT_EQ(brush_select(s, cam, 32, 32, 2, through), std::vector<uint32_t>({0, 1, 2}));
  EXPECT_EQ(brush_select(s, cam, 62, 32, 3), std::vector<uint32_t>({3}));
  EXPECT_TRUE(brush_select(s, cam, 5, 60, 2).empty());  // over the background
}

}  // namespace
}  // namespace cine
