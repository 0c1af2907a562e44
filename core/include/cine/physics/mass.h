#pragma once
// Per-Gaussian mass from the confidence ellipsoid of its covariance (paper eq. 12):
//   V_i = 4/3 pi sqrt(det Sigma_i) (F^-1_chi2(3)(lambda))^(3/2),   m_i = rho V_i.
#include <vector>

#include "cine/result.h"
#include "cine/scene.h"

namespace cine {

// Regularised lower incomplete gamma P(a, x) (series for x < a+1, continued fraction otherwise).
double regularized_gamma_p(double a, double x);
// CDF of the chi-square distribution with 3 degrees of freedom: P(3/2, x/2).
double chi2_3_cdf(double x);
// Inverse of chi2_3_cdf for p in (0, 1): Wilson-Hilferty start, then Newton on the CDF (its
// derivative is the chi-square density), bisection-guarded. Accurate to ~1e-12 relative.
double chi2_3_quantile(double p);

// Volume of the lambda-confidence ellipsoid of a Gaussian whose standard deviations along its
// principal axes are sx, sy, sz (so sqrt(det Sigma) = sx sy sz).
double confidence_ellipsoid_volume(double sx, double sy, double sz, double confidence);

struct MassParams {
  double density = 1000.0;    // rho, mass per scene-unit^3
  double confidence = 0.95;   // lambda in (0, 1)
};

// (n) masses of every Gaussian of the scene (activations applied to the log-scales).
std::vector<double> gaussian_masses(const SplatScene& scene, const MassParams& params);

// Validates the user-facing parameters (names them in the message); the ranges are the project
// file's (project/project_keys.cpp).
Status check_mass_params(const MassParams& params);

}  // namespace cine
