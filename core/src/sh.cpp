#include "cine/sh.h"

#include "cine/scene.h"

namespace cine {

void sh_basis(int degree, const Eigen::Vector3f& dir, float out[16]) {
  // Every product is associated left to right exactly as in computeColorFromSH, e.g.
  // SH_C3[0] * y * (3xx - yy) * sh[9] = ((C3[0] * y) * (3xx - yy)) * sh[9]: out[9] is the part
  // before the last multiplication.
  out[0] = kShC0;
  if (degree < 1) return;
  const float x = dir.x(), y = dir.y(), z = dir.z();
  out[1] = -(kShC1 * y);
  out[2] = kShC1 * z;
  out[3] = -(kShC1 * x);
  if (degree < 2) return;
  const float xx = x * x, yy = y * y, zz = z * z;
  const float xy = x * y, yz = y * z, xz = x * z;
  out[4] = kShC2[0] * xy;
  out[5] = kShC2[1] * yz;
  out[6] = kShC2[2] * (2.0f * zz - xx - yy);
  out[7] = kShC2[3] * xz;
  out[8] = kShC2[4] * (xx - yy);
  if (degree < 3) return;
  out[9] = kShC3[0] * y * (3.0f * xx - yy);
  out[10] = kShC3[1] * xy * z;
  out[11] = kShC3[2] * y * (4.0f * zz - xx - yy);
  out[12] = kShC3[3] * z * (2.0f * zz - 3.0f * xx - 3.0f * yy);
  out[13] = kShC3[4] * x * (4.0f * zz - xx - yy);
  out[14] = kShC3[5] * z * (xx - yy);
  out[15] = kShC3[6] * x * (xx - 3.0f * yy);
}

Eigen::Vector3f sh_to_rgb(int degree, const float* coeffs, const Eigen::Vector3f& dir, bool clamped[3]) {
  float basis[16];
  sh_basis(degree, dir, basis);
  const int K = sh_coeff_count(degree);
  Eigen::Vector3f rgb;
  for (int c = 0; c < 3; ++c) {
    const float* f = coeffs + c * K;
    // result = C0 * sh[0]; then result - (C1 y) sh[1] + ... left to right, as the reference does.
    // a - (b * s) equals a + (-b) * s exactly, so folding the signs into the basis changes no bit.
    float v = basis[0] * f[0];
    for (int k = 1; k < K; ++k) v = v + basis[k] * f[k];
    v += 0.5f;
    if (clamped) clamped[c] = v < 0.f;
    rgb[c] = v < 0.f ? 0.f : v;
  }
  return rgb;
}

}  // namespace cine
