#include "cine/physics/force_sums.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "cine/parallel.h"
#include "cine/physics/field_points.h"

namespace cine {

namespace {

// Force and torque of the fields at the points x + r_i (r_i = R offset(i)), each force times the
// weight of its group of `group` points (1 without weights), summed in order; the fields evaluated
// together (eval_fields_at_points).
template <class Offset>
ForceTorque sum_at_points(const PhysicsModel& m, size_t n, Offset&& offset, const double* weight, int group,
                          const Vec3d& x, const Eigen::Matrix3d& R, double t) {
  thread_local std::vector<Vec3d> r, p, f;
  r.resize(n), p.resize(n), f.resize(n);
  for (size_t i = 0; i < n; ++i) r[i] = R * offset(i), p[i] = x + r[i];
  eval_fields_at_points(m.fields, p.data(), n, t, f.data());
  ForceTorque s;
  for (size_t i = 0; i < n; ++i) {
    const Vec3d fi = weight ? Vec3d(weight[i / group] * f[i]) : f[i];
    s.force += fi;
    s.torque += r[i].cross(fi);
  }
  return s;
}

// Groups of 6 sigma points (offsets in the rest frame), one weight per group.
ForceTorque groups_sum(const PhysicsModel& m, const Vec3d* offset, const double* weight, size_t groups, const Vec3d& x,
                       const Eigen::Matrix3d& R, double t) {
  return sum_at_points(m, 6 * groups, [&](size_t i) { return offset[i]; }, weight, 6, x, R, t);
}

// Cluster k's j-th member's offset, rest frame.
Vec3d member_offset(const PhysicsModel& m, size_t k, size_t j) {
  const uint32_t i = m.clustering.members[m.clustering.member_start[k] + j];
  return Eigen::Map<const Eigen::Vector3f>(&m.rest_offset[3 * i]).cast<double>();
}
size_t member_count(const PhysicsModel& m, size_t k) {
  return m.clustering.member_start[k + 1] - m.clustering.member_start[k];
}

// Count, sum and second moment of a set of offsets.
struct Moments {
  double n = 0;
  Vec3d sum = Vec3d::Zero();
  Eigen::Matrix3d moment = Eigen::Matrix3d::Zero();
};

// 6 sigma points of a set of offsets from its moments.
void sigma_points(const Moments& s, Vec3d* out, double& weight) {
  const Vec3d mean = s.sum / s.n;
  const Eigen::Matrix3d C = s.moment / s.n - mean * mean.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C);
  for (int a = 0; a < 3; ++a) {
    const Vec3d d = std::sqrt(3.0 * std::max(0.0, eig.eigenvalues()[a])) * eig.eigenvectors().col(a);
    out[2 * a] = mean + d;
    out[2 * a + 1] = mean - d;
  }
  weight = s.n / 6.0;
}

// Cluster k's members by octant: the side of each principal axis of their offsets (about the
// mean; axis 0 the shortest) as bits 0-2.
void octant_moments(const PhysicsModel& m, size_t k, Moments (&octant)[8]) {
  const double cnt = m.bodies.count[k];
  const Vec3d mean = m.bodies.offset_sum[k] / cnt;
  const Eigen::Matrix3d C = m.bodies.offset_moment[k] / cnt - mean * mean.transpose();
  const Eigen::Matrix3d axes = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(C).eigenvectors();
  for (size_t j = 0; j < member_count(m, k); ++j) {
    const Vec3d r = member_offset(m, k, j);
    const Vec3d a = axes.transpose() * (r - mean);
    Moments& o = octant[(a.x() >= 0) | ((a.y() >= 0) << 1) | ((a.z() >= 0) << 2)];
    o.n += 1, o.sum += r, o.moment += r * r.transpose();
  }
}

// The parts a split along the principal axes in `axes` (bits 0-2) makes of the octants: the
// sigma points of each non-empty part.
void split_points(const Moments (&octant)[8], int axes, std::vector<Vec3d>& offset, std::vector<double>& weight) {
  Moments part[8];
  for (int o = 0; o < 8; ++o) {
    Moments& p = part[o & axes];
    p.n += octant[o].n, p.sum += octant[o].sum, p.moment += octant[o].moment;
  }
  offset.clear(), weight.clear();
  for (int g = 0; g < 8; ++g) {
    if (part[g].n == 0) continue;
    offset.resize(offset.size() + 6);
    weight.push_back(0);
    sigma_points(part[g], &offset[offset.size() - 6], weight.back());
  }
}

// The per-Gaussian sums of cluster k at (x, R) and the largest they could be (force_sum_error).
struct Reference {
  ForceTorque exact;
  double f_scale = 0, tau_scale = 0;
};
Reference reference(const PhysicsModel& m, size_t k, const Vec3d& x, const Eigen::Matrix3d& R, double t) {
  const size_t n = member_count(m, k);
  thread_local std::vector<Vec3d> r, p, f;
  r.resize(n), p.resize(n), f.resize(n);
  for (size_t j = 0; j < n; ++j) r[j] = R * member_offset(m, k, j), p[j] = x + r[j];
  eval_fields_at_points(m.fields, p.data(), n, t, f.data());
  Reference ref;
  for (size_t j = 0; j < n; ++j) {
    ref.exact.force += f[j];
    ref.exact.torque += r[j].cross(f[j]);
    ref.f_scale += f[j].norm();
    ref.tau_scale += r[j].norm() * f[j].norm();
  }
  return ref;
}
ForceSumError sum_error(const Reference& ref, const ForceTorque& sum) {
  ForceSumError e;
  if (ref.f_scale > 0) e.force = (sum.force - ref.exact.force).norm() / ref.f_scale;
  if (ref.tau_scale > 0) e.torque = (sum.torque - ref.exact.torque).norm() / ref.tau_scale;
  return e;
}

// The splits a marked cluster tries, in order.
const std::vector<int>& split_axes_tried() {
  // Axis bits (0 the shortest principal axis): the longest alone, then the others, pairs, all.
  static const std::vector<int> axes = {4, 2, 1, 6, 5, 3, 7};
  return axes;
}

}  // namespace

ForceTorque sigma_point_sum(const PhysicsModel& m, size_t k, const Vec3d& x, const Eigen::Matrix3d& R, double t) {
  // The plain sum, point by point (what the fallback's cost is measured against).
  ForceTorque s;
  for (int j = 0; j < 6; ++j) {
    const Vec3d r = R * m.sample_offset[6 * k + j];
    const Vec3d f = m.sample_weight[k] * m.fields.eval(x + r, t);
    s.force += f;
    s.torque += r.cross(f);
  }
  return s;
}

ForceTorque parts_sum(const PhysicsModel& m, size_t k, const Vec3d& x, const Eigen::Matrix3d& R, double t) {
  if (m.octant_start.size() != m.cluster_count() + 1) return {};
  const uint32_t b = m.octant_start[k], e = m.octant_start[k + 1];
  if (b == e) return {};
  return groups_sum(m, &m.octant_offset[6 * size_t(b)], &m.octant_weight[b], e - b, x, R, t);
}

ForceTorque per_gaussian_sum(const PhysicsModel& m, size_t k, const Vec3d& x, const Eigen::Matrix3d& R, double t) {
  return sum_at_points(m, member_count(m, k), [&](size_t j) { return member_offset(m, k, j); }, nullptr, 1, x, R, t);
}

ForceTorque external_sum(const PhysicsModel& m, size_t k, const Vec3d& x, const Eigen::Matrix3d& R, double t,
                         uint8_t mode) {
  switch (mode) {
    case kSumPerGaussian: return per_gaussian_sum(m, k, x, R, t);
    case kSumParts: return parts_sum(m, k, x, R, t);
    default: return sigma_point_sum(m, k, x, R, t);
  }
}

namespace {
// The model's own choice for cluster k: per Gaussian where its sampling says so, else its mark.
uint8_t model_sum_mode(const PhysicsModel& m, size_t k) {
  if (m.params.sampling == ForceSampling::per_gaussian) return kSumPerGaussian;
  return m.exact_sum.empty() ? kSumSigmaPoints : m.exact_sum[k];
}
}  // namespace

ForceTorque external_sum(const PhysicsModel& m, size_t k, const Vec3d& x, const Eigen::Matrix3d& R, double t) {
  return external_sum(m, k, x, R, t, model_sum_mode(m, k));
}

uint8_t sum_mode(const PhysicsModel& m, const SimState& s, size_t k) {
  const bool missed = !m.exact_sum.empty() && s.sum_per_gaussian.size() == m.cluster_count() && s.sum_per_gaussian[k];
  return missed ? kSumPerGaussian : model_sum_mode(m, k);
}

double recheck_distance(const PhysicsModel& m, size_t k) {
  const Vec3d mean = m.bodies.offset_sum[k] / m.bodies.count[k];
  double reach = 0;
  for (int j = 0; j < 6; ++j) reach = std::max(reach, (m.sample_offset[6 * k + j] - mean).norm());
  return std::max(reach, 0.005 * m.extent);
}

bool near_sharp_region_edge(const PhysicsModel& m, const Vec3d& c, double r) {
  for (const CompiledField& f : m.fields.fields) {
    const auto& g = f.spec.region;
    if (g.global || g.falloff >= 4 * r) continue;
    const double d = (c - g.center).norm();
    if (d + r > g.radius && d - r < g.radius + g.falloff) return true;
  }
  return false;
}

void recheck_sums_in_motion(const PhysicsModel& m, const std::vector<uint32_t>& moving, double t, SimState& s) {
  const size_t K = m.cluster_count();
  if (m.params.sampling != ForceSampling::sigma_points || m.exact_sum.size() != K || m.fields.empty()) return;
  if (s.sum_per_gaussian.size() != K) s.sum_per_gaussian.assign(K, 0);
  if (s.sum_checked_at.size() != K) s.sum_checked_at = m.bodies.com;
  parallel_for(moving.size(), 16, [&](size_t b, size_t e) {
    for (size_t j = b; j < e; ++j) {
      const uint32_t k = moving[j];
      if (m.exact_sum[k] == kSumPerGaussian) continue;  // exact already
      const Vec3d& x = s.position[k];
      if (near_sharp_region_edge(m, x, m.bodies.radius[k])) {  // not recorded: tested again next step
        s.sum_per_gaussian[k] = 1;
        continue;
      }
      if ((x - s.sum_checked_at[k]).norm() <= recheck_distance(m, k)) continue;
      s.sum_per_gaussian[k] = 0;
      // Where no field reaches a Gaussian yet the check is not recorded: the cluster is checked
      // again at the next step, so one that enters a region's falloff is caught on entering.
      if (!m.fields.touches(x, m.bodies.radius[k])) continue;
      const Eigen::Matrix3d R = s.rotation[k].toRotationMatrix();
      const Reference ref = reference(m, k, x, R, t);
      const ForceSumError err = sum_error(ref, external_sum(m, k, x, R, t, m.exact_sum[k]));
      s.sum_per_gaussian[k] = std::max(err.force, err.torque) > kSumTolerance ? 1 : 0;
      if (ref.f_scale > 0) s.sum_checked_at[k] = x;
    }
  });
}

ForceSumError force_sum_error(const PhysicsModel& m, size_t k, double t, const ForceTorque& sum) {
  return sum_error(reference(m, k, m.bodies.com[k], Eigen::Matrix3d::Identity(), t), sum);
}
ForceSumError force_sum_error(const PhysicsModel& m, size_t k, const Vec3d& x, const Eigen::Matrix3d& R, double t,
                              const ForceTorque& sum) {
  return sum_error(reference(m, k, x, R, t), sum);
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
  const std::vector<double>& times = nonlinearity_check_times();
  std::vector<std::vector<Vec3d>> offset(K);
  std::vector<std::vector<double>> weight(K);
  parallel_for(K, 16, [&](size_t b, size_t e) {
    std::vector<Reference> ref(times.size());
    for (size_t k = b; k < e; ++k) {
      if (member_count(m, k) <= 6) {  // its Gaussians are no more points than the sigma points
        m.exact_sum[k] = kSumPerGaussian;
        continue;
      }
      if (m.pinned[k] || !m.influenced[k]) continue;
      for (size_t i = 0; i < times.size(); ++i) ref[i] = reference(m, k, m.bodies.com[k], I, times[i]);
      auto within = [&](auto&& sum) {
        for (size_t i = 0; i < times.size(); ++i) {
          const ForceSumError err = sum_error(ref[i], sum(times[i]));
          if (std::max(err.force, err.torque) > tolerance) return false;
        }
        return true;
      };
      if (within([&](double t) { return sigma_point_sum(m, k, m.bodies.com[k], I, t); })) continue;
      // Not linear across the cluster: the fewest sigma points of parts (halves, quadrants, octants
      // along its principal axes) that reach the per-Gaussian sums (a cluster that merely straddles
      // an edge or sits beside an axis), while fewer points than Gaussians; else every Gaussian.
      Moments octant[8];
      octant_moments(m, k, octant);
      m.exact_sum[k] = kSumPerGaussian;
      for (int axes : split_axes_tried()) {
        split_points(octant, axes, offset[k], weight[k]);
        if (offset[k].size() >= member_count(m, k)) continue;
        if (within([&](double t) {
              return groups_sum(m, offset[k].data(), weight[k].data(), weight[k].size(), m.bodies.com[k], I, t);
            })) {
          m.exact_sum[k] = kSumParts;
          break;
        }
      }
      if (m.exact_sum[k] == kSumPerGaussian) offset[k].clear(), weight[k].clear();
    }
  });
  for (size_t k = 0; k < K; ++k) {
    m.octant_start[k + 1] = m.octant_start[k] + uint32_t(weight[k].size());
    m.octant_offset.insert(m.octant_offset.end(), offset[k].begin(), offset[k].end());
    m.octant_weight.insert(m.octant_weight.end(), weight[k].begin(), weight[k].end());
  }
}

}  // namespace cine
