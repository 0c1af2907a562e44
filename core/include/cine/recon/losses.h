#pragma once
// Training losses with their gradients. Images are (h x w x 3) float, as Image stores them.
#include <vector>

#include "cine/image.h"
#include "cine/scene.h"

namespace cine::recon {

// Mean squared error over all pixels and channels; writes dL/drendered (overwrites, sized).
double l2_loss(const Image& rendered, const Image& target, std::vector<float>& grad, float weight = 1.f);
// Mean absolute error; ADDS weight·dL/drendered to grad (sized like the image).
double l1_loss(const Image& rendered, const Image& target, std::vector<float>& grad, float weight = 1.f);

// SSIM as the 3DGS reference computes it: 11x11 Gaussian window (σ = 1.5), zero padding, per
// channel, C1 = 0.01², C2 = 0.03², averaged over pixels and channels.
double ssim(const Image& a, const Image& b);

// Scratch for ssim_loss so training allocates nothing per iteration.
struct SsimWorkspace {
  std::vector<float> mu_x, mu_y, xx, yy, xy, d_mu, d_xx, d_xy, tmp;
};
// weight·(1 − SSIM(rendered, target)); ADDS its gradient to grad. Returns 1 − SSIM.
double dssim_loss(const Image& rendered, const Image& target, std::vector<float>& grad, float weight,
                  SsimWorkspace& ws);

// The paper's eq. 4 shape penalty: mean over Gaussians of 1 − min(s)²/max(s)² (s = exp(log_scales)).
// ADDS weight·dL/dlog_scales to grad_log_scales (n x 3). Returns the unweighted value.
double shape_loss(const SplatScene& scene, std::vector<float>& grad_log_scales, float weight);

}  // namespace cine::recon
