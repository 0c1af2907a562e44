#include "cine/splat_stats.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cine/sh.h"

namespace cine {
namespace {

// Accumulates in double, in index order (deterministic).
struct Accumulator {
  double min = std::numeric_limits<double>::infinity(), max = -std::numeric_limits<double>::infinity(), sum = 0;
  size_t n = 0;
  void add(double v) {
    min = std::min(min, v);
    max = std::max(max, v);
    sum += v;
    ++n;
  }
  ValueRange range() const { return n ? ValueRange{min, max, sum / double(n)} : ValueRange{}; }
};

}  // namespace

SplatStats compute_stats(const SplatScene& scene) {
  SplatStats s;
  s.count = scene.size();
  s.sh_degree = scene.sh_degree;
  s.bounds = scene.bounds();
  s.extent = scene.extent();
  Accumulator scale, opacity, colour[3];
  for (float v : scene.log_scales) scale.add(std::exp(double(v)));
  for (float v : scene.opacity_logits) opacity.add(1.0 / (1.0 + std::exp(-double(v))));
  const int K = scene.sh_per_channel();
  for (size_t i = 0; i < scene.size(); ++i)
    for (int c = 0; c < 3; ++c) colour[c].add(0.5 + kShC0Double * double(scene.sh_of(i)[c * K]));
  s.scale = scale.range();
  s.opacity = opacity.range();
  for (int c = 0; c < 3; ++c) s.color_dc[size_t(c)] = colour[c].range();
  return s;
}

}  // namespace cine
