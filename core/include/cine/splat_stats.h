#pragma once
// A summary of a scene's attributes for `cinesplat-cli info` and reports: counts, bounds and
// min/max/mean of the activated values.
#include <array>
#include <cstddef>

#include "cine/scene.h"

namespace cine {

struct ValueRange {
  double min = 0, max = 0, mean = 0;  // over every value counted; all 0 for an empty scene
};

struct SplatStats {
  size_t count = 0;
  int sh_degree = 0;
  Aabb bounds;                            // of the centres, scene units
  float extent = 0;                       // SplatScene::extent()
  ValueRange scale;                       // exp(log_scale), all three axes, scene units
  ValueRange opacity;                     // sigmoid(opacity_logit), [0, 1]
  std::array<ValueRange, 3> color_dc;     // 0.5 + C0 * f_dc per channel (r, g, b), not clamped
};

SplatStats compute_stats(const SplatScene& scene);

}  // namespace cine
