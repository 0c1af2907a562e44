#pragma once
// The 8-bit RGBA that .splat and .ksplat store, read into a scene: each colour byte as the SH DC
// coefficient that renders it, the alpha byte as an opacity logit.
#include <algorithm>
#include <cmath>
#include <cstdint>

namespace cine::io {

inline float sh_dc_of_byte(uint8_t v) {
  constexpr double kShC0 = 0.28209479177387814;
  return float((v / 255.0 - 0.5) / kShC0);
}

inline float opacity_logit_of_byte(uint8_t a) {
  constexpr double kOpacityEps = 1e-6;  // alpha 0 or 255 would give an infinite logit
  const double alpha = std::clamp(a / 255.0, kOpacityEps, 1.0 - kOpacityEps);
  return float(std::log(alpha / (1.0 - alpha)));
}

}  // namespace cine::io
