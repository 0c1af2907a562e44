#pragma once
// The cheap error estimate behind clustering.voxel_size "auto", adaptive resolution and the
// editor's physics panel (docs/physics.md, "Model size"; calibrated in docs/lab.md).
//
// A pilot: every stride-th Gaussian of the scene (about pilot_gaussians of them) simulated per
// Gaussian over 48 forward frames from rest, at the project's sub-steps s0 and at 2 s0. The error
// of a model (voxel v, s sub-steps) against the per-Gaussian reference (s_ref = 10 sub-steps, the
// lab's), RMS position error over the RMS motion, is estimated as
//   E(v, s)^2 = E_res(v)^2 + E_time(s)^2
//   E_time(s) = c_t |x(s0) - x(2 s0)| / motion * s0 * max(0, 1/s - 1/s_ref)
//               (Richardson: implicit Euler is first order, its error ~ h; the reference's own h/s_ref
//                part is common to both and drops out)
//   E_res(v)  = c_r |x_v(s0) - x(s0)| / motion            (the pilot clustered at v against the pilot
//                                                          per Gaussian, both at s0)
// A voxel finer than the pilot resolves (fewer than 2 pilot Gaussians per cluster) takes E_res from
// the finest resolved voxel by the power law of the two finest resolved ones.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "cine/physics/sim.h"
#include "cine/result.h"
#include "cine/scene.h"

namespace cine {

struct EstimateParams {
  size_t pilot_gaussians = 600;
  int frames = 48;                 // forward frames from rest (the lab's)
  double time_factor = 2.0;        // c_t: 2 for a first-order integrator (calibrated: docs/lab.md)
  double resolution_factor = 1.0;  // c_r (calibrated: docs/lab.md)
  double margin = 0.9;             // "auto" keeps the estimate under margin x tolerance
  int reference_steps = 10;        // s_ref: the sub-steps per frame of the reference the estimate targets
};

struct ModelPilot {
  ModelInputs inputs;                      // the project's inputs, per Gaussian, on the subsample
  SplatScene scene;                        // the subsample
  int base_steps = 1;                      // s0
  std::vector<std::vector<float>> fine;    // per frame: positions (3 m) per Gaussian at s0
  double motion = 0;                       // RMS displacement of `fine` from rest
  double time_error = 0;                   // c_t |x(s0) - x(2 s0)| / motion: the error of s0 against the exact solution
  std::vector<float> strain;               // (m) RMS displacement gradient along the pilot's kNN pairs
  double seconds = 0;                      // wall time spent building and running it
};
Result<ModelPilot> make_model_pilot(const SplatScene& scene, const ModelInputs& inputs, const EstimateParams& ep = {});

// E_time(s): the time part at s sub-steps per frame.
double time_error_at(const ModelPilot& pilot, int steps, const EstimateParams& ep = {});

struct ErrorEstimate {
  double resolution = 0, time = 0;  // fractions of the RMS motion
  bool extrapolated = false;        // E_res from the power law (voxel finer than the pilot resolves)
  double total() const;
};
// The estimate for inputs' clustering (voxel_size >= 0, or per_gaussian; adaptive) at sub-steps s.
Result<ErrorEstimate> estimate_error(const ModelPilot& pilot, const ModelInputs& inputs, int steps,
                                     const EstimateParams& ep = {});

struct AutoCandidate {
  double voxel_size = 0;     // 0 with per_gaussian
  bool per_gaussian = false;
  size_t clusters = 0;       // occupied voxels of the scene (the cluster count to expect)
  int steps = 1;             // the fewest sub-steps (>= s0) that keep the estimate under the bound
  ErrorEstimate estimate;
  double cost = 0;           // clusters x steps (simulation cost's proxy)
};
struct AutoChoice {
  AutoCandidate chosen;
  double tolerance = 0.02;
  std::vector<AutoCandidate> candidates;  // each voxel size tried, coarse to fine, then per Gaussian
};
// The cheapest candidate whose estimate stays under margin x tolerance: voxel sizes diagonal / d
// for d from 3 to 200 and per Gaussian, each at its fewest sufficient sub-steps.
Result<AutoChoice> choose_auto_model(const SplatScene& scene, const ModelInputs& inputs, const ModelPilot& pilot,
                                     const EstimateParams& ep = {});

// Per Gaussian of `scene`: the mean strain of the pilot Gaussians in its cell (or the 26 around),
// 0 where no pilot Gaussian is near (nothing known to move).
std::vector<float> spread_pilot_strain(const SplatScene& scene, const ModelPilot& pilot);

}  // namespace cine
