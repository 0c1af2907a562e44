#include "cine/recon/sh_gradients.h"

namespace cine::recon {
namespace {

constexpr float C0 = 0.28209479177387814f;
constexpr float C1 = 0.4886025119029199f;
constexpr float C2[5] = {1.0925484305920792f, -1.0925484305920792f, 0.31539156525252005f, -1.0925484305920792f,
                         0.5462742152960396f};
constexpr float C3[7] = {-0.5900435899266435f, 2.890611442640554f, -0.4570457994644658f, 0.3731763325901154f,
                         -0.4570457994644658f, 1.445305721320277f, -0.5900435899266435f};

// Basis values b[k] for k < (degree+1)^2.
void basis(int degree, const float d[3], float b[16]) {
  const float x = d[0], y = d[1], z = d[2];
  b[0] = C0;
  if (degree < 1) return;
  b[1] = -C1 * y;
  b[2] = C1 * z;
  b[3] = -C1 * x;
  if (degree < 2) return;
  const float xx = x * x, yy = y * y, zz = z * z, xy = x * y, yz = y * z, xz = x * z;
  b[4] = C2[0] * xy;
  b[5] = C2[1] * yz;
  b[6] = C2[2] * (2.f * zz - xx - yy);
  b[7] = C2[3] * xz;
  b[8] = C2[4] * (xx - yy);
  if (degree < 3) return;
  b[9] = C3[0] * y * (3.f * xx - yy);
  b[10] = C3[1] * xy * z;
  b[11] = C3[2] * y * (4.f * zz - xx - yy);
  b[12] = C3[3] * z * (2.f * zz - 3.f * xx - 3.f * yy);
  b[13] = C3[4] * x * (4.f * zz - xx - yy);
  b[14] = C3[5] * z * (xx - yy);
  b[15] = C3[6] * x * (xx - 3.f * yy);
}

// Gradients of the basis functions with respect to the direction: g[k][axis].
void basis_gradient(int degree, const float d[3], float g[16][3]) {
  const float x = d[0], y = d[1], z = d[2];
  for (int k = 0; k < 16; ++k) g[k][0] = g[k][1] = g[k][2] = 0.f;
  if (degree < 1) return;
  g[1][1] = -C1;
  g[2][2] = C1;
  g[3][0] = -C1;
  if (degree < 2) return;
  const float xx = x * x, yy = y * y, zz = z * z, xy = x * y, yz = y * z, xz = x * z;
  g[4][0] = C2[0] * y, g[4][1] = C2[0] * x;
  g[5][1] = C2[1] * z, g[5][2] = C2[1] * y;
  g[6][0] = -2.f * C2[2] * x, g[6][1] = -2.f * C2[2] * y, g[6][2] = 4.f * C2[2] * z;
  g[7][0] = C2[3] * z, g[7][2] = C2[3] * x;
  g[8][0] = 2.f * C2[4] * x, g[8][1] = -2.f * C2[4] * y;
  if (degree < 3) return;
  g[9][0] = 6.f * C3[0] * xy, g[9][1] = C3[0] * (3.f * xx - 3.f * yy);
  g[10][0] = C3[1] * yz, g[10][1] = C3[1] * xz, g[10][2] = C3[1] * xy;
  g[11][0] = -2.f * C3[2] * xy, g[11][1] = C3[2] * (4.f * zz - xx - 3.f * yy), g[11][2] = 8.f * C3[2] * yz;
  g[12][0] = -6.f * C3[3] * xz, g[12][1] = -6.f * C3[3] * yz, g[12][2] = C3[3] * (6.f * zz - 3.f * xx - 3.f * yy);
  g[13][0] = C3[4] * (4.f * zz - 3.f * xx - yy), g[13][1] = -2.f * C3[4] * xy, g[13][2] = 8.f * C3[4] * xz;
  g[14][0] = 2.f * C3[5] * xz, g[14][1] = -2.f * C3[5] * yz, g[14][2] = C3[5] * (xx - yy);
  g[15][0] = C3[6] * (3.f * xx - 3.f * yy), g[15][1] = -6.f * C3[6] * xy;
}

}  // namespace

void sh_color(int degree, const float* coeffs, int K, const float dir[3], float rgb[3]) {
  float b[16];
  basis(degree, dir, b);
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
  basis(degree, dir, b);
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
