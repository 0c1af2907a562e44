#pragma once
// Seamless loops (paper §3.3.3, eq. 16): a forward run F_f and a backward run F_b under
// time-reversed forcing (fields see T - t), blended F(t) = beta F_f(t) + (1 - beta) F_b(T - t),
// beta = 1 - t / T, so F(0) = F_f(0) = rest = F_b(0) = F(T). Also ping-pong (forward, then played
// back) and plain forward (no loop).
#include <string>
#include <vector>

#include "cine/physics/pose_update.h"
#include "cine/physics/sim.h"

namespace cine {

enum class LoopMode { blend, pingpong, forward };
const char* loop_mode_name(LoopMode m);

struct LoopParams {
  int frames = 48;          // loop length N: the video has frames 0..N-1, frame N would equal frame 0
  double fps = 24.0;        // playback rate of the video (simulated time per frame is physics dt)
  LoopMode mode = LoopMode::blend;
};
Status check_loop_params(const LoopParams& p);  // ranges from project/project_keys.cpp

struct LoopTrajectory {
  int frames = 0;                                // N
  double fps = 24.0;
  std::vector<std::vector<ClusterPose>> poses;   // (N + 1) x K; poses[N] equals poses[0] bit for bit
};

// Pose of every cluster for a simulated state (a rigid transform).
std::vector<ClusterPose> poses_of_state(const PhysicsModel& model, const SimState& s);
// Eq. 16 blend of two states with weight beta on `forward`.
std::vector<ClusterPose> blend_poses(const PhysicsModel& model, const SimState& forward, const SimState& backward,
                                     double beta);

// Simulates and blends. On a diverging simulation returns its error (with the failing step); a set
// `cancel` flag ends it early with the error "... cancelled".
Result<LoopTrajectory> simulate_loop(const PhysicsModel& model, const LoopParams& loop, const Progress& progress = {},
                                     const std::atomic<bool>* cancel = nullptr);

// FNV-1a 64 over every pose's bytes: the determinism fingerprint of a trajectory.
uint64_t trajectory_hash(const LoopTrajectory& t);

}  // namespace cine
