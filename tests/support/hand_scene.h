#pragma once
// Hand-built scenes for tests whose answer is known: one Gaussian at a time, SH degree 0.
#include <Eigen/Core>
#include <cmath>

#include "cine/camera.h"
#include "cine/scene.h"
#include "cine/sh.h"

namespace cine::test {

// Appends one Gaussian with the given colour (after SH: rgb = C0 dc + 0.5), scale as standard
// deviations, opacity in (0, 1), quaternion w x y z.
inline void add_splat(SplatScene& s, const Eigen::Vector3f& pos, const Eigen::Vector3f& scale, float opacity,
                      const Eigen::Vector3f& rgb, Eigen::Vector4f quat = Eigen::Vector4f(1, 0, 0, 0)) {
  const size_t i = s.size();
  s.resize(i + 1, s.sh_degree);
  for (int k = 0; k < 3; ++k) {
    s.positions[3 * i + size_t(k)] = pos[k];
    s.log_scales[3 * i + size_t(k)] = std::log(scale[k]);
  }
  quat.normalize();
  for (int k = 0; k < 4; ++k) s.rotations[4 * i + size_t(k)] = quat[k];
  s.opacity_logits[i] = std::log(opacity / (1.f - opacity));
  const int K = s.sh_per_channel();
  for (int c = 0; c < 3; ++c) s.sh[(i * 3 + size_t(c)) * size_t(K)] = (rgb[c] - 0.5f) / kShC0;
}

// Camera at the origin looking down +z (OpenCV axes), square image of `size` pixels, centred.
inline Camera axis_camera(int size, float focal) {
  Camera cam;
  cam.width = cam.height = size;
  cam.fx = cam.fy = focal;
  cam.cx = cam.cy = 0.5f * float(size);
  return cam;
}

}  // namespace cine::test
