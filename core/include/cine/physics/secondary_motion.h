#pragma once
// Secondary motion: a per-Gaussian offset layer on top of the rigid clusters. A rigid cluster moves
// all its members alike, but each Gaussian feels its own field force and its own mass (under the
// `per_mass` reading a light Gaussian is displaced further, ~F / (m k)), and the Gaussian-level
// springs bend across cluster seams. The layer writes every Gaussian's position as its cluster's
// rigid position r plus an offset u and integrates u with the per-Gaussian model's own terms:
//
//   M u'' + C u' + K u = f(r + u, t) - M r'' - C r' - K (r - x0)
//
// M the Gaussians' masses, K the per-Gaussian stiffness (pull to rest w_i k, and the springs along
// the Gaussian-level kNN graph: central, with rest lengths, k_e = graph_scale k (w_a + w_b) / 2,
// w = m under per_mass, 1 under absolute), C the same with zeta, f each Gaussian's own field force:
// the right side is what the rigid motion leaves unbalanced on each Gaussian. Each step is the
// per-Gaussian model's linearly implicit Euler step (sim.cpp) written in the offsets: the springs
// linearised at the step's positions r + u (their current directions, and the geometric stiffness
// of a stretched spring): in total velocities V = r' + u', (M + h C + h^2 K) V_new = M V + h (f + the
// spring and rest forces at r + u), solved for u'_new = V_new - r'_new by a few block-Jacobi sweeps
// warm-started at u' (the matrix is block diagonally dominant, so the sweeps converge); u_new = u +
// h u'_new. Converged, r + u is the per-Gaussian model's own trajectory at the same step whatever the
// clusters do; the clusters give the coarse motion, so a few sweeps resolve the local detail (a
// two-grid split). Springs linearised once at rest instead
// read a spring turning with its cluster as a stretch (docs/lab.md measures the difference). The
// layer is driven by the clusters and does not act on them, so it runs after the cluster loop, over
// its frames, in every loop mode (periodic: cycles over the periodic frames until the offsets
// repeat, the last two cross-faded as the clusters are; ping-pong and blend as the clusters), one
// step a frame or `steps_per_frame` sub-steps along the rigid motion interpolated linearly between
// frames. Anchored Gaussians and members of pinned clusters keep u = 0.
// Parallel over Gaussians with double buffers: the same bits at any thread count.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "cine/physics/loop.h"
#include "cine/physics/pose_update.h"
#include "cine/physics/sim.h"
#include "cine/result.h"
#include "cine/scene.h"

namespace cine {

struct SecondaryParams {
  int sweeps = 2;      // block-Jacobi sweeps of the neighbour coupling per step (>= 1)
  int neighbours = 8;  // kNN k of the Gaussian-level graph (the per-Gaussian model's graph.k)
  int steps_per_frame = 1;  // implicit steps a frame (1 to 100): more, the reference's sub-steps, at that x the simulation
};
Status check_secondary_params(const SecondaryParams& p);

// Rest-only data, built once per model, in the scene's order or in `source`'s (the playback order).
struct SecondaryFit {
  size_t gaussian_count = 0;
  int sweeps = 2;
  int steps_per_frame = 1;
  double h = 0.1;                     // one frame of simulated time (physics dt); a step is h / steps_per_frame
  std::vector<uint32_t> start;        // (n + 1) CSR of each Gaussian's graph neighbours
  std::vector<uint32_t> neighbour;    // Gaussian ids
  std::vector<double> spring;         // (3 per slot) k_e, zeta_e, rest length
  std::vector<float> mass;            // (n) m_i
  std::vector<float> pull, drag;      // (n) w_i k, w_i zeta
  std::vector<uint8_t> fixed;         // (n) keeps u = 0
  std::vector<int32_t> cluster_of;    // (n)
  std::vector<double> rest;           // (n x 3) rest positions
};

// Fails when the parameters are out of range or the model does not belong to the scene.
Result<SecondaryFit> secondary_fit(const SplatScene& rest, const PhysicsModel& model, const SecondaryParams& params = {},
                                   const std::vector<uint32_t>* source = nullptr);

// The offsets of every frame of a loop: (frames + 1) x (3 n) floats in the fit's order, scene units,
// world frame; frame N equals frame 0 bit for bit for the looping modes (as the poses do).
struct SecondaryMotion {
  std::vector<std::vector<float>> offset;
  int cycles = 0;  // periodic: cycles run
  size_t bytes_per_frame() const { return offset.empty() ? 0 : offset.front().size() * sizeof(float); }
};

// Runs the layer over `loop`'s frames (made by simulate_loop(model, params)). Fields see the
// model's field set (periodic mode: its periodic copy, as simulate_loop makes it). A set `cancel`
// flag ends it at its next frame with an error ending in "cancelled" (the editor's preview).
Result<SecondaryMotion> simulate_secondary(const SecondaryFit& fit, const PhysicsModel& model, const LoopParams& params,
                                           const LoopTrajectory& loop, const std::atomic<bool>* cancel = nullptr);

// Playback: the rigid cluster poses (apply_cluster_poses, pose_update.h) plus one frame's offsets
// (3 n floats) added to the positions in the same pass over the Gaussians (pose_update.cpp, so
// the offsets are added while the block is in cache); rotations as apply_cluster_poses.
void apply_cluster_poses_offset(size_t n, const float* rest_positions, const float* rest_rotations, const int* cluster_of,
                                const ClusterPose* poses, const float* offsets, float* out_positions,
                                float* out_rotations);

}  // namespace cine
