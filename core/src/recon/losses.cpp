#include "cine/recon/losses.h"

#include <cmath>

#include "cine/assert.h"
#include "cine/parallel.h"

namespace cine::recon {
namespace {

constexpr int kWindow = 11;
constexpr int kHalf = kWindow / 2;
constexpr float kSigma = 1.5f;
constexpr float kC1 = 0.01f * 0.01f, kC2 = 0.03f * 0.03f;

struct Window {
  float w[kWindow];
  Window() {
    double sum = 0, v[kWindow];
    for (int i = 0; i < kWindow; ++i) sum += v[i] = std::exp(-double((i - kHalf) * (i - kHalf)) / (2.0 * kSigma * kSigma));
    for (int i = 0; i < kWindow; ++i) w[i] = float(v[i] / sum);
  }
};
const Window kGauss;

// Separable Gaussian filter of one plane (h x w), zero padding; the window is symmetric, so this is
// also its own adjoint (used for the backward pass).
void blur(const float* in, float* out, float* tmp, int w, int h) {
  parallel_for(size_t(h), 16, [&](size_t b, size_t e) {
    for (size_t y = b; y < e; ++y)
      for (int x = 0; x < w; ++x) {
        float s = 0.f;
        for (int k = -kHalf; k <= kHalf; ++k) {
          const int xx = x + k;
          if (xx >= 0 && xx < w) s += kGauss.w[k + kHalf] * in[y * w + xx];
        }
        tmp[y * w + x] = s;
      }
  });
  parallel_for(size_t(h), 16, [&](size_t b, size_t e) {
    for (size_t y = b; y < e; ++y)
      for (int x = 0; x < w; ++x) {
        float s = 0.f;
        for (int k = -kHalf; k <= kHalf; ++k) {
          const int yy = int(y) + k;
          if (yy >= 0 && yy < h) s += kGauss.w[k + kHalf] * tmp[size_t(yy) * w + x];
        }
        out[y * w + x] = s;
      }
  });
}

// Sums per-row partial sums in row order (deterministic at any thread count).
double ordered_sum(size_t rows, const std::function<double(size_t)>& row_sum) {
  std::vector<double> partial(rows);
  parallel_for(rows, 8, [&](size_t b, size_t e) {
    for (size_t r = b; r < e; ++r) partial[r] = row_sum(r);
  });
  double s = 0;
  for (double v : partial) s += v;
  return s;
}

// SSIM over one channel; if d_x is given, ADDS scale·dSSIM_mean/dx to it.
double ssim_channel(const Image& a, const Image& b, int c, SsimWorkspace& ws, float* d_x, size_t stride, float scale) {
  const int w = a.width, h = a.height;
  const size_t n = size_t(w) * h;
  for (auto* v : {&ws.mu_x, &ws.mu_y, &ws.xx, &ws.yy, &ws.xy, &ws.d_mu, &ws.d_xx, &ws.d_xy, &ws.tmp}) v->resize(n);
  // Planes: x, y, x², y², xy, blurred in place.
  std::vector<float>& px = ws.d_mu;  // reuse as inputs before the backward needs them
  std::vector<float>& py = ws.d_xx;
  std::vector<float>& pxy = ws.d_xy;
  for (size_t i = 0; i < n; ++i) {
    const float x = a.pixels[i * 3 + c], y = b.pixels[i * 3 + c];
    px[i] = x, py[i] = y;
  }
  blur(px.data(), ws.mu_x.data(), ws.tmp.data(), w, h);
  blur(py.data(), ws.mu_y.data(), ws.tmp.data(), w, h);
  for (size_t i = 0; i < n; ++i) pxy[i] = px[i] * px[i];
  blur(pxy.data(), ws.xx.data(), ws.tmp.data(), w, h);
  for (size_t i = 0; i < n; ++i) pxy[i] = py[i] * py[i];
  blur(pxy.data(), ws.yy.data(), ws.tmp.data(), w, h);
  for (size_t i = 0; i < n; ++i) pxy[i] = px[i] * py[i];
  blur(pxy.data(), ws.xy.data(), ws.tmp.data(), w, h);
  const double total = ordered_sum(size_t(h), [&](size_t y) {
    double s = 0;
    for (int x = 0; x < w; ++x) {
      const size_t i = y * w + x;
      const float mx = ws.mu_x[i], my = ws.mu_y[i];
      const float sxx = ws.xx[i] - mx * mx, syy = ws.yy[i] - my * my, sxy = ws.xy[i] - mx * my;
      const float A = 2.f * mx * my + kC1, B = 2.f * sxy + kC2;
      const float C = mx * mx + my * my + kC1, D = sxx + syy + kC2;
      s += double(A * B / (C * D));
      if (d_x) {
        // dS/dμx, dS/dE[x²], dS/dE[xy] (with σ's expressed through the E terms).
        const float CD = C * D;
        const float dA = 2.f * my, dB = -2.f * my, dC = 2.f * mx, dD = -2.f * mx;
        const float d_mu = (dA * B + A * dB) / CD - A * B * (dC * D + C * dD) / (CD * CD);
        const float d_xx = -A * B / (C * D * D);
        const float d_xy = 2.f * A / CD;
        ws.d_mu[i] = d_mu, ws.d_xx[i] = d_xx, ws.d_xy[i] = d_xy;
      }
    }
    return s;
  });
  if (d_x) {
    // x enters through μx = G*x, E[x²] = G*x², E[xy] = G*(x·y); the blur is self-adjoint.
    const float k = scale / float(n);
    blur(ws.d_mu.data(), ws.mu_y.data(), ws.tmp.data(), w, h);  // mu_y no longer needed
    blur(ws.d_xx.data(), ws.yy.data(), ws.tmp.data(), w, h);
    blur(ws.d_xy.data(), ws.xy.data(), ws.tmp.data(), w, h);
    for (size_t i = 0; i < n; ++i) {
      const float x = a.pixels[i * 3 + c], y = b.pixels[i * 3 + c];
      d_x[i * stride] += k * (ws.mu_y[i] + 2.f * x * ws.yy[i] + y * ws.xy[i]);
    }
  }
  return total / double(n);
}

}  // namespace

double l2_loss(const Image& r, const Image& t, std::vector<float>& grad, float weight) {
  CINE_ASSERT(r.pixels.size() == t.pixels.size());
  const size_t n = r.pixels.size();
  grad.resize(n);
  const float k = 2.f * weight / float(n);
  return ordered_sum(size_t(r.height), [&](size_t y) {
    double s = 0;
    const size_t row = size_t(r.width) * r.channels;
    for (size_t i = y * row; i < (y + 1) * row; ++i) {
      const float d = r.pixels[i] - t.pixels[i];
      s += double(d) * d;
      grad[i] = k * d;
    }
    return s;
  }) / double(n);
}

double l1_loss(const Image& r, const Image& t, std::vector<float>& grad, float weight) {
  const size_t n = r.pixels.size();
  grad.resize(n, 0.f);
  const float k = weight / float(n);
  return ordered_sum(size_t(r.height), [&](size_t y) {
    double s = 0;
    const size_t row = size_t(r.width) * r.channels;
    for (size_t i = y * row; i < (y + 1) * row; ++i) {
      const float d = r.pixels[i] - t.pixels[i];
      s += std::abs(double(d));
      grad[i] += d > 0.f ? k : (d < 0.f ? -k : 0.f);
    }
    return s;
  }) / double(n);
}

double ssim(const Image& a, const Image& b) {
  SsimWorkspace ws;
  double s = 0;
  for (int c = 0; c < 3; ++c) s += ssim_channel(a, b, c, ws, nullptr, 3, 0.f);
  return s / 3.0;
}

double dssim_loss(const Image& r, const Image& t, std::vector<float>& grad, float weight, SsimWorkspace& ws) {
  grad.resize(r.pixels.size(), 0.f);
  double s = 0;
  // d(1 − mean over channels)/dx = −(1/3)·dSSIM_c/dx.
  for (int c = 0; c < 3; ++c) s += ssim_channel(r, t, c, ws, grad.data() + c, 3, -weight / 3.f);
  return 1.0 - s / 3.0;
}

double shape_loss(const SplatScene& scene, std::vector<float>& g, float weight) {
  const size_t n = scene.size();
  if (n == 0) return 0.0;
  double total = 0;
  const float k = weight / float(n);
  for (size_t i = 0; i < n; ++i) {
    const float* l = &scene.log_scales[3 * i];
    int lo = 0, hi = 0;
    for (int a = 1; a < 3; ++a) {
      if (l[a] < l[lo]) lo = a;
      if (l[a] > l[hi]) hi = a;
    }
    const float ratio = std::exp(2.f * (l[lo] - l[hi]));  // min(s)²/max(s)²
    total += 1.0 - ratio;
    if (lo != hi && weight != 0.f) {
      g[3 * i + lo] += -2.f * ratio * k;
      g[3 * i + hi] += 2.f * ratio * k;
    }
  }
  return total / double(n);
}

}  // namespace cine::recon
