#include "cine/physics/loop_seam.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace cine {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  if (v.size() % 2) return v[mid];
  const double hi = v[mid];
  return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + mid));
}

double ratio(double a, double b) { return b > 0 ? a / b : (a > 0 ? INFINITY : 1.0); }

}  // namespace

double pose_combination_rms(const PhysicsModel& m, const std::vector<const std::vector<ClusterPose>*>& poses,
                            const std::vector<double>& w) {
  // A Gaussian at rest position p0 = com + r moves to p0 + D p0 + t, so sum_j w_j p_j = E p0 + e
  // with E = sum w_j D_j, e = sum w_j t_j (the p0 terms cancel). Over a cluster:
  // sum_i |E com + e + E r_i|^2 = n |a|^2 + 2 a . E s + tr(E S E^T), a = E com + e.
  double total = 0;
  for (size_t k = 0; k < m.cluster_count(); ++k) {
    Eigen::Matrix3d E = Eigen::Matrix3d::Zero();
    Vec3d e = Vec3d::Zero();
    for (size_t j = 0; j < poses.size(); ++j) {
      const ClusterPose& P = (*poses[j])[k];
      for (int r = 0; r < 3; ++r) {
        e[r] += w[j] * double(P.t[r]);
        for (int c = 0; c < 3; ++c) E(r, c) += w[j] * double(P.d[3 * r + c]);
      }
    }
    const Vec3d a = E * m.bodies.com[k] + e;
    const double s2 = m.bodies.count[k] * a.squaredNorm() + 2.0 * a.dot(E * m.bodies.offset_sum[k]) +
                      (E * m.bodies.offset_moment[k] * E.transpose()).trace();
    total += std::max(0.0, s2);
  }
  const double n = std::max<double>(1.0, double(m.gaussian_count));
  return std::sqrt(total / n);
}

namespace {
// The seam from each frame's step (frame f -> f + 1) and second difference (centred on f).
LoopSeam seam_of(const std::vector<double>& steps, const std::vector<double>& accels) {
  LoopSeam s;
  const int T = int(steps.size());
  s.seam_step = steps[T - 1];
  s.median_step = median(steps);
  s.step_ratio = ratio(s.seam_step, s.median_step);
  s.seam_accel = accels[0];
  s.median_accel = median(accels);
  s.accel_ratio = ratio(s.seam_accel, s.median_accel);
  for (int f = 0; f < T; ++f) {
    const double r = ratio(accels[f], s.median_accel);
    if (r > s.worst_accel_ratio) s.worst_accel_ratio = r, s.worst_accel_frame = f;
  }
  return s;
}
}  // namespace

LoopSeam measure_loop_seam(const PhysicsModel& m, const LoopTrajectory& loop) {
  const int T = loop.frames;
  if (T < 2 || int(loop.poses.size()) < T) return {};
  auto frame = [&](int f) { return &loop.poses[size_t(((f % T) + T) % T)]; };
  std::vector<double> steps(T), accels(T);
  for (int f = 0; f < T; ++f) {
    steps[f] = pose_combination_rms(m, {frame(f + 1), frame(f)}, {1.0, -1.0});
    accels[f] = pose_combination_rms(m, {frame(f + 1), frame(f), frame(f - 1)}, {1.0, -2.0, 1.0});
  }
  return seam_of(steps, accels);
}

LoopSeam measure_loop_seam(int T, const std::vector<std::vector<float>>& positions) {
  if (T < 2 || int(positions.size()) < T) return {};
  auto frame = [&](int f) -> const std::vector<float>& { return positions[size_t(((f % T) + T) % T)]; };
  std::vector<double> steps(T), accels(T);
  for (int f = 0; f < T; ++f) {
    const std::vector<float>&a = frame(f + 1), &b = frame(f), &c = frame(f - 1);
    double s2 = 0, a2 = 0;
    for (size_t i = 0; i < a.size(); ++i) {
      const double d = double(a[i]) - b[i], dd = double(a[i]) - 2.0 * double(b[i]) + c[i];
      s2 += d * d, a2 += dd * dd;
    }
    const double n = std::max<double>(1.0, double(a.size() / 3));
    steps[f] = std::sqrt(s2 / n), accels[f] = std::sqrt(a2 / n);
  }
  return seam_of(steps, accels);
}

std::string LoopSeam::describe() const {
  char b[256];
  std::snprintf(b, sizeof b,
                "seam: step %.3gx its median, velocity change %.3gx its median (largest velocity change %.3gx at "
                "frame %d)",
                step_ratio, accel_ratio, worst_accel_ratio, worst_accel_frame);
  return b;
}

}  // namespace cine
