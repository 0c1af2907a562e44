#pragma once
// The external force and torque on a cluster (eqs. 14, 19: F = sum_i f(p_i, t), tau = sum_i
// r_i x f(p_i, t)), summed on 6 sigma points or per Gaussian. Sigma points reproduce the offsets'
// count, first and second moments, so they are exact for a field linear across the cluster and
// miss where it is not (a region's falloff edge, near a spiral's axis, noise cells smaller than
// the cluster). `mark_nonlinear_clusters` finds those clusters once per model (the fields at
// rest at a few times; docs/physics.md); each is summed on the sigma points of the
// parts of a split along its principal axes (2, 4 or 8 parts, 6 points each: the fewest that
// reach the per-Gaussian sums), else per Gaussian.
#include <Eigen/Core>
#include <vector>

#include "cine/physics/sim.h"

namespace cine {

struct ForceTorque {
  Vec3d force = Vec3d::Zero(), torque = Vec3d::Zero();
};

// Cluster k at centre x and rotation R, fields at time t.
ForceTorque sigma_point_sum(const PhysicsModel& model, size_t k, const Vec3d& x, const Eigen::Matrix3d& R, double t);
// The sigma points of cluster k's parts (model.octant_*, which hold the parts of any split;
// zero where it has none).
ForceTorque parts_sum(const PhysicsModel& model, size_t k, const Vec3d& x, const Eigen::Matrix3d& R, double t);
ForceTorque per_gaussian_sum(const PhysicsModel& model, size_t k, const Vec3d& x, const Eigen::Matrix3d& R, double t);
// model.exact_sum's values.
inline constexpr uint8_t kSumSigmaPoints = 0, kSumPerGaussian = 1, kSumParts = 2;
// What the simulation uses: per Gaussian where model.sampling says so, else as model.exact_sum says.
ForceTorque external_sum(const PhysicsModel& model, size_t k, const Vec3d& x, const Eigen::Matrix3d& R, double t);

// Error of `sum` against the per-Gaussian sum on cluster k at rest, relative to the largest the
// sums could be: |dF| / sum_i |f_i| and |dtau| / sum_i |r_i| |f_i| (0 where no field reaches).
struct ForceSumError {
  double force = 0, torque = 0;
};
ForceSumError force_sum_error(const PhysicsModel& model, size_t k, double t, const ForceTorque& sum);
// The same with cluster k moved to centre x and rotation R (the simulation's state).
ForceSumError force_sum_error(const PhysicsModel& model, size_t k, const Vec3d& x, const Eigen::Matrix3d& R, double t,
                              const ForceTorque& sum);

// The field times the check samples (seconds): spread over 10 s so that gusts and temporal noise
// are seen in several states.
const std::vector<double>& nonlinearity_check_times();
// Fills model.exact_sum (and the parts' sigma points): where, at rest, the sigma-point sums miss
// the per-Gaussian ones by more than `tolerance` (force or torque, as force_sum_error measures) at
// any of the check times, kSumParts if the sigma points of a split into halves, quadrants or
// octants along the principal axes (the first of the longest axis, the others, pairs, all three
// that has fewer points than the cluster has Gaussians) stay within it at every check time, else
// kSumPerGaussian. Only moving clusters a field reaches are checked; with per-Gaussian
// sampling nothing is marked.
void mark_nonlinear_clusters(PhysicsModel& model, double tolerance = 0.002);

}  // namespace cine
