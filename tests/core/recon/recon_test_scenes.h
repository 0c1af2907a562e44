#pragma once
// Small random scenes and cameras shared by the reconstruction tests.
#include <cmath>
#include <cstdint>
#include <vector>

#include "cine/camera.h"
#include "cine/rng.h"
#include "cine/scene.h"

namespace cine::test {

// n Gaussians in a cube of half-size `spread` around the origin, scales around `scale`, opacity in
// [0.35, 0.8] (clear of the 0.99 clamp), SH degree `degree` with small random coefficients.
inline SplatScene random_scene(size_t n, uint64_t seed, float spread = 0.5f, float scale = 0.2f, int degree = 3) {
  cine::Rng rng(seed);
  SplatScene s;
  s.resize(n, degree);
  const int K = s.sh_per_channel();
  for (size_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) {
      s.positions[3 * i + a] = float(rng.uniform(-spread, spread));
      s.log_scales[3 * i + a] = std::log(scale) + float(rng.uniform(-0.4, 0.4));
    }
    for (int a = 0; a < 4; ++a) s.rotations[4 * i + a] = float(rng.uniform(-1.0, 1.0));
    s.rotations[4 * i] += 1.5f;  // unnormalised on purpose
    s.opacity_logits[i] = logit(float(rng.uniform(0.35, 0.8)));
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < K; ++k)
        s.sh[(i * 3 + c) * K + k] = k == 0 ? float(rng.uniform(-1.0, 1.0)) : float(rng.uniform(-0.15, 0.15));
  }
  return s;
}

// Cameras on a ring around the origin at distance `dist`, looking at it.
inline std::vector<Camera> ring_cameras(int count, int size, float dist = 3.f, float fov = 50.f) {
  std::vector<Camera> cams;
  for (int k = 0; k < count; ++k) {
    const float a = 6.2831853f * float(k) / float(count) + 0.3f;
    const Vec3f eye(dist * std::cos(a), 0.8f + 0.3f * float(k % 2), dist * std::sin(a));
    cams.push_back(Camera::look_at(eye, Vec3f::Zero(), Vec3f(0, 1, 0), fov, size, size));
  }
  return cams;
}

}  // namespace cine::test
