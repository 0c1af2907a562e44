#pragma once
// The lab (docs/lab.md, issue 12): sweeps that measure speed against accuracy, where the
// integrators and the renderer fail, written as plain JSON for scripts/lab_charts.py. Each sweep is
// a free function in its own lab_*.cpp; `cinesplat-cli lab` (cmd_lab.cpp) runs them all.
#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cine/camera.h"
#include "cine/physics/affine_posing.h"
#include "cine/physics/graph.h"
#include "cine/physics/loop.h"
#include "cine/physics/relaxed_posing.h"
#include "cine/physics/secondary_motion.h"
#include "cine/physics/skinning.h"
#include "cine/project/project.h"
#include "cine/result.h"
#include "cine/scene.h"

namespace cine::gpu {
class SplatRenderer;
}

namespace cine::lab {

struct LabOptions {
  bool quick = true;                 // minutes (CI) instead of the full run (under an hour)
  std::filesystem::path assets;      // the project's assets/ folder (plant.cine.json, lab/*.cine.json)
  int repeats() const { return quick ? 1 : 3; }  // timings are medians of this many runs
  // Physics sweep and playback points to run (substrings of their labels; empty: all). The project
  // default always runs (the tables compare with it). For development runs, not the docs' run.
  std::vector<std::string> points;
  bool wants_point(const std::string& label, bool is_default) const;
};

// Wall-clock stopwatch and the median the lab quotes.
using Clock = std::chrono::steady_clock;
inline double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
double median(std::vector<double> v);
// CPU seconds of all this process's threads: what work costs whatever else the shared machine runs
// (its wall time depends on how many other jobs hold the cores).
double process_cpu_seconds();

// The machine a run was made on: nproc, CPU model, load average (1/5/15 min) now.
nlohmann::json machine_info();
nlohmann::json load_average();

// A lab scene: a project (fields, anchors, clustering) and a subsample of its Gaussians small
// enough for the per-Gaussian reference simulation.
struct LabScene {
  std::string name;
  std::filesystem::path project_path;
  Project project;
  size_t full_count = 0;   // Gaussians in the scene file
  size_t stride = 1;       // every stride-th Gaussian kept
  SplatScene scene;        // the subsample
  SplatScene full;         // every Gaussian of the file (the playback costs)
  std::string field_setup; // the project's "lab_note": what drives it and why
};
// The demo plant and the shared-data scenes of assets/lab/ (those whose data is absent are left out,
// with a notice in `skipped`).
Result<std::vector<LabScene>> load_lab_scenes(const LabOptions& options, std::vector<std::string>& skipped);

// How a trajectory's poses move a scene's Gaussians: rigidly with their cluster, or skinned (the
// blend of neighbouring cluster transforms) when `skin` is set; with `affine` set the cluster poses
// are first replaced by their affine fits (cine/physics/affine_posing.h); with `relax` set the
// per-Gaussian relaxation follows (cine/physics/relaxed_posing.h); with `secondary` set each frame's
// per-Gaussian offsets are added to the rigid poses (cine/physics/secondary_motion.h).
struct Posing {
  const PhysicsModel* model = nullptr;
  const SkinningWeights* skin = nullptr;
  const AffineFit* affine = nullptr;
  const RelaxFit* relax = nullptr;
  const SecondaryMotion* secondary = nullptr;
};
// Frame `frame` of `loop` posed.
void pose_scene(const SplatScene& rest, const Posing& how, const LoopTrajectory& loop, size_t frame, float* positions,
                float* rotations);

// Trajectory a against the reference b (same frames), RMS over frames and Gaussians: the distance
// of every Gaussian (`position`; `displacement` is the reference's RMS distance from rest), and the
// error of the vector between the two ends of every neighbour pair (`local`; `local_motion` the
// reference's RMS change of those vectors): the local deformation, where rigid clusters put seams.
struct TrajectoryErrors {
  double position = 0, displacement = 0, local = 0, local_motion = 0;
};
TrajectoryErrors trajectory_errors(const SplatScene& rest, const Graph& pairs, const Posing& how_a,
                                   const LoopTrajectory& a, const Posing& how_b, const LoopTrajectory& b);

// Physics error against cost on one scene: per point simulation and build time, RMS position,
// local (neighbour-pair) and loop-seam error against the per-Gaussian small-step reference.
nlohmann::json physics_error_sweep(const LabScene& scene, const LabOptions& options);

// Playback on the whole scene (lab_playback.cpp): pose update and simulation per frame, and the
// poses a loop stores per frame, of the project's rigid model beside the skinned, relaxed and
// per-Gaussian models of the sweep (`sweep_label` names the sweep point with each one's errors).
nlohmann::json playback_costs(const LabScene& scene, const LabOptions& options);

// Stability maps: per integrator, the step multiplier k x stiffness (and x damping) multiplier grid,
// each cell stable / diverged / inaccurate, with the analytic prediction of stability_report.
nlohmann::json stability_maps(const LabScene& scene, const LabOptions& options);

// Renderer lab (needs a current GL context and a renderer made in it).
// One frame of the GL renderer against the CPU reference: PSNR (capped at kPsnrCap for identical
// images), largest channel difference, and the median wall time of each over `runs` frames.
constexpr double kPsnrCap = 120.0;
struct RenderComparison {
  double psnr = 0, max_abs = 0, gpu_ms = 0, cpu_ms = 0, coverage = 0;
};
RenderComparison compare_renderers(gpu::SplatRenderer& renderer, const SplatScene& scene, const Camera& camera,
                                   int gpu_runs, int cpu_runs);
// A ball of n splats of SH degree 3 (sizes ~ scale), seeded.
SplatScene synthetic_ball(size_t n, float scale, uint32_t seed);
// Where the renderer fails: very large and very thin Gaussians, at and behind the near plane, huge counts.
nlohmann::json render_failure_cases(gpu::SplatRenderer& renderer, const LabOptions& options);
// GL against CPU: PSNR and time against splat count and image size.
nlohmann::json render_scaling(gpu::SplatRenderer& renderer, const LabOptions& options);

}  // namespace cine::lab
