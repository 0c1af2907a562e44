#include "cine/physics/loop_flow.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace cine {
namespace {

// Mean over the loop's frames 0..N-1 of each cluster's pose offset (D, t): the mean displacement of
// a Gaussian at rest position p0 is mean(D) p0 + mean(t), exactly.
std::vector<ClusterPose> mean_pose(const LoopTrajectory& loop, size_t clusters) {
  std::vector<ClusterPose> mean(clusters);
  for (auto& p : mean) std::fill(std::begin(p.d), std::end(p.d), 0.f), std::fill(std::begin(p.t), std::end(p.t), 0.f);
  const int frames = std::max(1, loop.frames);
  for (size_t k = 0; k < clusters; ++k) {
    double d[9] = {}, t[3] = {};
    for (int f = 0; f < frames && size_t(f) < loop.poses.size(); ++f) {
      const ClusterPose& p = loop.poses[size_t(f)][k];
      for (int j = 0; j < 9; ++j) d[j] += p.d[j];
      for (int j = 0; j < 3; ++j) t[j] += p.t[j];
    }
    for (int j = 0; j < 9; ++j) mean[k].d[j] = float(d[j] / frames);
    for (int j = 0; j < 3; ++j) mean[k].t[j] = float(t[j] / frames);
  }
  return mean;
}

bool project(const Camera& c, const Eigen::Vector3f& p, Eigen::Vector2f& px, float& depth) {
  const Eigen::Vector3f x = c.to_camera(p);
  if (!(x.z() > 1e-6f)) return false;
  px = {c.fx * x.x() / x.z() + c.cx, c.fy * x.y() / x.z() + c.cy};
  depth = x.z();
  return true;
}

Eigen::Vector3f hsv_to_rgb(float h, float s, float v) {
  const float c = v * s, hp = h * 6.f, x = c * (1.f - std::abs(std::fmod(hp, 2.f) - 1.f));
  Eigen::Vector3f rgb;
  if (hp < 1) rgb = {c, x, 0};
  else if (hp < 2) rgb = {x, c, 0};
  else if (hp < 3) rgb = {0, c, x};
  else if (hp < 4) rgb = {0, x, c};
  else if (hp < 5) rgb = {x, 0, c};
  else rgb = {c, 0, x};
  return rgb + Eigen::Vector3f::Constant(v - c);
}


// The flow of every Gaussian seen from `camera` as it moves from `from` (n x 3 positions) to `to`,
// splatted at `from`.
LoopFlow splat_flow(const SplatScene& scene, const float* from, const float* to, const Camera& camera) {
  LoopFlow out;
  out.width = camera.width, out.height = camera.height;
  const size_t pixels = size_t(out.width) * size_t(out.height);
  out.flow.assign(pixels, Eigen::Vector2f::Zero());
  out.coverage.assign(pixels, 0.f);
  const size_t n = scene.size();
  if (n == 0) return out;
  struct Splat {
    Eigen::Vector2f at, flow;
    float depth, radius, weight;
  };
  std::vector<Splat> splats;
  splats.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    Eigen::Vector2f a, b;
    float da = 0, db = 0;
    if (!project(camera, Eigen::Map<const Eigen::Vector3f>(&from[3 * i]), a, da) ||
        !project(camera, Eigen::Map<const Eigen::Vector3f>(&to[3 * i]), b, db))
      continue;
    const float sigma = std::exp(scene.log_scale(i).maxCoeff());
    const float radius = std::min(8.f, std::max(0.5f, 2.f * camera.fy * sigma / da));
    const float opacity = 1.f / (1.f + std::exp(-scene.opacity_logits[i]));
    splats.push_back({a, b - a, da, radius, opacity});
  }
  auto for_pixels = [&](const Splat& s, auto&& fn) {
    const int x0 = std::max(0, int(std::floor(s.at.x() - s.radius))), x1 = std::min(out.width - 1, int(std::ceil(s.at.x() + s.radius)));
    const int y0 = std::max(0, int(std::floor(s.at.y() - s.radius))), y1 = std::min(out.height - 1, int(std::ceil(s.at.y() + s.radius)));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        if ((Eigen::Vector2f(float(x) + 0.5f, float(y) + 0.5f) - s.at).squaredNorm() <= s.radius * s.radius)
          fn(size_t(y) * size_t(out.width) + size_t(x));
  };
  std::vector<float> nearest(pixels, std::numeric_limits<float>::infinity());
  for (const Splat& s : splats) for_pixels(s, [&](size_t p) { nearest[p] = std::min(nearest[p], s.depth); });
  const float layer = 0.02f * scene.bounds().size().norm();
  for (const Splat& s : splats)
    for_pixels(s, [&](size_t p) {
      if (s.depth > nearest[p] + layer) return;
      out.flow[p] += s.weight * s.flow;
      out.coverage[p] += s.weight;
    });
  for (size_t p = 0; p < pixels; ++p) {
    if (out.coverage[p] > 0) out.flow[p] /= out.coverage[p];
    out.max_magnitude = std::max(out.max_magnitude, out.flow[p].norm());
  }
  return out;
}

std::vector<float> posed_positions(const SplatScene& scene, const PhysicsModel& model, const std::vector<ClusterPose>& poses) {
  const size_t n = scene.size();
  std::vector<float> moved(3 * n), rot(4 * n);
  apply_cluster_poses_reference(n, scene.positions.data(), scene.rotations.data(), model.clustering.label.data(), poses.data(),
                                moved.data(), rot.data());
  return moved;
}

// The 98th percentile of the magnitudes over the pixels the flows see.
float percentile_98(const std::vector<const LoopFlow*>& flows) {
  std::vector<float> mags;
  for (const LoopFlow* f : flows)
    for (size_t p = 0; p < f->flow.size(); ++p)
      if (f->coverage[p] > 0) mags.push_back(f->flow[p].norm());
  if (mags.empty()) return 0;
  const size_t q = std::min(mags.size() - 1, size_t(0.98 * double(mags.size())));
  std::nth_element(mags.begin(), mags.begin() + std::ptrdiff_t(q), mags.end());
  return mags[q];
}

}  // namespace

LoopFlow loop_flow(const SplatScene& scene, const PhysicsModel& model, const LoopTrajectory& loop, const Camera& camera) {
  if (scene.size() == 0 || loop.poses.empty()) return splat_flow(SplatScene{}, nullptr, nullptr, camera);
  const std::vector<float> moved = posed_positions(scene, model, mean_pose(loop, model.cluster_count()));
  return splat_flow(scene, scene.positions.data(), moved.data(), camera);
}

std::vector<LoopFlow> loop_frame_flows(const SplatScene& scene, const PhysicsModel& model, const LoopTrajectory& loop,
                                       const Camera& camera) {
  std::vector<LoopFlow> out;
  const int frames = std::min(loop.frames, int(loop.poses.size()));
  if (scene.size() == 0 || frames <= 0) return out;
  out.resize(size_t(frames));
  // Frame f's positions are frame f - 1's next: each frame is posed once (the loop wraps to frame 0).
  std::vector<float> from = posed_positions(scene, model, loop.poses[0]), first = from;
  for (int f = 0; f < frames; ++f) {
    std::vector<float> to = f + 1 < frames ? posed_positions(scene, model, loop.poses[size_t(f + 1)]) : first;
    out[size_t(f)] = splat_flow(scene, from.data(), to.data(), camera);
    from = std::move(to);
  }
  return out;
}

Image flow_colour_image(const LoopFlow& f, float max_magnitude) {
  Image img(f.width, f.height, 3, 1.f);
  // Default scale: the 98th percentile of the seen pixels' magnitudes, so that a few far-flung
  // leaves do not wash out the rest (the largest saturate).
  float top = max_magnitude;
  if (!(top > 0)) top = percentile_98({&f});
  if (!(top > 0)) return img;
  for (int y = 0; y < f.height; ++y)
    for (int x = 0; x < f.width; ++x) {
      const size_t p = size_t(y) * size_t(f.width) + size_t(x);
      if (!(f.coverage[p] > 0)) continue;
      const Eigen::Vector2f v = f.flow[p];
      // Image y points down: the angle is measured with y up, so "up" on screen is 90 degrees.
      float hue = std::atan2(-v.y(), v.x()) / (2.f * std::numbers::pi_v<float>);
      if (hue < 0) hue += 1.f;
      const Eigen::Vector3f rgb = hsv_to_rgb(hue, std::min(1.f, v.norm() / top), 1.f);
      for (int c = 0; c < 3; ++c) img.at(x, y, c) = rgb[c];
    }
  return img;
}

std::vector<Image> flow_colour_images(const std::vector<LoopFlow>& flows) {
  std::vector<const LoopFlow*> all;
  for (const LoopFlow& f : flows) all.push_back(&f);
  // One scale for every frame, so that a frame's colours compare with the next's (no flicker).
  const float top = percentile_98(all);
  std::vector<Image> out;
  for (const LoopFlow& f : flows) out.push_back(top > 0 ? flow_colour_image(f, top) : Image(f.width, f.height, 3, 1.f));
  return out;
}

}  // namespace cine
