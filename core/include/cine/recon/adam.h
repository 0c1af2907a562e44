#pragma once
// Adam over the parameter groups of a SplatScene, with one learning rate per group as 3DGS uses
// (SH: one rate for the DC term, another for the rest).
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "cine/recon/splat_gradients.h"
#include "cine/scene.h"

namespace cine::recon {

struct LearningRates {
  float position = 1.6e-4f;  // already multiplied by the scene extent and decayed
  float sh_dc = 2.5e-3f;
  float sh_rest = 2.5e-3f / 20.f;
  float opacity = 5e-2f;
  float scaling = 5e-3f;
  float rotation = 1e-3f;
};

struct AdamState {
  SplatGradients m, v;  // first and second moments, shaped like the parameters
  int64_t step = 0;     // shared by all groups (bias correction), as PyTorch keeps it per tensor
  float beta1 = 0.9f, beta2 = 0.999f, eps = 1e-15f;

  void reset_like(const SplatScene& scene) { m.reset_like(scene), v.reset_like(scene), step = 0; }
};

// Adam's update of `count` parameters p with gradients g and moments m, v at bias-correction step
// t >= 1: the one rule adam_step (every group of the scene) and the per-photo exposure transforms
// (exposure.h) step by.
struct AdamBias {
  float c1, c2;  // 1 − β1^t, 1 − β2^t
};
inline AdamBias adam_bias(float beta1, float beta2, int64_t t) {
  return {float(1.0 - std::pow(double(beta1), double(t))), float(1.0 - std::pow(double(beta2), double(t)))};
}
inline void adam_update(float* p, const float* g, float* m, float* v, size_t count, float lr, float beta1, float beta2,
                        float eps, AdamBias b) {
  for (size_t k = 0; k < count; ++k) {
    m[k] = beta1 * m[k] + (1.f - beta1) * g[k];
    v[k] = beta2 * v[k] + (1.f - beta2) * g[k] * g[k];
    const float mhat = m[k] / b.c1, vhat = v[k] / b.c2;
    p[k] -= lr * mhat / (std::sqrt(vhat) + eps);
  }
}

// One Adam step of every group. Deterministic and parallel over Gaussians.
void adam_step(SplatScene& params, const SplatGradients& grads, AdamState& state, const LearningRates& lr);

// Exponential (log-linear) interpolation from `initial` at t = 0 to `final` at t = 1, as 3DGS's
// get_expon_lr_func without delay.
float exponential_lr(float initial, float final, double t);

}  // namespace cine::recon
