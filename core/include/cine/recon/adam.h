#pragma once
// Adam over the parameter groups of a SplatScene, with one learning rate per group as 3DGS uses
// (SH: one rate for the DC term, another for the rest).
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

// One Adam step of every group. Deterministic and parallel over Gaussians.
void adam_step(SplatScene& params, const SplatGradients& grads, AdamState& state, const LearningRates& lr);

// Exponential (log-linear) interpolation from `initial` at t = 0 to `final` at t = 1, as 3DGS's
// get_expon_lr_func without delay.
float exponential_lr(float initial, float final, double t);

}  // namespace cine::recon
