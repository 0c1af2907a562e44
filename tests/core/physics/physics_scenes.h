#pragma once
// Small inline scenes for the physics tests (no files needed).
#include <cmath>

#include "cine/rng.h"
#include "cine/scene.h"

namespace cine::test {

// n Gaussians uniformly in the box [lo, hi], log-scale `log_scale` on every axis, random unit
// rotations, colour by x (so colour varies smoothly across the scene).
inline SplatScene blob_scene(size_t n, uint64_t seed, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi,
                             float log_scale = -4.f) {
  SplatScene s;
  s.resize(n, 0);
  Rng rng(seed);
  for (size_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) s.positions[3 * i + a] = float(rng.uniform(lo[a], hi[a]));
    for (int a = 0; a < 3; ++a) s.log_scales[3 * i + a] = log_scale + float(rng.uniform(-0.3, 0.3));
    Eigen::Vector4f q(float(rng.uniform(-1, 1)), float(rng.uniform(-1, 1)), float(rng.uniform(-1, 1)),
                      float(rng.uniform(-1, 1)));
    q.normalize();
    for (int a = 0; a < 4; ++a) s.rotations[4 * i + a] = q[a];
    s.opacity_logits[i] = 1.f;
    const float t = (s.positions[3 * i] - lo[0]) / std::max(1e-6f, hi[0] - lo[0]);
    s.sh[(i * 3 + 0)] = (t - 0.5f) / 0.2820948f;
    s.sh[(i * 3 + 1)] = (0.5f - t) / 0.2820948f * 0.5f;
    s.sh[(i * 3 + 2)] = 0.f;
  }
  return s;
}

// Appends scene b to a.
inline SplatScene concat(SplatScene a, const SplatScene& b) {
  const size_t na = a.size();
  a.resize(na + b.size(), a.sh_degree);
  std::copy(b.positions.begin(), b.positions.end(), a.positions.begin() + 3 * na);
  std::copy(b.log_scales.begin(), b.log_scales.end(), a.log_scales.begin() + 3 * na);
  std::copy(b.rotations.begin(), b.rotations.end(), a.rotations.begin() + 4 * na);
  std::copy(b.opacity_logits.begin(), b.opacity_logits.end(), a.opacity_logits.begin() + na);
  std::copy(b.sh.begin(), b.sh.end(), a.sh.begin() + 3 * na);
  return a;
}

}  // namespace cine::test
