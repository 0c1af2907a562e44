#pragma once
// The 8-bit RGBA that .splat and .ksplat store, read into a scene: each colour byte as the SH DC
// coefficient that renders it, the alpha byte as an opacity logit.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "cine/sh.h"

namespace cine::io {

inline float sh_dc_of_byte(uint8_t v) {
  return float((v / 255.0 - 0.5) / kShC0Double);
}

inline float opacity_logit_of_byte(uint8_t a) {
  constexpr double kOpacityEps = 1e-6;  // alpha 0 or 255 would give an infinite logit
  const double alpha = std::clamp(a / 255.0, kOpacityEps, 1.0 - kOpacityEps);
  return float(std::log(alpha / (1.0 - alpha)));
}

}  // namespace cine::io
