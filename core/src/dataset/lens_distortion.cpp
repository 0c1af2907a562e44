#include "cine/dataset/lens_distortion.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "cine/parallel.h"

namespace cine {
namespace {

constexpr int kMaxIterations = 100;
constexpr double kTolerance = 1e-12;         // on the forward formula's residual, relative to max(1, |x_d|)
constexpr double kHalfPi = 1.5707963267948966;
const double kMaxTan = std::tan(75.0 * kHalfPi / 90.0);  // the undistorted field of view is capped at ±75°

double fisheye_theta_d(const LensDistortion& l, double theta) {
  const double t2 = theta * theta;
  return theta * (1 + t2 * (l.k[0] + t2 * (l.k[1] + t2 * (l.k[2] + t2 * l.k[3]))));
}
double fisheye_theta_d_derivative(const LensDistortion& l, double theta) {
  const double t2 = theta * theta;
  return 1 + t2 * (3 * l.k[0] + t2 * (5 * l.k[1] + t2 * (7 * l.k[2] + t2 * 9 * l.k[3])));
}

// d distort / d undistorted by central differences: the Newton direction and the fold test need
// only its sign and rough size; the convergence test uses the exact forward formula.
Eigen::Matrix2d jacobian(const LensDistortion& lens, const Eigen::Vector2d& x) {
  Eigen::Matrix2d J;
  for (int a = 0; a < 2; ++a) {
    const double h = 1e-6 * std::max(1.0, std::abs(x[a]));
    Eigen::Vector2d lo = x, hi = x;
    lo[a] -= h, hi[a] += h;
    J.col(a) = (distort(lens, hi) - distort(lens, lo)) / (2 * h);
  }
  return J;
}

// Whether the radial-tangential model still grows outwards at radius² r2: d(r s(r))/dr > 0, i.e.
// s + 2 r² ds/d(r²) > 0 (the tangential terms are small beside it). Beyond that radius it folds back
// and a pixel there is not what the lens imaged.
bool radially_increasing(const LensDistortion& l, double r2) {
  const double num = 1 + r2 * (l.k[0] + r2 * (l.k[1] + r2 * (l.k[2] + r2 * l.k[3])));
  const double den = 1 + r2 * (l.d[0] + r2 * (l.d[1] + r2 * l.d[2]));
  const double dnum = l.k[0] + r2 * (2 * l.k[1] + r2 * (3 * l.k[2] + r2 * 4 * l.k[3]));
  const double dden = l.d[0] + r2 * (2 * l.d[1] + r2 * 3 * l.d[2]);
  const double s = num / den, ds = (dnum * den - num * dden) / (den * den);
  return den > 0 && s + 2 * r2 * ds > 0;
}

std::optional<Eigen::Vector2d> undistort_fisheye(const LensDistortion& lens, const Eigen::Vector2d& xd) {
  const double theta_d = xd.norm();
  if (theta_d < 1e-15) return xd;
  const double tol = kTolerance * std::max(1.0, theta_d);
  double theta = std::min(theta_d, kHalfPi * 0.999);
  for (int it = 0; it < kMaxIterations; ++it) {
    const double g = fisheye_theta_d(lens, theta) - theta_d;
    const double dg = fisheye_theta_d_derivative(lens, theta);
    if (std::abs(g) < tol) {
      if (!(dg > 0) || theta >= kHalfPi) return std::nullopt;  // folded, or behind the camera
      return Eigen::Vector2d(xd * (std::tan(theta) / theta_d));
    }
    if (!(dg > 0)) return std::nullopt;
    double next = theta - g / dg;
    // Keep θ in (0, π/2): halve towards the bound instead of stepping past it.
    if (next <= 0) next = 0.5 * theta;
    if (next >= kHalfPi) next = 0.5 * (theta + kHalfPi);
    theta = next;
  }
  return std::nullopt;
}

std::optional<Eigen::Vector2d> undistort_radial_tangential(const LensDistortion& lens, const Eigen::Vector2d& xd) {
  const double tol = kTolerance * std::max(1.0, xd.norm());
  Eigen::Vector2d x = xd;
  Eigen::Vector2d f = distort(lens, x) - xd;
  for (int it = 0; it < kMaxIterations; ++it) {
    const Eigen::Matrix2d J = jacobian(lens, x);
    if (f.norm() < tol) {
      if (!(J.determinant() > 0)) return std::nullopt;  // beyond a fold: not what the lens imaged
      return x;
    }
    const Eigen::Vector2d step = J.fullPivLu().solve(-f);
    if (!step.allFinite()) return std::nullopt;
    // Damped: halve the step until the residual decreases.
    double scale = 1;
    Eigen::Vector2d next = x + step, fn = distort(lens, next) - xd;
    for (int h = 0; h < 30 && !(fn.norm() < f.norm()); ++h) {
      scale *= 0.5;
      next = x + scale * step;
      fn = distort(lens, next) - xd;
    }
    if (!(fn.norm() < f.norm())) return std::nullopt;  // no descent: a critical point
    x = next, f = fn;
  }
  return std::nullopt;
}

}  // namespace

bool LensDistortion::is_identity() const {
  if (kind == Kind::none) return true;
  for (double v : k)
    if (v != 0) return false;
  if (kind == Kind::fisheye) return false;  // θ_d = θ is still not a pinhole
  for (double v : d)
    if (v != 0) return false;
  return p1 == 0 && p2 == 0;
}

Eigen::Vector2d distort(const LensDistortion& l, const Eigen::Vector2d& u) {
  const double x = u.x(), y = u.y();
  switch (l.kind) {
    case LensDistortion::Kind::none: return u;
    case LensDistortion::Kind::fisheye: {
      const double r = u.norm();
      if (r < 1e-15) return u;
      return u * (fisheye_theta_d(l, std::atan(r)) / r);
    }
    case LensDistortion::Kind::radial_tangential: {
      const double r2 = x * x + y * y;
      const double num = 1 + r2 * (l.k[0] + r2 * (l.k[1] + r2 * (l.k[2] + r2 * l.k[3])));
      const double den = 1 + r2 * (l.d[0] + r2 * (l.d[1] + r2 * l.d[2]));
      const double s = num / den;
      return {x * s + 2 * l.p1 * x * y + l.p2 * (r2 + 2 * x * x), y * s + l.p1 * (r2 + 2 * y * y) + 2 * l.p2 * x * y};
    }
  }
  return u;
}

std::optional<Eigen::Vector2d> undistort(const LensDistortion& lens, const Eigen::Vector2d& distorted) {
  switch (lens.kind) {
    case LensDistortion::Kind::none: return distorted;
    case LensDistortion::Kind::fisheye: return undistort_fisheye(lens, distorted);
    case LensDistortion::Kind::radial_tangential: return undistort_radial_tangential(lens, distorted);
  }
  return std::nullopt;
}

std::optional<Intrinsics> undistorted_intrinsics(const DistortedCamera& camera) {
  const Intrinsics& in = camera.intrinsics;
  if (in.width < 2 || in.height < 2 || !(in.fx > 0) || !(in.fy > 0)) return std::nullopt;
  // Innermost undistorted coordinate of each border: left (max x), right (min x), top (max y), bottom (min y).
  double left = -kMaxTan, right = kMaxTan, top = -kMaxTan, bottom = kMaxTan;
  auto edge = [&](bool vertical, double fixed, double& bound, bool take_max) {
    const int n = vertical ? in.height : in.width;
    const int samples = std::min(n, 1024);
    int failed = 0;
    for (int s = 0; s < samples; ++s) {
      const double along = 0.5 + (n - 1) * (samples > 1 ? double(s) / (samples - 1) : 0.5);
      const double u = vertical ? fixed : along, v = vertical ? along : fixed;
      const auto x = undistort(camera.lens, {(u - in.cx) / in.fx, (v - in.cy) / in.fy});
      if (!x) { ++failed; continue; }
      const double c = vertical ? x->x() : x->y();
      bound = take_max ? std::max(bound, c) : std::min(bound, c);
    }
    return 2 * failed <= samples;  // corners of a circular fisheye may fail; an edge may not
  };
  if (!edge(true, 0.5, left, true) || !edge(true, in.width - 0.5, right, false) || !edge(false, 0.5, top, true) ||
      !edge(false, in.height - 0.5, bottom, false))
    return std::nullopt;
  if (!(right > left) || !(bottom > top)) return std::nullopt;
  Intrinsics out;
  out.width = in.width, out.height = in.height;
  // Pixel centres 0.5 and W - 0.5 land on the rectangle's sides.
  out.fx = (in.width - 1) / (right - left);
  out.cx = 0.5 - out.fx * left;
  out.fy = (in.height - 1) / (bottom - top);
  out.cy = 0.5 - out.fy * top;
  return out;
}

Image undistort_image(const Image& image, const DistortedCamera& camera, const Intrinsics& pinhole, Image* valid) {
  const Intrinsics& in = camera.intrinsics;
  const int C = image.channels, W = image.width, H = image.height;
  Image out(pinhole.width, pinhole.height, C, 0.f);
  if (valid) *valid = Image(pinhole.width, pinhole.height, 1, 0.f);
  const bool check_fold = camera.lens.kind == LensDistortion::Kind::radial_tangential;
  parallel_for(size_t(pinhole.height), 8, [&](size_t b, size_t e) {
    for (size_t py = b; py < e; ++py)
      for (int px = 0; px < pinhole.width; ++px) {
        const Eigen::Vector2d x((px + 0.5 - pinhole.cx) / pinhole.fx, (double(py) + 0.5 - pinhole.cy) / pinhole.fy);
        const Eigen::Vector2d xd = distort(camera.lens, x);
        // Source position in pixel-index coordinates (pixel (i, j)'s centre is (i, j)).
        const double sx = in.fx * xd.x() + in.cx - 0.5, sy = in.fy * xd.y() + in.cy - 0.5;
        constexpr double slack = 1e-3;
        if (!(sx >= -slack && sx <= W - 1 + slack && sy >= -slack && sy <= H - 1 + slack)) continue;
        if (check_fold && !radially_increasing(camera.lens, x.squaredNorm())) continue;
        const double cxp = std::clamp(sx, 0.0, double(W - 1)), cyp = std::clamp(sy, 0.0, double(H - 1));
        const int x0 = std::min(int(cxp), W - 2 < 0 ? 0 : W - 2), y0 = std::min(int(cyp), H - 2 < 0 ? 0 : H - 2);
        const int x1 = std::min(x0 + 1, W - 1), y1 = std::min(y0 + 1, H - 1);
        const float fx = float(cxp - x0), fy = float(cyp - y0);
        for (int c = 0; c < C; ++c) {
          const float top = image.at(x0, y0, c) * (1 - fx) + image.at(x1, y0, c) * fx;
          const float bot = image.at(x0, y1, c) * (1 - fx) + image.at(x1, y1, c) * fx;
          out.at(px, int(py), c) = top * (1 - fy) + bot * fy;
        }
        if (valid) valid->at(px, int(py), 0) = 1.f;
      }
  });
  return out;
}

}  // namespace cine
