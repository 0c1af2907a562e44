#include "cine/physics/force_sums.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "cine/parallel.h"

namespace cine {

namespace {

// Groups of 6 sigma points (offsets in the rest frame), one weight per group.
ForceTorque points_sum(const PhysicsModel& m, const Vec3d* offset, const double* weight, size_t groups, const Vec3d& x,
                       const Eigen::Matrix3d& R, double t) {
  ForceTorque s;
  for (size_t g = 0; g < groups; ++g)
    for (int j = 0; j < 6; ++j) {
      const Vec3d r = R * offset[6 * g + j];
      const Vec3d f = weight[g] * m.fields.eval(x + r, t);
      s.force += f;
      s.torque += r.cross(f);
    }
  return s;
}

// 6 sigma points of a set of offsets from its count, sum and second moment.
void sigma_points(double count, const Vec3d& sum, const Eigen::Matrix3d& moment, Vec3d* out, double& weight) {
  const Vec3d mean = sum / count;
  const Eigen::Matrix3d C = moment / count - mean * mean.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C);
  for (int a = 0; a < 3; ++a) {
    const Vec3d d = std::sqrt(3.0 * std::max(0.0, eig.eigenvalues()[a])) * eig.eigenvectors().col(a);
    out[2 * a] = mean + d;
    out[2 * a + 1] = mean - d;
  }
  weight = count / 6.0;
}

// Cluster k's members split by the side of each principal axis of their offsets (about the
// mean): the octants' sigma points (empty octants dropped).
void octant_points(const PhysicsModel& m, size_t k, std::vector<Vec3d>& offset, std::vector<double>& weight) {
  const double cnt = m.bodies.count[k];
  const Vec3d mean = m.bodies.offset_sum[k] / cnt;
  const Eigen::Matrix3d C = m.bodies.offset_moment[k] / cnt - mean * mean.transpose();
  const Eigen::Matrix3d axes = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(C).eigenvectors();
  double n[8] = {};
  Vec3d sum[8];
  Eigen::Matrix3d moment[8];
  for (int o = 0; o < 8; ++o) sum[o].setZero(), moment[o].setZero();
  for (uint32_t j = m.clustering.member_start[k]; j < m.clustering.member_start[k + 1]; ++j) {
    const uint32_t i = m.clustering.members[j];
    const Vec3d r = Eigen::Map<const Eigen::Vector3f>(&m.rest_offset[3 * i]).cast<double>();
    const Vec3d a = axes.transpose() * (r - mean);
    const int o = (a.x() >= 0) | ((a.y() >= 0) << 1) | ((a.z() >= 0) << 2);
    n[o] += 1, sum[o] += r, moment[o] += r * r.transpose();
  }
  offset.clear(), weight.clear();
  for (int o = 0; o < 8; ++o) {
    if (n[o] == 0) continue;
    offset.resize(offset.size() + 6);
    weight.push_back(0);
    sigma_points(n[o], sum[o], moment[o], &offset[offset.size() - 6], weight.back());
  }
}

}  // namespace

ForceTorque sigma_point_sum(const PhysicsModel& m, size_t k, const Vec3d& x, const Eigen::Matrix3d& R, double t) {
  return points_sum(m, &m.sample_offset[6 * k], &m.sample_weight[k], 1, x, R, t);
}

ForceTorque octant_sum(const PhysicsModel& m, size_t k, const Vec3d& x, const Eigen::Matrix3d& R, double t) {
  if (m.octant_start.size() != m.cluster_count() + 1) return {};
  const uint32_t b = m.octant_start[k], e = m.octant_start[k + 1];
  if (b == e) return {};
  return points_sum(m, &m.octant_offset[6 * size_t(b)], &m.octant_weight[b], e - b, x, R, t);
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
  if (m.params.sampling == ForceSampling::per_gaussian) return per_gaussian_sum(m, k, x, R, t);
  switch (m.exact_sum.empty() ? kSumSigmaPoints : m.exact_sum[k]) {
    case kSumPerGaussian: return per_gaussian_sum(m, k, x, R, t);
    case kSumOctants: return octant_sum(m, k, x, R, t);
    default: return sigma_point_sum(m, k, x, R, t);
  }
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
  m.exact_sum.assign(K, kSumSigmaPoints);
  m.octant_start.assign(K + 1, 0);
  m.octant_offset.clear(), m.octant_weight.clear();
  if (m.params.sampling != ForceSampling::sigma_points || m.fields.empty()) return;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  std::vector<std::vector<Vec3d>> offset(K);
  std::vector<std::vector<double>> weight(K);
  parallel_for(K, 16, [&](size_t b, size_t e) {
    for (size_t k = b; k < e; ++k) {
      if (m.pinned[k] || !m.influenced[k]) continue;
      auto within = [&](auto&& sum) {
        for (double t : nonlinearity_check_times()) {
          const ForceSumError err = force_sum_error(m, k, t, sum(t));
          if (std::max(err.force, err.torque) > tolerance) return false;
        }
        return true;
      };
      if (within([&](double t) { return sigma_point_sum(m, k, m.bodies.com[k], I, t); })) continue;
      // Not linear across the cluster: its octants' 48 points, when they reach the per-Gaussian
      // sums (a cluster that merely straddles an edge or sits beside an axis), else every Gaussian.
      octant_points(m, k, offset[k], weight[k]);
      const bool octants_suffice = within([&](double t) {
        return points_sum(m, offset[k].data(), weight[k].data(), weight[k].size(), m.bodies.com[k], I, t);
      });
      m.exact_sum[k] = octants_suffice ? kSumOctants : kSumPerGaussian;
      if (!octants_suffice) offset[k].clear(), weight[k].clear();
    }
  });
  for (size_t k = 0; k < K; ++k) {
    m.octant_start[k + 1] = m.octant_start[k] + uint32_t(weight[k].size());
    m.octant_offset.insert(m.octant_offset.end(), offset[k].begin(), offset[k].end());
    m.octant_weight.insert(m.octant_weight.end(), weight[k].begin(), weight[k].end());
  }
}

}  // namespace cine
