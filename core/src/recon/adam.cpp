#include "cine/recon/adam.h"

#include <algorithm>
#include <cmath>

#include "cine/parallel.h"

namespace cine::recon {
namespace {

inline void update(float* p, const float* g, float* m, float* v, size_t count, float lr, const AdamState& s, AdamBias b) {
  adam_update(p, g, m, v, count, lr, s.beta1, s.beta2, s.eps, b);
}

}  // namespace

void adam_step(SplatScene& params, const SplatGradients& g, AdamState& s, const LearningRates& lr) {
  ++s.step;
  const AdamBias b = adam_bias(s.beta1, s.beta2, s.step);
  const size_t n = params.size();
  const size_t K = size_t(params.sh_per_channel());
  parallel_for(n, 2048, [&](size_t begin, size_t end) {
    const size_t c = end - begin;
    update(&params.positions[3 * begin], &g.positions[3 * begin], &s.m.positions[3 * begin], &s.v.positions[3 * begin], 3 * c, lr.position, s, b);
    update(&params.log_scales[3 * begin], &g.log_scales[3 * begin], &s.m.log_scales[3 * begin], &s.v.log_scales[3 * begin], 3 * c, lr.scaling, s, b);
    update(&params.rotations[4 * begin], &g.rotations[4 * begin], &s.m.rotations[4 * begin], &s.v.rotations[4 * begin], 4 * c, lr.rotation, s, b);
    update(&params.opacity_logits[begin], &g.opacity_logits[begin], &s.m.opacity_logits[begin], &s.v.opacity_logits[begin], c, lr.opacity, s, b);
    for (size_t i = begin; i < end; ++i)
      for (size_t ch = 0; ch < 3; ++ch) {
        const size_t o = (i * 3 + ch) * K;
        update(&params.sh[o], &g.sh[o], &s.m.sh[o], &s.v.sh[o], 1, lr.sh_dc, s, b);
        if (K > 1) update(&params.sh[o + 1], &g.sh[o + 1], &s.m.sh[o + 1], &s.v.sh[o + 1], K - 1, lr.sh_rest, s, b);
      }
  });
}

float exponential_lr(float initial, float final, double t) {
  t = std::clamp(t, 0.0, 1.0);
  return float(std::exp(std::log(double(initial)) * (1.0 - t) + std::log(double(final)) * t));
}

}  // namespace cine::recon
