#pragma once
// Relaxed posing: a cheap per-Gaussian relaxation inside the clusters at playback time. Rigid
// clusters put seams between them (the lab's local, neighbour-pair error); the per-Gaussian model
// has none but costs a per-Gaussian simulation. Here the clusters' simulated poses stay the coarse
// solution and a few block-Jacobi sweeps of the per-Gaussian elastic network (every Gaussian pulled
// to its rest position, linearised springs along the Gaussian-level kNN graph: the per-Gaussian
// reference's own stiffness) smooth the fine detail, like the smoothing step of a two-grid solver:
//
//   K u = g,   K = the per-Gaussian stiffness (pull to rest w_i k + springs k_e d d^T, d the rest
//              edge direction), g_i = w_i k phi_c: cluster c's share of its elastic force per unit
//              weight, phi_c = (k (n_c dx_c + D_c s_c) + sum_e k_e d d^T (u_c - u_o)) / (k n_c),
//              blended between neighbouring clusters by skinning weights when given
//   u <- u + A^-1 (g - K u)   (A the 3x3 diagonal blocks; start: the rigid or skinned displacement)
//
// Damping is a multiple of stiffness in both models (zeta / k on every term), so in the
// overdamped local modes the filtered forcing the clusters carry is what the fine solve needs.
// Anchored Gaussians and those of pinned clusters keep their pose. Orientations stay the
// clusters' (or the skinned blend's). Parallel over Gaussians with a double buffer: the same bits
// at any thread count.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "cine/physics/pose_update.h"
#include "cine/physics/sim.h"
#include "cine/physics/skinning.h"
#include "cine/result.h"
#include "cine/scene.h"

namespace cine {

struct RelaxParams {
  int iterations = 2;  // block-Jacobi sweeps per frame (0: the start, rigid or skinned; lab: 2 is as good as 8)
  int neighbours = 8;  // kNN k of the Gaussian-level graph (the per-Gaussian reference's graph.k)
};

// Rest-only data, built once per model (in the scene's order, or any order with `gathered`).
struct RelaxFit {
  size_t gaussian_count = 0, cluster_count = 0;
  int iterations = 2;
  std::vector<uint32_t> start;      // (n + 1) CSR of each Gaussian's graph neighbours
  std::vector<uint32_t> neighbour;  // Gaussian ids
  std::vector<float> spring;        // (4 per slot) rest direction d (unit) and stiffness k_e
  std::vector<float> pull;          // (n) w_i k
  std::vector<float> inverse;       // (n x 9) A_i^-1, row-major
  std::vector<uint8_t> fixed;       // (n) keeps its pose
  std::vector<int32_t> cluster_of;  // (n)
  // Cluster level (phi_c): rest centres, weight sums n_c, weighted offset sums s_c, the graph.
  std::vector<double> com, weight_sum, offset_sum;  // (K x 3), (K), (K x 3)
  std::vector<uint32_t> edge_a, edge_b;
  std::vector<double> edge_dir_k;   // (E x 4) rest direction a -> b and k_e / k
  std::vector<uint8_t> cluster_fixed;  // (K) pinned
};

// `rest` is the model's scene, or its rows reordered with row j = the model's Gaussian source[j]
// (the playback order, cine/physics/cluster_order.h); the fit is then in that order.
// Fails when iterations or neighbours are out of range or the model does not belong to the scene.
Result<RelaxFit> relax_fit(const SplatScene& rest, const PhysicsModel& model, const RelaxParams& params = {},
                           const std::vector<uint32_t>* source = nullptr);

// Positions of one frame: the start (rigid poses, or the skinned blend when `skin` is set), then the
// fit's Jacobi sweeps; rotations as the start's. rest_positions, rest_rotations in the fit's order.
void apply_relaxed_poses(const RelaxFit& fit, const float* rest_positions, const float* rest_rotations,
                         const SkinningWeights* skin, const ClusterPose* poses, float* out_positions,
                         float* out_rotations);

// `iterations` block-Jacobi sweeps of K u = target (3 per Gaussian) from `displacement` (3 per
// Gaussian, updated in place); fixed Gaussians keep theirs.
void relax_sweeps(const RelaxFit& fit, int iterations, const float* target, float* displacement);

}  // namespace cine
