// Fly navigation and framing (cine/ui/fly_controls.h): looking around keeps the eye where it is
// and turns the view the way the mouse moved; W/A/S/D/Q/E move eye and target together at a speed
// scaled to the scene (shift faster, a stalled frame clamped); framing fits a selection's region.
#include "cine/ui/fly_controls.h"
#include "two_gaussian_state.h"

#include <gtest/gtest.h>

namespace {

using cine::ui::FlyInput;

cine::OrbitCamera start() {
  cine::OrbitCamera o;
  o.target = {1.f, 2.f, 0.5f};
  o.distance = 3.f;
  return o;
}
Eigen::Vector3f forward(const cine::OrbitCamera& o) { return (o.target - o.eye()).normalized(); }
Eigen::Vector3f right(const cine::OrbitCamera& o) {
  const cine::Camera c = o.camera(64, 64);
  return c.R.transpose() * Eigen::Vector3f::UnitX();
}
Eigen::Vector3f down(const cine::OrbitCamera& o) {
  const cine::Camera c = o.camera(64, 64);
  return c.R.transpose() * Eigen::Vector3f::UnitY();
}

TEST(FlyControls, LookingAroundKeepsTheEyeAndTurnsTheViewWithTheMouse) {
  cine::OrbitCamera o = start();
  const Eigen::Vector3f eye = o.eye(), f0 = forward(o), r0 = right(o), d0 = down(o);
  EXPECT_FALSE(cine::ui::apply_fly_input(o, {}));
  FlyInput in;
  in.look_dx = 40.f;
  ASSERT_TRUE(cine::ui::apply_fly_input(o, in));
  EXPECT_LT((o.eye() - eye).norm(), 1e-4f);
  EXPECT_GT(forward(o).dot(r0), 0.05f);  // dragging right looks right
  EXPECT_NEAR(o.distance, 3.f, 1e-6f);
  o = start();
  in = {};
  in.look_dy = 40.f;
  cine::ui::apply_fly_input(o, in);
  EXPECT_LT((o.eye() - eye).norm(), 1e-4f);
  EXPECT_GT(forward(o).dot(d0), 0.05f);  // dragging down looks down
  EXPECT_LT(forward(o).dot(f0), 1.f);
  in.look_dy = 1e5f;
  cine::ui::apply_fly_input(o, in);
  EXPECT_LE(o.elevation_deg, 89.f);
}

TEST(FlyControls, KeysMoveEyeAndTargetAtASceneScaledSpeed) {
  const cine::ui::FlySensitivity s;
  cine::OrbitCamera o = start();
  const Eigen::Vector3f eye = o.eye(), f = forward(o), r = right(o);
  FlyInput in;
  in.forward = 1, in.dt = 0.05f, in.scene_extent = 2.f;
  ASSERT_TRUE(cine::ui::apply_fly_input(o, in));
  const Eigen::Vector3f step = o.eye() - eye;
  EXPECT_NEAR(step.norm(), s.extents_per_second * 2.f * 0.05f, 1e-5f);
  EXPECT_GT(step.normalized().dot(f), 0.999f);
  EXPECT_NEAR((o.target - start().target).norm(), step.norm(), 1e-5f);  // the target comes along

  // Shift is fast_factor times faster; a scene ten times larger, ten times.
  cine::OrbitCamera fast = start(), big = start();
  in.fast = true;
  cine::ui::apply_fly_input(fast, in);
  EXPECT_NEAR((fast.eye() - eye).norm(), s.fast_factor * step.norm(), 1e-4f);
  in.fast = false, in.scene_extent = 20.f;
  cine::ui::apply_fly_input(big, in);
  EXPECT_NEAR((big.eye() - eye).norm(), 10.f * step.norm(), 1e-4f);

  // D goes right, E goes up; a stalled frame moves no more than max_dt.
  cine::OrbitCamera side = start(), up = start(), stall = start();
  in = {};
  in.right = 1, in.dt = 0.05f;
  cine::ui::apply_fly_input(side, in);
  EXPECT_GT((side.eye() - eye).normalized().dot(r), 0.999f);
  in = {};
  in.up = 1, in.dt = 0.05f;
  cine::ui::apply_fly_input(up, in);
  EXPECT_GT((up.eye() - eye).normalized().dot(up.up), 0.999f);
  in = {};
  in.forward = -1, in.dt = 5.f;
  cine::ui::apply_fly_input(stall, in);
  EXPECT_NEAR((stall.eye() - eye).norm(), s.extents_per_second * s.max_dt, 1e-5f);
}

TEST(FlyControls, FramingASelectionFitsItsRegionFromTheSameDirection) {
  const cine::Aabb scene{{-1.f, -1.f, -1.f}, {1.f, 1.f, 1.f}};
  cine::Project p;
  cine::FieldSpec wind;
  wind.region.global = false;
  wind.region.center = {0.5, 0.25, 0};
  wind.region.radius = 0.2, wind.region.falloff = 0.1;
  cine::FieldSpec painted;
  painted.type = cine::FieldType::painted;
  painted.arrows = {{{0, 0, 0}, {0.2, 0, 0}}, {{-0.8, 0, 0}, {0, 0, 0.1}}};
  p.model.fields = {wind, painted};
  cine::AnchorRegion box;
  box.min = {-1, -1, -1}, box.max = {-0.5, -0.5, -0.5};
  p.model.anchors = {box};
  using K = cine::ui::Selection::Kind;
  EXPECT_FALSE(cine::ui::selection_bounds(p, {}, scene));

  auto region = cine::ui::selection_bounds(p, {K::field, 0}, scene);
  ASSERT_TRUE(region);
  EXPECT_TRUE(region->center().isApprox(Eigen::Vector3f(0.5f, 0.25f, 0.f), 1e-5f));
  EXPECT_NEAR(region->size().x(), 0.6f, 1e-5f);
  auto anchor = cine::ui::selection_bounds(p, {K::anchor, 0}, scene);
  ASSERT_TRUE(anchor);
  EXPECT_TRUE(anchor->max.isApprox(Eigen::Vector3f(-0.5f, -0.5f, -0.5f)));
  // One arrow: its tail and head (padded); the whole field: every arrow.
  auto one = cine::ui::selection_bounds(p, {K::arrow, 1, 0}, scene);
  auto all = cine::ui::selection_bounds(p, {K::field, 1}, scene);
  ASSERT_TRUE(one && all);
  EXPECT_LE(one->min.x(), 0.f);
  EXPECT_GE(one->max.x(), 0.2f);
  EXPECT_GT(one->min.x(), -0.5f);
  EXPECT_LE(all->min.x(), -0.8f);

  cine::OrbitCamera o = cine::OrbitCamera::framing(scene, 100, 100);
  o.azimuth_deg = 10.f;
  const cine::OrbitCamera framed = cine::ui::frame_box(o, *region, 100, 100);
  EXPECT_TRUE(framed.target.isApprox(region->center()));
  EXPECT_FLOAT_EQ(framed.azimuth_deg, 10.f);
  EXPECT_LT(framed.distance, o.distance);  // a smaller region comes closer
  EXPECT_NEAR(framed.distance, cine::OrbitCamera::framing(*region, 100, 100).distance, 1e-5f);
}

TEST(FlyControls, FrameSelectionFramesTheSelectedRegionAndNothingWithoutOne) {
  cine::ui::EditorState s = cine::test::two_gaussian_state();
  const auto& scene = s.scene;
  s.view.orbit = cine::OrbitCamera::framing(scene->bounds(), 100, 100);
  s.view.viewport_w = s.view.viewport_h = 100;
  cine::AnchorRegion a;
  a.shape = cine::AnchorRegion::Shape::sphere;
  a.center = {0.5, 0.5, 0.5}, a.radius = 0.1;
  s.doc.project.model.anchors = {a};
  const cine::OrbitCamera before = s.view.orbit;
  cine::ui::apply_actions(s, {cine::ui::frame_selection()});  // nothing selected
  EXPECT_EQ(s.view.orbit.target, before.target);
  EXPECT_EQ(s.view.orbit.distance, before.distance);
  cine::ui::apply_actions(s, {cine::ui::select({cine::ui::Selection::Kind::anchor, 0}), cine::ui::frame_selection()});
  EXPECT_TRUE(s.view.orbit.target.isApprox(Eigen::Vector3f(0.5f, 0.5f, 0.5f)));
  EXPECT_LT(s.view.orbit.distance, 0.2f * before.distance);
  EXPECT_EQ(s.view.orbit.azimuth_deg, before.azimuth_deg);
  cine::ui::apply_actions(s, {cine::ui::set_view_mode(cine::ui::ViewMode::mass)});
  EXPECT_EQ(s.view.mode, cine::ui::ViewMode::mass);
}

}  // namespace
