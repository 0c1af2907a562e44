// A stroke's arrows on the surface (cine/ui/arrow_paint.h, stroke_arrow): with the depth pick, the
// head lands on the surface under the cursor, so arrows along a tilted surface follow it; a depth
// jump (a leaf far behind), no surface under the head, or the option off keep the head in the
// view plane at the tail's depth. A synthetic depth map: a tilted plane seen by an orbit camera.
#include <gtest/gtest.h>

#include <cmath>

#include "cine/orbit_camera.h"
#include "cine/ui/arrow_paint.h"

namespace {

using cine::ui::DepthAt;
using cine::ui::ViewProjection;

ViewProjection view() {
  cine::OrbitCamera o;
  o.distance = 3.f;
  ViewProjection v;
  v.camera = o.camera(200, 200);
  return v;
}

// The view depth where the ray through window point w meets the plane n . x = offset.
DepthAt plane(const ViewProjection& v, const Eigen::Vector3f& n, float offset) {
  return [v, n, offset](const Eigen::Vector2f& w) -> std::optional<float> {
    const Eigen::Vector3f eye = v.camera.center(), d = v.to_world(w, 1.f) - eye;  // eye + z d is at view depth z
    if (std::abs(n.dot(d)) < 1e-9f) return std::nullopt;
    const float z = (offset - n.dot(eye)) / n.dot(d);
    return z > 0 ? std::optional<float>(z) : std::nullopt;
  };
}

const Eigen::Vector3f kNormal = Eigen::Vector3f(0.3f, -0.5f, 1.f).normalized();

TEST(StrokeSurface, HeadsLandOnTheSurfaceUnderTheCursor) {
  const ViewProjection v = view();
  const DepthAt depth = plane(v, kNormal, 0.f);
  const Eigen::Vector2f a(90, 100), b(120, 95);
  const float za = *depth(a);
  const auto [tail, head] = cine::ui::stroke_arrow(v, depth, a, za, b, true);
  EXPECT_NEAR(kNormal.dot(tail), 0.f, 1e-4f);
  EXPECT_NEAR(kNormal.dot(head), 0.f, 1e-4f) << "the head is on the surface";
  EXPECT_LT((*v.to_window(head) - b).norm(), 1e-3f) << "under the cursor";
  EXPECT_NEAR(v.depth(head), *depth(b), 1e-4f);
  EXPECT_GT(std::abs(v.depth(head) - za), 1e-3f) << "the plane is tilted: the head is not at the tail's depth";
  // Off: the view plane at the tail's depth, still under the cursor.
  const auto [tail2, flat] = cine::ui::stroke_arrow(v, depth, a, za, b, false);
  EXPECT_TRUE(tail2.isApprox(tail, 1e-6f));
  EXPECT_NEAR(v.depth(flat), za, 1e-5f);
  EXPECT_LT((*v.to_window(flat) - b).norm(), 1e-3f);
}

TEST(StrokeSurface, ADepthJumpOrNoSurfaceKeepsTheHeadInTheViewPlane) {
  const ViewProjection v = view();
  const DepthAt near_plane = plane(v, kNormal, 0.f), far_plane = plane(v, kNormal, -2.f);
  const Eigen::Vector2f a(90, 100), b(120, 95);
  const float za = *near_plane(a);
  // The head's pixel shows a surface far behind the tail's: not the same surface.
  const DepthAt jump = [&](const Eigen::Vector2f& w) { return w.x() > 100 ? far_plane(w) : near_plane(w); };
  ASSERT_GT(std::abs(*jump(b) - za), 1.f);
  const auto [t1, h1] = cine::ui::stroke_arrow(v, jump, a, za, b, true);
  EXPECT_NEAR(v.depth(h1), za, 1e-5f);
  const DepthAt none = [&](const Eigen::Vector2f& w) { return w.x() > 100 ? std::optional<float>{} : near_plane(w); };
  const auto [t2, h2] = cine::ui::stroke_arrow(v, none, a, za, b, true);
  EXPECT_NEAR(v.depth(h2), za, 1e-5f);
  const auto [t3, h3] = cine::ui::stroke_arrow(v, DepthAt{}, a, za, b, true);
  EXPECT_NEAR(v.depth(h3), za, 1e-5f);
}

}  // namespace
