#include "cine/orbit_camera.h"

#include <gtest/gtest.h>

#include "cine/default_view.h"

namespace {

TEST(OrbitCamera, DefaultOrbitStartsAtTheThreeQuarterView) {
  cine::Aabb box;
  box.min = {-1, -2, 0};
  box.max = {3, 1, 2};
  for (const Eigen::Vector3f& up : {Eigen::Vector3f(0, 0, 1), Eigen::Vector3f(0, -1, 0)}) {
    const cine::Camera a = cine::three_quarter_view(box, 320, 200, 40.f, up);
    const cine::Camera b = cine::OrbitCamera::framing(box, 320, 200, 40.f, up).camera(320, 200);
    EXPECT_LT((a.R - b.R).norm(), 1e-5f);
    EXPECT_LT((a.center() - b.center()).norm(), 1e-4f);
    EXPECT_EQ(a.fx, b.fx);
  }
}

TEST(OrbitCamera, TurntableFramesAreDistinctAndTheLoopCloses) {
  cine::Aabb box;
  box.max = {1, 1, 1};
  const auto orbit = cine::OrbitCamera::framing(box, 64, 64);
  const int n = 48;
  const cine::Camera first = cine::turntable_camera(orbit, 0, n, 64, 64);
  const cine::Camera wrapped = cine::turntable_camera(orbit, n, n, 64, 64);
  EXPECT_EQ(first.R, wrapped.R);  // frame N is frame 0: a loop renders 0..N-1 only
  EXPECT_EQ(first.t, wrapped.t);
  for (int i = 1; i < n; ++i) {
    const cine::Camera c = cine::turntable_camera(orbit, i, n, 64, 64);
    const cine::Camera prev = cine::turntable_camera(orbit, i - 1, n, 64, 64);
    // Equal steps around the target, at a constant distance.
    EXPECT_NEAR((c.center() - orbit.target).norm(), orbit.distance, 1e-4f);
    EXPECT_NEAR((c.center() - prev.center()).norm(), (first.center() - cine::turntable_camera(orbit, 1, n, 64, 64).center()).norm(), 1e-4f);
  }
}

}  // namespace
