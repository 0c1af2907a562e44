#include "cine/recon/sh_gradients.h"

#include "cine/sh.h"

namespace cine::recon {
namespace {

// Gradients of the basis functions with respect to the direction: g[k][axis].
void basis_gradient(int degree, const float d[3], float g[16][3]) {
  const float x = d[0], y = d[1], z = d[2];
  for (int k = 0; k < 16; ++k) g[k][0] = g[k][1] = g[k][2] = 0.f;
  if (degree < 1) return;
  g[1][1] = -kShC1;
  g[2][2] = kShC1;
  g[3][0] = -kShC1;
  if (degree < 2) return;
  const float xx = x * x, yy = y * y, zz = z * z, xy = x * y, yz = y * z, xz = x * z;
  g[4][0] = kShC2[0] * y, g[4][1] = kShC2[0] * x;
  g[5][1] = kShC2[1] * z, g[5][2] = kShC2[1] * y;
  g[6][0] = -2.f * kShC2[2] * x, g[6][1] = -2.f * kShC2[2] * y, g[6][2] = 4.f * kShC2[2] * z;
  g[7][0] = kShC2[3] * z, g[7][2] = kShC2[3] * x;
  g[8][0] = 2.f * kShC2[4] * x, g[8][1] = -2.f * kShC2[4] * y;
  if (degree < 3) return;
  g[9][0] = 6.f * kShC3[0] * xy, g[9][1] = kShC3[0] * (3.f * xx - 3.f * yy);
  g[10][0] = kShC3[1] * yz, g[10][1] = kShC3[1] * xz, g[10][2] = kShC3[1] * xy;
  g[11][0] = -2.f * kShC3[2] * xy, g[11][1] = kShC3[2] * (4.f * zz - xx - 3.f * yy), g[11][2] = 8.f * kShC3[2] * yz;
  g[12][0] = -6.f * kShC3[3] * xz, g[12][1] = -6.f * kShC3[3] * yz, g[12][2] = kShC3[3] * (6.f * zz - 3.f * xx - 3.f * yy);
  g[13][0] = kShC3[4] * (4.f * zz - 3.f * xx - yy), g[13][1] = -2.f * kShC3[4] * xy, g[13][2] = 8.f * kShC3[4] * xz;
  g[14][0] = 2.f * kShC3[5] * xz, g[14][1] = -2.f * kShC3[5] * yz, g[14][2] = kShC3[5] * (xx - yy);
  g[15][0] = kShC3[6] * (3.f * xx - 3.f * yy), g[15][1] = -6.f * kShC3[6] * xy;
}

}  // namespace

void sh_color(int degree, const float* coeffs, int K, const float dir[3], float rgb[3]) {
  float b[16];
  sh_basis(degree, Eigen::Vector3f(dir[0], dir[1], dir[2]), b);
  const int active = (degree + 1) * (degree + 1);
  for (int c = 0; c < 3; ++c) {
    const float* s = coeffs + c * K;
    float v = 0.f;
    for (int k = 0; k < active; ++k) v += b[k] * s[k];
    rgb[c] = v + 0.5f;
  }
}

void sh_color_backward(int degree, const float* coeffs, int K, const float dir[3], const float dl_drgb[3],
                       float* dl_dcoeffs, float dl_ddir[3]) {
  float b[16];
  sh_basis(degree, Eigen::Vector3f(dir[0], dir[1], dir[2]), b);
  const int active = (degree + 1) * (degree + 1);
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < active; ++k) dl_dcoeffs[c * K + k] += dl_drgb[c] * b[k];
  if (degree < 1) return;
  float g[16][3];
  basis_gradient(degree, dir, g);
  for (int c = 0; c < 3; ++c) {
    if (dl_drgb[c] == 0.f) continue;
    const float* s = coeffs + c * K;
    for (int k = 1; k < active; ++k)
      for (int a = 0; a < 3; ++a) dl_ddir[a] += dl_drgb[c] * s[k] * g[k][a];
  }
}

}  // namespace cine::recon
