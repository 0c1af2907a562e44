#include "cine/recon/exposure.h"

#include <cmath>

#include "cine/assert.h"
#include "cine/parallel.h"
#include "cine/recon/adam.h"

namespace cine::recon {
namespace {

constexpr float kIdentity[kExposureParams] = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
constexpr float kBeta1 = 0.9f, kBeta2 = 0.999f, kEps = 1e-15f;

}  // namespace

void ExposureState::reset(size_t n) {
  params.resize(n * kExposureParams);
  for (size_t i = 0; i < n; ++i)
    for (int k = 0; k < kExposureParams; ++k) params[i * kExposureParams + size_t(k)] = kIdentity[k];
  m.assign(params.size(), 0.f), v.assign(params.size(), 0.f), steps.assign(n, 0);
}

void apply_exposure(const float* p, const Image& in, Image& out) {
  CINE_ASSERT(in.channels == 3);
  out.width = in.width, out.height = in.height, out.channels = 3;
  out.pixels.resize(in.pixels.size());
  const size_t n = in.pixels.size() / 3;
  parallel_for(n, 4096, [&](size_t b, size_t e) {
    for (size_t i = b; i < e; ++i) {
      const float* x = &in.pixels[3 * i];
      for (int r = 0; r < 3; ++r) out.pixels[3 * i + size_t(r)] = p[3 * r] * x[0] + p[3 * r + 1] * x[1] + p[3 * r + 2] * x[2] + p[9 + r];
    }
  });
}

void exposure_backward(const float* p, const Image& in, std::vector<float>& grad, float grad_p[kExposureParams]) {
  const size_t n = in.pixels.size() / 3;
  CINE_ASSERT(grad.size() == 3 * n);
  // Per-row partial sums added in row order: the same bits at any thread count.
  const size_t rows = size_t(in.height), w = size_t(in.width);
  std::vector<double> partial(rows * kExposureParams, 0.0);
  parallel_for(rows, 8, [&](size_t b, size_t e) {
    for (size_t y = b; y < e; ++y) {
      double* acc = &partial[y * kExposureParams];
      for (size_t i = y * w; i < (y + 1) * w; ++i) {
        const float* x = &in.pixels[3 * i];
        float* g = &grad[3 * i];
        for (int r = 0; r < 3; ++r) {
          for (int c = 0; c < 3; ++c) acc[3 * r + c] += double(g[r]) * x[c];
          acc[9 + r] += g[r];
        }
        const float g0 = g[0], g1 = g[1], g2 = g[2];
        for (int c = 0; c < 3; ++c) g[c] = p[c] * g0 + p[3 + c] * g1 + p[6 + c] * g2;
      }
    }
  });
  for (int k = 0; k < kExposureParams; ++k) {
    double s = 0;
    for (size_t y = 0; y < rows; ++y) s += partial[y * kExposureParams + size_t(k)];
    grad_p[k] += float(s);
  }
}

void exposure_adam_step(ExposureState& s, size_t view, const float g[kExposureParams], float lr) {
  const int32_t t = ++s.steps[view];
  const size_t o = view * kExposureParams;
  adam_update(&s.params[o], g, &s.m[o], &s.v[o], kExposureParams, lr, kBeta1, kBeta2, kEps, adam_bias(kBeta1, kBeta2, t));
  // Centring: A global change of exposure could be taken up by the scene or by every transform
  // alike; held-out views render the scene alone, so it must be the scene's.
  const size_t n = s.views();
  for (int k = 0; k < kExposureParams; ++k) {
    double mean = 0;
    for (size_t i = 0; i < n; ++i) mean += s.params[i * kExposureParams + size_t(k)];
    const float shift = float(mean / double(n)) - kIdentity[k];
    for (size_t i = 0; i < n; ++i) s.params[i * kExposureParams + size_t(k)] -= shift;
  }
}

float exposure_gain(const float* p) {
  float s = 0.f;
  for (int r = 0; r < 3; ++r) s += 0.5f * (p[3 * r] + p[3 * r + 1] + p[3 * r + 2]) + p[9 + r];
  return s / 1.5f;
}

}  // namespace cine::recon
