#pragma once
// Per-image exposure compensation: each training photo gets an affine colour transform
// out = A·rendered + b (A 3x3, b 3; identity at the start) learned with the scene, so that the
// scene need not bend to one photo's exposure or white balance (hand-held captures vary both from
// shot to shot). Only the training loss sees it: held-out views and exports render the scene alone,
// which is why the transforms are kept centred (their mean over the photos is the identity): the
// scene is then in the photos' average exposure, the best guess for a photo it was not trained on.
// As Hierarchical 3DGS's per-image exposure (Kerbl et al. 2024): Adam, rate 1e-2 decayed to 1e-3.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "cine/image.h"

namespace cine::recon {

constexpr int kExposureParams = 12;  // A row-major (9), then b (3)

struct ExposureState {
  std::vector<float> params;  // (views x 12)
  std::vector<float> m, v;    // Adam moments, shaped like params
  std::vector<int32_t> steps; // (views) Adam steps per view: only the view trained on moves each step
  void reset(size_t views);   // identity transforms, zero moments
  size_t views() const { return steps.size(); }
  const float* of(size_t view) const { return &params[view * kExposureParams]; }
};

// out = A·in + b per pixel (3 channels).
void apply_exposure(const float* p, const Image& in, Image& out);
// Given dL/dout in `grad` (n x 3), adds dL/dp to grad_p (12) and turns grad into dL/din = Aᵀ·dL/dout.
void exposure_backward(const float* p, const Image& in, std::vector<float>& grad, float grad_p[kExposureParams]);
// One Adam step of one view's transform, then the centring (the mean transform made the identity).
void exposure_adam_step(ExposureState& state, size_t view, const float grad_p[kExposureParams], float lr);

// How much brighter than the scene a view's transform makes a mid grey: mean over channels of
// (A·(½,½,½) + b) / ½ (1 = as rendered).
float exposure_gain(const float* p);

}  // namespace cine::recon
