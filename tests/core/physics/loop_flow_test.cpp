// The loop's average 2D motion image (cine/physics/loop_flow.h): a known mean displacement
// projects to the pixels the Gaussians cover, with its direction and size, and the colour wheel
// maps directions and magnitudes as documented.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "cine/physics/loop_flow.h"
#include "physics_scenes.h"

namespace {

TEST(LoopFlow, AKnownMeanDisplacementProjectsWithItsDirectionAndSize) {
  const auto scene = cine::test::blob_scene(1500, 4, {0, 0, 0}, {1, 1, 0.1f}, -4.5f);
  cine::ModelInputs in;
  in.clustering.voxel_size = 0.25;
  auto m = cine::build_physics_model(scene, in);
  ASSERT_TRUE(m) << m.message();
  // Every cluster moves by (0.06, 0.03, 0) on frames 1..N-1 (frame 0 at rest): mean (N-1)/N of it.
  const int N = 8;
  cine::LoopTrajectory loop;
  loop.frames = N;
  loop.poses.assign(N + 1, std::vector<cine::ClusterPose>(m->cluster_count()));
  for (int f = 1; f < N; ++f)
    for (auto& p : loop.poses[f]) p.t[0] = 0.06f, p.t[1] = 0.03f;
  const cine::Camera cam = cine::Camera::look_at({0.5f, 0.5f, 3.f}, {0.5f, 0.5f, 0.f}, {0.f, 1.f, 0.f}, 40.f, 96, 96);
  const cine::LoopFlow flow = cine::loop_flow(scene, *m, loop, cam);
  ASSERT_EQ(flow.flow.size(), 96u * 96u);
  // The expected flow at the centre of the slab, by hand through the camera.
  const Eigen::Vector3f c(0.5f, 0.5f, 0.05f), d = float(N - 1) / N * Eigen::Vector3f(0.06f, 0.03f, 0.f);
  auto px = [&](const Eigen::Vector3f& p) {
    const Eigen::Vector3f x = cam.to_camera(p);
    return Eigen::Vector2f(cam.fx * x.x() / x.z() + cam.cx, cam.fy * x.y() / x.z() + cam.cy);
  };
  const Eigen::Vector2f want = px(c + d) - px(c);
  ASSERT_GT(want.norm(), 1.0f);
  size_t covered = 0;
  for (size_t p = 0; p < flow.flow.size(); ++p) {
    if (!(flow.coverage[p] > 0)) {
      EXPECT_EQ(flow.flow[p], Eigen::Vector2f::Zero());
      continue;
    }
    ++covered;
    EXPECT_NEAR(flow.flow[p].norm(), want.norm(), 0.03 * want.norm()) << p;
    EXPECT_GT(flow.flow[p].normalized().dot(want.normalized()), std::cos(2.0 * M_PI / 180)) << p;
  }
  EXPECT_GT(covered, 96u * 96u / 10);
  EXPECT_NEAR(flow.max_magnitude, want.norm(), 0.03 * want.norm());
  // A rest loop has no flow.
  for (auto& frame : loop.poses) frame.assign(m->cluster_count(), cine::ClusterPose{});
  EXPECT_EQ(cine::loop_flow(scene, *m, loop, cam).max_magnitude, 0.f);
}

TEST(LoopFlow, PerFrameFlowIsEachFramesStepToTheNextAndWrapsAtTheSeam) {
  const auto scene = cine::test::blob_scene(1500, 4, {0, 0, 0}, {1, 1, 0.1f}, -4.5f);
  cine::ModelInputs in;
  in.clustering.voxel_size = 0.25;
  auto m = cine::build_physics_model(scene, in);
  ASSERT_TRUE(m) << m.message();
  // Frame f is displaced by f^2 / 2 * a along x (an accelerating push), so frame f's step to the
  // next is (f + 1/2) a, and the last frame's step back to frame 0 is -(N-1)^2/2 a (the wrap).
  const int N = 6;
  const float a = 0.004f;
  auto x_of = [&](int f) { return 0.5f * float(f * f) * a; };
  cine::LoopTrajectory loop;
  loop.frames = N;
  loop.poses.assign(N + 1, std::vector<cine::ClusterPose>(m->cluster_count()));
  for (int f = 1; f < N; ++f)
    for (auto& p : loop.poses[f]) p.t[0] = x_of(f);
  const cine::Camera cam = cine::Camera::look_at({0.5f, 0.5f, 3.f}, {0.5f, 0.5f, 0.f}, {0.f, 1.f, 0.f}, 40.f, 96, 96);
  const std::vector<cine::LoopFlow> flows = cine::loop_frame_flows(scene, *m, loop, cam);
  ASSERT_EQ(flows.size(), size_t(N));
  const Eigen::Vector3f c(0.5f, 0.5f, 0.05f);
  auto px = [&](const Eigen::Vector3f& p) {
    const Eigen::Vector3f x = cam.to_camera(p);
    return Eigen::Vector2f(cam.fx * x.x() / x.z() + cam.cx, cam.fy * x.y() / x.z() + cam.cy);
  };
  for (int f = 0; f < N; ++f) {
    const float step = (f + 1 < N ? x_of(f + 1) : 0.f) - x_of(f);
    const Eigen::Vector3f at = c + Eigen::Vector3f(x_of(f), 0, 0);
    const Eigen::Vector2f want = px(at + Eigen::Vector3f(step, 0, 0)) - px(at);
    // The median over the covered pixels (the slab's edge pixels see partly covered splats).
    std::vector<float> along;
    for (size_t p = 0; p < flows[size_t(f)].flow.size(); ++p)
      if (flows[size_t(f)].coverage[p] > 0) along.push_back(flows[size_t(f)].flow[p].dot(want.normalized()));
    ASSERT_GT(along.size(), 96u * 96u / 10) << f;
    std::nth_element(along.begin(), along.begin() + std::ptrdiff_t(along.size() / 2), along.end());
    EXPECT_NEAR(along[along.size() / 2], want.norm(), 0.03 * want.norm()) << "frame " << f;
  }
  // The wrap (frame N-1 -> 0) goes back, against the other frames' direction.
  EXPECT_LT(flows[N - 1].flow[48 * 96 + 48].x() * flows[1].flow[48 * 96 + 48].x(), 0.f);
  // One colour scale for every frame: the fastest frame (the wrap) saturates, the first is paler.
  const std::vector<cine::Image> images = cine::flow_colour_images(flows);
  ASSERT_EQ(images.size(), size_t(N));
  auto saturation = [&](const cine::Image& im) {
    const float r = im.at(48, 48, 0), g = im.at(48, 48, 1), b = im.at(48, 48, 2);
    return std::max({r, g, b}) - std::min({r, g, b});
  };
  EXPECT_GT(saturation(images[N - 1]), 0.9f);
  EXPECT_LT(saturation(images[0]), 0.25f * saturation(images[N - 1]));
  EXPECT_NE(images[0].pixels, cine::flow_colour_image(flows[0]).pixels);  // not each frame's own scale
}

TEST(LoopFlow, ColourWheelHueIsDirectionAndSaturationMagnitude) {
  cine::LoopFlow f;
  f.width = 5, f.height = 1;
  f.flow = {{2, 0}, {0, -2}, {-2, 0}, {1, 0}, {0, 0}};  // right, up (image y down), left, half right, empty
  f.coverage = {1, 1, 1, 1, 0};
  f.max_magnitude = 2;
  const cine::Image img = cine::flow_colour_image(f, 2.f);
  auto rgb = [&](int x) { return Eigen::Vector3f(img.at(x, 0, 0), img.at(x, 0, 1), img.at(x, 0, 2)); };
  EXPECT_LT((rgb(0) - Eigen::Vector3f(1, 0, 0)).norm(), 1e-5);    // hue 0: red
  EXPECT_LT((rgb(1) - Eigen::Vector3f(0.5, 1, 0)).norm(), 1e-5);  // hue 90 degrees
  EXPECT_LT((rgb(2) - Eigen::Vector3f(0, 1, 1)).norm(), 1e-5);    // hue 180: cyan
  EXPECT_LT((rgb(3) - Eigen::Vector3f(1, 0.5, 0.5)).norm(), 1e-5); // half the largest: half saturated
  EXPECT_LT((rgb(4) - Eigen::Vector3f(1, 1, 1)).norm(), 1e-5);    // nothing seen: white
  // The default scale is the seen pixels' 98th percentile: here 2, the same image.
  EXPECT_EQ(cine::flow_colour_image(f).pixels, img.pixels);
}

}  // namespace
