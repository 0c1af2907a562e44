#pragma once
// Gradients of a loss with respect to the raw (stored) parameters of a SplatScene, same shapes.
#include <algorithm>
#include <vector>

#include "cine/scene.h"

namespace cine::recon {

struct SplatGradients {
  std::vector<float> positions;       // (n x 3)
  std::vector<float> log_scales;      // (n x 3)
  std::vector<float> rotations;       // (n x 4), w.r.t. the unnormalised quaternion
  std::vector<float> opacity_logits;  // (n)
  std::vector<float> sh;              // (n x 3 x K), K as the scene stores

  // Sizes every array like `scene` and sets it to zero (keeps capacity: no allocation once warm).
  void reset_like(const SplatScene& scene) {
    auto z = [](std::vector<float>& v, size_t n) { v.assign(n, 0.f); };
    z(positions, scene.positions.size());
    z(log_scales, scene.log_scales.size());
    z(rotations, scene.rotations.size());
    z(opacity_logits, scene.opacity_logits.size());
    z(sh, scene.sh.size());
  }
};

}  // namespace cine::recon
