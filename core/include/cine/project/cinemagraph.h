#pragma once
// The cinemagraph pipeline that the CLI and the editor share: project -> scene -> physics model ->
// loop trajectory -> posed frames. Each stage is its own function so the editor can re-run only
// what a change touches (a new loop length re-simulates; a new cluster size rebuilds the model).
#include <atomic>
#include <filesystem>
#include <string>

#include "cine/physics/affine_posing.h"
#include "cine/physics/cluster_order.h"
#include "cine/physics/loop.h"
#include "cine/physics/relaxed_posing.h"
#include "cine/physics/secondary_motion.h"
#include "cine/physics/skinning.h"
#include "cine/project/project.h"
#include "cine/scene.h"

namespace cine {

struct Cinemagraph {
  std::filesystem::path project_path;
  Project project;
  SplatScene scene;     // as the file stores it
  PhysicsModel model;   // built on `scene`
  ClusterOrder order;   // playback order: the scene regrouped by cluster (cine/physics/cluster_order.h)
  SplatScene playback;  // the scene in that order, what renderers get
  SkinningWeights skin; // in playback order; empty when the project's posing is "rigid"
  AffineFit affine;     // per cluster; empty unless the project's posing is "affine"
  RelaxFit relax;       // in playback order; empty unless the project's posing is "relaxed"
  SecondaryFit secondary;  // in playback order (simulate_posing); empty unless the project's posing is "secondary"
  LoopTrajectory loop;
  // posing "secondary": every frame's per-Gaussian offsets for `loop` (simulate_posing); empty for
  // another posing or a periodic loop's draft, which then play rigid.
  SecondaryMotion secondary_motion;
  double build_s = 0, simulate_s = 0;  // wall time of the last build_model / simulate
};

// Stage 1: reads the project and its scene. `frames_override` > 0 replaces the loop length.
Result<Cinemagraph> load_cinemagraph(const std::filesystem::path& project_path, int frames_override = 0);

// Stage 2: masses, clusters, graph (cine/physics/sim.h), the playback order, skinning weights and affine fit
// from c.scene and c.project. Errors name the project file.
Status build_model(Cinemagraph& c);

// Stage 3: the loop from c.model and c.project.loop. A set `cancel` flag ends it early with an
// error ending in "cancelled"; c.loop is only replaced on success.
Status simulate(Cinemagraph& c, const Progress& progress = {}, const std::atomic<bool>* cancel = nullptr);

// Stage 3b, what the posing adds to a finished loop (simulate runs it; the editor's preview after
// its own simulate_loop): with posing "secondary" fits the layer to c.model and simulates the
// per-Gaussian offsets of c.loop (cine/physics/secondary_motion.h), else clears them. `cancel` as
// simulate's; on failure the offsets are cleared (c.loop then plays rigid).
Status simulate_posing(Cinemagraph& c, const std::atomic<bool>* cancel = nullptr);

// All three stages.
Result<Cinemagraph> run_project(const std::filesystem::path& project_path, int frames_override = 0,
                                const Progress& progress = {}, const std::atomic<bool>* cancel = nullptr);

// "100,000 Gaussians in 1,234 clusters (... graph edges, ... pinned, ... reached by a field)".
std::string describe_model(const Cinemagraph& c);

// Writes frame f's posed positions and rotations into `out`, a copy of c.playback.
void pose_frame(const Cinemagraph& c, int frame, SplatScene& out);

}  // namespace cine
