#pragma once
// The stages of one simulation step (sim.h: step), each a function with its own contract so that
// a reader sees the step's shape and a test can check one stage alone:
//   0. sums in motion:      recheck_sums_in_motion (force_sums.h: clusters that moved far from
//                           their last force-sum check are checked at the state)
//   1. forces:              evaluate_moving (every moving cluster's forces and torques at the state)
//   2. translational solve: solve_translation_implicit, or integrate_explicit for the explicit
//                           and semi-implicit integrators (which also rotate)
//   3. rotation:            solve_rotation_implicit
//   4. guard:               check_step (non-finite state or runaway energy fails the step)
//   5. wake-up:             wake_neighbours (frozen neighbours the moving clusters pull measurably)
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "cine/physics/sim.h"

namespace cine {

// Clusters the step advances: active and not pinned, ascending.
std::vector<uint32_t> moving_clusters(const PhysicsModel& model, const SimState& s);

// Everything one cluster feels at a state, split so that integrators can treat parts implicitly.
struct ClusterEval {
  Eigen::Matrix3d R, Iw, J;                   // rotation, world inertia, R (tr S I - S) R^T
  Vec3d omega;                                // angular velocity I_w^-1 L
  Vec3d f_ext, tau_ext;                       // fields (eq. 14) and their torque (eq. 19)
  Vec3d f_rest_el, tau_rest_el;               // pull to rest (eq. 9, summed over the members)
  Vec3d f_rest_damp_lin, f_rest_damp_rot;     // -zeta n v and -zeta omega x (R s)
  Vec3d tau_rest_damp_lin, tau_rest_damp_rot; // -zeta (R s) x v and -zeta J omega
  Vec3d f_graph_el, f_graph_damp;             // springs and dampers along graph edges (no torque)
};
// Stage 1, one cluster: forces and torques on cluster k at state s, fields at time t_field.
ClusterEval evaluate_cluster(const PhysicsModel& model, const SimState& s, size_t k, double t_field);
// Stage 1: evaluate_cluster for every moving cluster, in the order of `moving`.
std::vector<ClusterEval> evaluate_moving(const PhysicsModel& model, const SimState& s,
                                         const std::vector<uint32_t>& moving, double t_field);

// Stage 2, implicit Euler: the moving clusters' velocities v' from the linearly implicit backward
// Euler system (M + h C + h^2 K) v' = M v + h f(x), solved by block-Jacobi preconditioned
// conjugate gradients to a relative residual of 1e-7, then x' = x + h v'. Writes out.velocity,
// out.position and out.velocity_change (v' - v, the next solve's warm start) of the moving clusters.
void solve_translation_implicit(const PhysicsModel& model, const SimState& s, const std::vector<uint32_t>& moving,
                                const std::vector<ClusterEval>& ev, SimState& out);
// Stage 3, implicit Euler: per moving cluster (I_w + h C_r + h^2 K_r) omega' = L + h tau (the
// pull to rest's terms only when restore_orientation), L' = I_w omega', q' = exp(h omega') q.
// Reads out.velocity (stage 2's result); writes out.angular_momentum and out.rotation.
void solve_rotation_implicit(const PhysicsModel& model, const SimState& s, const std::vector<uint32_t>& moving,
                             const std::vector<ClusterEval>& ev, SimState& out);
// Stages 2 and 3 for explicit Euler (x, q advance with the old v, omega) and semi-implicit Euler
// (with the new ones): v' = v + h F / M, L' = L + h tau for every moving cluster.
void integrate_explicit(const PhysicsModel& model, const SimState& s, const std::vector<uint32_t>& moving,
                        const std::vector<ClusterEval>& ev, SimState& out);

// Stage 4: fails when a moving cluster's state is not finite or the energy exceeds
// energy_bound x the model's energy scale; the message names the step, the quantity, the bound
// and the parameter to blame.
Status check_step(const PhysicsModel& model, const SimState& out, const std::vector<uint32_t>& moving);

// Stage 5 (active set): a frozen, unpinned neighbour of a moving cluster becomes active when the
// graph springs to the moving clusters would displace it by more than wake_threshold x extent.
void wake_neighbours(const PhysicsModel& model, const std::vector<uint32_t>& moving, SimState& out);

}  // namespace cine
