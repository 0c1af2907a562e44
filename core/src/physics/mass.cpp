#include "cine/physics/mass.h"

#include <cmath>
#include <limits>
#include <numbers>

#include "cine/parallel.h"

namespace cine {
namespace {

// ln Gamma(a). std::lgamma also stores the sign of Gamma(a) in the global `signgam`, a data race when
// two threads build models at once (the editor's preview worker beside the main thread: TSan,
// LoopPreview.*); glibc's lgamma_r returns the same value and keeps the sign local.
double log_gamma(double a) {
  int sign = 0;
  return ::lgamma_r(a, &sign);
}

// Series: P(a,x) = e^-x x^a / Gamma(a+1) * sum_n x^n / ((a+1)...(a+n)).
double gamma_p_series(double a, double x) {
  double term = 1.0 / a, sum = term;
  for (int n = 1; n < 500; ++n) {
    term *= x / (a + n);
    sum += term;
    if (std::abs(term) < std::abs(sum) * 1e-16) break;
  }
  return sum * std::exp(-x + a * std::log(x) - log_gamma(a));
}

// Continued fraction for Q(a,x) = 1 - P(a,x) (modified Lentz).
double gamma_q_fraction(double a, double x) {
  const double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 500; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-16) break;
  }
  return std::exp(-x + a * std::log(x) - log_gamma(a)) * h;
}

// Density of chi2(3): x^(1/2) e^(-x/2) / (2^(3/2) Gamma(3/2)) = sqrt(x) e^(-x/2) / sqrt(2 pi).
double chi2_3_pdf(double x) { return x <= 0 ? 0.0 : std::sqrt(x) * std::exp(-0.5 * x) / std::sqrt(2.0 * std::numbers::pi); }

// Inverse standard normal CDF (Acklam's rational approximation, ~1e-9), only used as a start.
double normal_quantile(double p) {
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                             1.383577518672690e+02, -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01, -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00, 2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  const double lo = 0.02425;
  if (p < lo) {
    const double q = std::sqrt(-2 * std::log(p));
    return (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
           ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  }
  if (p > 1 - lo) return -normal_quantile(1 - p);
  const double q = p - 0.5, r = q * q;
  return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
         (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
}

}  // namespace

double regularized_gamma_p(double a, double x) {
  if (x <= 0) return 0.0;
  if (x < a + 1.0) return gamma_p_series(a, x);
  return 1.0 - gamma_q_fraction(a, x);
}

double chi2_3_cdf(double x) { return regularized_gamma_p(1.5, 0.5 * x); }

double chi2_3_quantile(double p) {
  if (!(p > 0.0)) return 0.0;
  if (!(p < 1.0)) return std::numeric_limits<double>::infinity();
  // Wilson-Hilferty: chi2_k ~ k (1 - 2/(9k) + z sqrt(2/(9k)))^3.
  const double k = 3.0, z = normal_quantile(p);
  const double w = 1.0 - 2.0 / (9.0 * k) + z * std::sqrt(2.0 / (9.0 * k));
  double x = std::max(1e-8, k * w * w * w);
  double lo = 0.0, hi = std::numeric_limits<double>::infinity();
  for (int it = 0; it < 100; ++it) {
    const double f = chi2_3_cdf(x) - p;
    if (f < 0) lo = x; else hi = x;
    const double pdf = chi2_3_pdf(x);
    double next = pdf > 0 ? x - f / pdf : x;
    if (!(next > lo && next < hi)) next = std::isinf(hi) ? 2.0 * x + 1.0 : 0.5 * (lo + hi);  // guard
    if (std::abs(next - x) <= 1e-14 * x) { x = next; break; }
    x = next;
  }
  return x;
}

double confidence_ellipsoid_volume(double sx, double sy, double sz, double confidence) {
  const double q = chi2_3_quantile(confidence);
  return 4.0 / 3.0 * std::numbers::pi * (sx * sy * sz) * q * std::sqrt(q);
}

std::vector<double> gaussian_masses(const SplatScene& scene, const MassParams& params) {
  const size_t n = scene.size();
  std::vector<double> mass(n);
  const double q = chi2_3_quantile(params.confidence);
  const double factor = params.density * 4.0 / 3.0 * std::numbers::pi * q * std::sqrt(q);
  const float* ls = scene.log_scales.data();
  parallel_for(n, 16384, [&](size_t b, size_t e) {
    for (size_t i = b; i < e; ++i) {
      // sqrt(det Sigma) = product of the standard deviations = exp(sum of log-scales).
      const double log_det_half = double(ls[3 * i]) + double(ls[3 * i + 1]) + double(ls[3 * i + 2]);
      mass[i] = factor * std::exp(log_det_half);
    }
  });
  return mass;
}

}  // namespace cine
