#include "cine/physics/force_sums.h"

#include <algorithm>

#include "cine/parallel.h"

namespace cine {

ForceTorque sigma_point_sum(const PhysicsModel& m, size_t k, const Vec3d& x, const Eigen::Matrix3d& R, double t) {
  ForceTorque s;
  const double w = m.sample_weight[k];
  for (int j = 0; j < 6; ++j) {
    const Vec3d r = R * m.sample_offset[6 * k + j];
    const Vec3d f = w * m.fields.eval(x + r, t);
    s.force += f;
    s.torque += r.cross(f);
  }
  return s;
}

ForceTorque per_gaussian_sum(const PhysicsModel& m, size_t k, const Vec3d& x, const Eigen::Matrix3d& R, double t) {
  ForceTorque s;
  for (uint32_t j = m.clustering.member_start[k]; j < m.clustering.member_start[k + 1]; ++j) {
    const uint32_t i = m.clustering.members[j];
    const Vec3d r = R * Eigen::Map<const Eigen::Vector3f>(&m.rest_offset[3 * i]).cast<double>();
    const Vec3d f = m.fields.eval(x + r, t);
    s.force += f;
    s.torque += r.cross(f);
  }
  return s;
}

ForceTorque external_sum(const PhysicsModel& m, size_t k, const Vec3d& x, const Eigen::Matrix3d& R, double t) {
  if (m.params.sampling == ForceSampling::sigma_points && (m.exact_sum.empty() || !m.exact_sum[k]))
    return sigma_point_sum(m, k, x, R, t);
  return per_gaussian_sum(m, k, x, R, t);
}

ForceSumError force_sum_error(const PhysicsModel& m, size_t k, double t, const ForceTorque& sum) {
  ForceTorque exact;
  double f_scale = 0, tau_scale = 0;
  const Vec3d x = m.bodies.com[k];
  for (uint32_t j = m.clustering.member_start[k]; j < m.clustering.member_start[k + 1]; ++j) {
    const uint32_t i = m.clustering.members[j];
    const Vec3d r = Eigen::Map<const Eigen::Vector3f>(&m.rest_offset[3 * i]).cast<double>();
    const Vec3d f = m.fields.eval(x + r, t);
    exact.force += f;
    exact.torque += r.cross(f);
    f_scale += f.norm();
    tau_scale += r.norm() * f.norm();
  }
  ForceSumError e;
  if (f_scale > 0) e.force = (sum.force - exact.force).norm() / f_scale;
  if (tau_scale > 0) e.torque = (sum.torque - exact.torque).norm() / tau_scale;
  return e;
}

const std::vector<double>& nonlinearity_check_times() {
  static const std::vector<double> t = {0.0, 1.37, 2.91, 4.43, 6.07, 8.53};
  return t;
}

void mark_nonlinear_clusters(PhysicsModel& m, double tolerance) {
  const size_t K = m.cluster_count();
  m.exact_sum.assign(K, 0);
  if (m.params.sampling != ForceSampling::sigma_points || m.fields.empty()) return;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  parallel_for(K, 16, [&](size_t b, size_t e) {
    for (size_t k = b; k < e; ++k) {
      if (m.pinned[k] || !m.influenced[k]) continue;
      for (double t : nonlinearity_check_times()) {
        const ForceSumError err = force_sum_error(m, k, t, sigma_point_sum(m, k, m.bodies.com[k], I, t));
        if (std::max(err.force, err.torque) > tolerance) {
          m.exact_sum[k] = 1;
          break;
        }
      }
    }
  });
}

}  // namespace cine
