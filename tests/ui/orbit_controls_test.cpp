#include "cine/ui/orbit_controls.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

TEST(OrbitControls, DragRotatesWheelZoomsElevationIsClamped) {
  cine::OrbitCamera o;
  o.distance = 2.f;
  EXPECT_FALSE(cine::ui::apply_orbit_input(o, {}));
  EXPECT_TRUE(cine::ui::apply_orbit_input(o, {10.f, 0.f, 0.f}));
  EXPECT_FLOAT_EQ(o.azimuth_deg, 45.f - 3.f);
  EXPECT_TRUE(cine::ui::apply_orbit_input(o, {0.f, 0.f, 2.f}));
  EXPECT_NEAR(o.distance, 2.f * 0.81f, 1e-6f);
  cine::ui::apply_orbit_input(o, {0.f, 10000.f, 0.f});
  EXPECT_FLOAT_EQ(o.elevation_deg, 89.f);
  // The eye stays on the sphere around the target.
  EXPECT_NEAR((o.eye() - o.target).norm(), o.distance, 1e-5f);
}

}  // namespace

namespace {

// A viewport 320 x 200 render pixels shown at twice that, with its corner at (340, 20) in the window.
cine::ui::ViewProjection view_of(const cine::OrbitCamera& o) {
  cine::ui::ViewProjection v;
  v.camera = o.camera(320, 200);
  v.origin = {340.f, 20.f};
  v.scale = 2.f;
  return v;
}

cine::OrbitCamera tilted() {
  cine::OrbitCamera o;
  o.target = {0.2f, -0.1f, 0.3f};
  o.distance = 2.f;
  o.azimuth_deg = 30.f, o.elevation_deg = 20.f;
  return o;
}

TEST(OrbitControls, WheelZoomKeepsTheSurfacePointUnderTheCursor) {
  const Eigen::Vector2f mouse(560.f, 150.f);  // off the view's centre (660, 220)
  for (const float steps : {1.f, -1.f, 3.f}) {
    cine::OrbitCamera o = tilted();
    const cine::ui::ViewProjection before = view_of(o);
    const Eigen::Vector3f p = cine::ui::zoom_point_under(before, mouse, 1.6f, o.target);
    ASSERT_NEAR(before.depth(p), 1.6f, 1e-5f);
    ASSERT_LT((*before.to_window(p) - mouse).norm(), 1e-3f);
    const float eye_to_p = (o.eye() - p).norm();
    cine::ui::OrbitInput in;
    in.wheel = steps;
    in.zoom_point = p;
    ASSERT_TRUE(cine::ui::apply_orbit_input(o, in));
    EXPECT_NEAR(o.distance, 2.f * std::pow(0.9f, steps), 1e-5f);
    // The point stays under the cursor, and the eye went toward it (or away) by the zoom factor.
    const auto after = view_of(o).to_window(p);
    ASSERT_TRUE(after);
    EXPECT_LT((*after - mouse).norm(), 0.01f) << steps << " steps";
    EXPECT_NEAR((o.eye() - p).norm(), eye_to_p * std::pow(0.9f, steps), 1e-4f);
    // The view direction is unchanged: only the eye moved.
    EXPECT_NEAR(o.azimuth_deg, 30.f, 1e-6f);
    EXPECT_NEAR(o.elevation_deg, 20.f, 1e-6f);
  }
}

TEST(OrbitControls, WheelZoomOffTheSplatsUsesTheTargetsDepthAndWithoutAPointTheTarget) {
  cine::OrbitCamera o = tilted();
  const cine::ui::ViewProjection v = view_of(o);
  const Eigen::Vector2f mouse(420.f, 300.f);
  const Eigen::Vector3f p = cine::ui::zoom_point_under(v, mouse, std::nullopt, o.target);
  EXPECT_NEAR(v.depth(p), v.depth(o.target), 1e-5f);
  EXPECT_LT((*v.to_window(p) - mouse).norm(), 1e-3f);
  cine::ui::OrbitInput in;
  in.wheel = 2.f;
  in.zoom_point = p;
  cine::ui::apply_orbit_input(o, in);
  EXPECT_LT((*view_of(o).to_window(p) - mouse).norm(), 0.01f);
  EXPECT_GT((o.target - tilted().target).norm(), 1e-3f) << "the pivot follows the zoom";
  // No zoom point: the old zoom toward the target (it stays put).
  cine::OrbitCamera t = tilted();
  in.zoom_point.reset();
  cine::ui::apply_orbit_input(t, in);
  EXPECT_EQ(t.target, tilted().target);
  EXPECT_NEAR(t.distance, 2.f * 0.81f, 1e-5f);
}

}  // namespace
