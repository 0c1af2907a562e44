#pragma once
// Spherical-harmonics colour (3DGS convention, degree 0..3) and its derivatives, for training.
// Coefficients are channel-major: coeffs[c*K + k], K = (degree_stored+1)^2, as SplatScene stores them.
#include <cstddef>

namespace cine::recon {

// rgb = SH(dir) + 0.5 using the first (degree+1)^2 coefficients of each channel; dir is a unit vector.
// Not clamped: callers apply max(0, .) and remember which channels were clamped.
void sh_color(int degree, const float* coeffs, int coeffs_per_channel, const float dir[3], float rgb[3]);

// Given dL/drgb (already zeroed for clamped channels): writes dL/dcoeffs (+=, same layout, only the
// active degree's entries) and dL/ddir (+=, for the unit direction).
void sh_color_backward(int degree, const float* coeffs, int coeffs_per_channel, const float dir[3],
                       const float dl_drgb[3], float* dl_dcoeffs, float dl_ddir[3]);

}  // namespace cine::recon
