#pragma once
// The external force and torque on a cluster (eqs. 14, 19: F = sum_i f(p_i, t), tau = sum_i
// r_i x f(p_i, t)), summed on 6 sigma points or per Gaussian. Sigma points reproduce the offsets'
// count, first and second moments, so they are exact for a field linear across the cluster and
// miss where it is not (a region's falloff edge, near a spiral's axis, noise cells smaller than
// the cluster). `mark_nonlinear_clusters` finds those clusters once per model (the fields at
// rest at a few times; docs/physics.md); each is summed on the sigma points of the
// parts of a split along its principal axes (2, 4 or 8 parts, 6 points each: the fewest that
// reach the per-Gaussian sums), else per Gaussian. A cluster that moves into such a place is
// caught in motion: each step re-checks the clusters that moved far from their last check
// (recheck_sums_in_motion) and sums per Gaussian those whose sum misses.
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
// What the simulation uses: per Gaussian where model.sampling says so, else as model.exact_sum says
// (sigma points where it is empty).
ForceTorque external_sum(const PhysicsModel& model, size_t k, const Vec3d& x, const Eigen::Matrix3d& R, double t);
// The sum (kSum*) the simulation uses for cluster k at state s: as external_sum above, but per
// Gaussian where the state's last check in motion found the model's sum missing.
uint8_t sum_mode(const PhysicsModel& model, const SimState& s, size_t k);
ForceTorque external_sum(const PhysicsModel& model, size_t k, const Vec3d& x, const Eigen::Matrix3d& R, double t,
                         uint8_t mode);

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
// Clusters of at most 6 Gaussians are summed per Gaussian (exact, and no dearer than 6 points).
inline constexpr double kSumTolerance = 0.002;
void mark_nonlinear_clusters(PhysicsModel& model, double tolerance = kSumTolerance);

// Sums in motion (step calls it before the forces): each of `moving` whose centre is more than
// recheck_distance from the centre of its last check (at rest: the marking's) is checked again
// at its state's centre, rotation and field time t_field: its model sum (sigma points or parts)
// against the per-Gaussian one; where either error exceeds kSumTolerance, s.sum_per_gaussian[k]
// = 1 until the next check. A check where no field reaches any of its Gaussians is not recorded
// (the cluster is checked again next step: entering a region is caught at once). Each cluster
// alone (same bits at any thread count); nothing where
// model.exact_sum is empty (plain sigma points) or the sampling is per Gaussian.
void recheck_sums_in_motion(const PhysicsModel& model, const std::vector<uint32_t>& moving, double t_field,
                            SimState& s);
// Whether the sphere (c, r) reaches into the falloff shell of a region whose falloff is under 4 r:
// the weight bends (smoothstep, with kinks at both ends) over less than a few cluster sizes there,
// so no check a reach away holds; recheck_sums_in_motion sums such a cluster per Gaussian at every
// step it is there (at rest the marking's check stands).
bool near_sharp_region_edge(const PhysicsModel& model, const Vec3d& c, double r);
// The cluster's reach (its sigma points' largest distance from their mean), and at least
// 0.005 x the model's extent (a tight cluster would otherwise be checked every step).
double recheck_distance(const PhysicsModel& model, size_t k);

}  // namespace cine
