#pragma once
// How visible a loop's wrap is: the step (frame T-1 -> 0) and the change of velocity (the second
// difference centred on frame 0, with frame T = frame 0) across the wrap, each relative to its
// median over the loop. A seamless loop scores about 1 on both; a bounce (velocity flipping sign,
// as ping-pong and eq. 16's palindrome give) scores far above 1 on the second.
#include <string>
#include <vector>

#include "cine/physics/loop.h"

namespace cine {

// RMS over all Gaussians of |sum_j w_j p_j| where p_j is a Gaussian's position under poses[j]
// (the weights sum to 0: {1, -1} is the step between two frames, {1, -2, 1} the second difference).
// Exact for rigid cluster poses, in closed form from each cluster's count and offset moments.
double pose_combination_rms(const PhysicsModel& model, const std::vector<const std::vector<ClusterPose>*>& poses,
                            const std::vector<double>& weights);

struct LoopSeam {
  double seam_step = 0, median_step = 0, step_ratio = 0;     // RMS step of frame T-1 -> 0 (scene units)
  double seam_accel = 0, median_accel = 0, accel_ratio = 0;  // RMS second difference at frame 0
  double worst_accel_ratio = 0;  // the largest second difference anywhere over its median (a bounce)
  int worst_accel_frame = 0;
  std::string describe() const;  // "seam: step 1.02x median, velocity change 0.9x (worst 1.3x at frame 20)"
};
LoopSeam measure_loop_seam(const PhysicsModel& model, const LoopTrajectory& loop);
// The same on posed positions (3 n floats a frame, frames 0..T-1; frame T is frame 0): for posings
// that move Gaussians apart from their cluster (cine/physics/secondary_motion.h).
LoopSeam measure_loop_seam(int frames, const std::vector<std::vector<float>>& positions);

}  // namespace cine
