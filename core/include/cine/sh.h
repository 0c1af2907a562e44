#pragma once
// Real spherical harmonics up to degree 3, exactly as the 3DGS reference evaluates them
// (diff-gaussian-rasterization forward.cu, computeColorFromSH): same constants, same sign
// convention, same order of floating-point operations, so results match it bit for bit when
// both are evaluated without fused multiply-add.
#include <Eigen/Core>

namespace cine {

inline constexpr float kShC0 = 0.28209479177387814f;
// The same constant in double, for the colour <-> byte conversions of the file formats.
inline constexpr double kShC0Double = 0.28209479177387814;
inline constexpr float kShC1 = 0.4886025119029199f;
inline constexpr float kShC2[5] = {1.0925484305920792f, -1.0925484305920792f, 0.31539156525252005f,
                                   -1.0925484305920792f, 0.5462742152960396f};
inline constexpr float kShC3[7] = {-0.5900435899266435f, 2.890611442640554f, -0.4570457994644658f,
                                   0.3731763325901154f, -0.4570457994644658f, 1.445305721320277f,
                                   -0.5900435899266435f};

// Basis values of degree `degree` (0..3) for the unit direction `dir`: out[k], k < (degree+1)^2,
// such that the SH part of a colour channel is sum_k out[k] * coeff[k]. The signs of the reference
// are folded in (out[1] = -C1 y, out[2] = C1 z, out[3] = -C1 x, ...). Entries >= (degree+1)^2 are
// left untouched. This is also d(colour before +0.5 and clamp)/d(coeff[k]) for backward passes.
void sh_basis(int degree, const Eigen::Vector3f& dir, float out[16]);

// Colour of one Gaussian seen along `dir` (unit; the reference uses normalize(position - camera
// centre)): sum_k basis[k] * coeffs[c*K + k] + 0.5, clamped below at 0 per channel. `coeffs` is
// channel-major, K = (degree+1)^2 per channel, as SplatScene::sh stores it. If `clamped` is given,
// clamped[c] says whether channel c was clamped (its gradient is zero then).
Eigen::Vector3f sh_to_rgb(int degree, const float* coeffs, const Eigen::Vector3f& dir,
                          bool clamped[3] = nullptr);

}  // namespace cine
