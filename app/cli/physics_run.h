#pragma once
// Shared by `simulate` and `animate`: project -> scene -> physics model -> loop trajectory, with
// progress on stderr, and the per-frame posed scene.
#include <chrono>
#include <filesystem>
#include <string>

#include "cine/physics/cluster_order.h"
#include "cine/physics/loop.h"
#include "cine/project/project.h"
#include "cine/scene.h"
#include "cine/physics/skinning.h"

namespace cine::cli {

struct PhysicsRun {
  std::filesystem::path project_path;
  Project project;
  SplatScene scene;     // as the file stores it
  PhysicsModel model;   // built on `scene`
  ClusterOrder order;   // playback order: the scene regrouped by cluster (cine/physics/cluster_order.h)
  SplatScene playback;  // the scene in that order, what renderers get
  SkinningWeights skin; // in playback order; empty unless the project's posing is "skinned"
  LoopTrajectory loop;
  double build_s = 0, simulate_s = 0;
};

// Loads and simulates; `frames_override` > 0 replaces the project's loop length.
Result<PhysicsRun> run_project(const std::filesystem::path& project_path, int frames_override = 0);

// Writes frame f's posed positions and rotations into `out`, a copy of run.playback.
void pose_frame(const PhysicsRun& run, int frame, SplatScene& out);

// "label: frame i/N, elapsed 1.2 s, ETA 3.4 s" on stderr, at most ~4 times a second and at the end.
class ProgressLine {
 public:
  explicit ProgressLine(std::string label);
  void update(int done, int total);

 private:
  std::string label_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace cine::cli
