#pragma once
// 3DGS optimisation on the CPU: random view order from our own seeded RNG, photometric loss (L2, or
// 3DGS's (1−λ)·L1 + λ·D-SSIM) plus λ_shape·L_shape (paper eq. 4), Adam with per-group learning rates,
// position rate decayed exponentially and scaled by the camera extent, SH degree raised over time,
// densification / pruning / opacity reset on the 3DGS schedule scaled to the iteration count.
//
// The state (Trainer minus its scratch) is everything a checkpoint holds: resuming gives the same
// bits as an uninterrupted run.
#include <atomic>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "cine/camera.h"
#include "cine/image.h"
#include "cine/recon/adam.h"
#include "cine/recon/densify.h"
#include "cine/recon/exposure.h"
#include "cine/recon/losses.h"
#include "cine/recon/rasterizer.h"
#include "cine/rng.h"
#include "cine/result.h"
#include "cine/scene.h"

namespace cine::recon {

struct TrainView {
  std::string name;
  Camera camera;
  Image image;  // (h x w x 3), composited on the training background
  Image weight; // (h x w x 1) how much each pixel counts in the loss (masks, undistortion); empty = all fully
};

enum class PhotoLoss { l2, l1_ssim };

struct TrainConfig {
  int iterations = 7000;
  Vec3f background = Vec3f::Ones();
  // Each step renders on a uniformly random colour instead of `background` (3DGS's --random_background,
  // nerfstudio's "random"): transparency can then never pass for the scenery, so what the photos see
  // must be made opaque. Only for opaque photos (captures without alpha; masked pixels are fine, they
  // take no loss): an image composited on `background` would teach the wrong colour there.
  bool random_background = false;
  PhotoLoss loss = PhotoLoss::l2;
  float ssim_weight = 0.2f;    // λ of (1−λ)·L1 + λ·D-SSIM
  // Per-image exposure compensation (cine/recon/exposure.h): the loss compares each photo with an
  // affine colour transform of the render, learned per photo at a rate decayed from exposure_lr to
  // exposure_lr_final over the run. Held-out views and exports render the scene alone.
  bool exposure = false;
  float exposure_lr = 1e-2f, exposure_lr_final = 1e-3f;
  float shape_lambda = 0.f;    // λ of eq. 5
  int sh_degree = 3;           // final SH degree
  int sh_interval = 0;         // iterations per SH degree step; 0 = iterations/30 (3DGS: 1000 of 30k)
  LearningRates lr;            // lr.position is the initial rate before scaling by the extent
  float position_lr_final = 1.6e-6f;
  int densify_from = -1;       // -1 = automatic (below)
  int densify_until = -1;
  int densify_interval = 100;
  int opacity_reset_interval = -1;
  // Opacity resets cap every opacity at this (3DGS: 0.01; nerfstudio's splatfacto, which OpenSplat
  // follows, resets to 0.2, twice its pruning threshold densify.min_opacity = 0.1).
  float opacity_reset_value = 0.01f;
  DensifyConfig densify;       // extent is filled in from the cameras; grad_threshold see below
  // Threshold on the mean view-space gradient; 0 = by loss: 2e-4 (3DGS, for its L1 loss) for l1ssim,
  // 2e-5 for L2, whose gradient 2·|error| is about 10x smaller than L1's at the errors that matter
  // (lego 400×400, 3000 iterations: 5e-5 ends at 8k Gaussians and 27.6 dB, 2e-5 at 22k and 29.1 dB).
  float densify_grad_threshold = 0.f;
  float extent = 0.f;          // 0 = from the cameras, as 3DGS's cameras_extent
  // Coarse-to-fine: the first coarse_fraction of the iterations render and compare at 1/coarse_factor
  // of the resolution (images box-downscaled), about coarse_factor² cheaper while the scene is a fog
  // of large Gaussians. coarse_fraction = 0 turns it off.
  int coarse_factor = 2;
  float coarse_fraction = 0.3f;
  uint64_t seed = 1;
  // A wall-clock budget: > 0 runs the schedule on the clock instead of on `iterations` (which is then
  // ignored): at the fraction f = elapsed / budget of the run, the coarse phase lasts while
  // f < coarse_fraction, SH degree is ⌊30 f⌋, densification runs every densify_interval iterations
  // from iteration 500 or f = 5% (whichever comes first; densify_from when set) while f < 50%,
  // opacity resets come every 10% of the run but at least opacity_reset_interval (default 1000)
  // iterations apart, the position rate decays over f, and the run ends when the budget is spent.
  // Explicit densify_until / sh_interval stay in iterations. Not bit-reproducible (it follows the clock).
  double time_budget_seconds = 0;
  // A timed run that also ends at this many iterations (0 = on the clock only): the run's fraction is
  // then the larger of iteration / max_iterations and elapsed / budget (rounded down to a multiple of
  // 1 / max_iterations), so the schedule follows whichever end comes first, and a machine that keeps
  // the iterations ahead of the clock gives the same bits at any speed. A sparse capture over-fits its
  // photos when more CPU only buys more iterations (house23, docs/reconstruction.md).
  int max_iterations = 0;
};

// "name=value" lines of every option that shapes the training trajectory (checkpoints store them so
// that a resume with other options is refused instead of silently giving another result).
std::string describe_options(const TrainConfig& config);

// The schedule a config resolves to for its iteration count.
struct Schedule {
  int sh_interval, densify_from, densify_until, densify_interval, opacity_reset_interval;
};
Schedule resolve_schedule(const TrainConfig& config);

// 1.1 × the largest distance of a camera centre from their mean (3DGS getNerfppNorm).
float camera_extent(const std::vector<TrainView>& views);

struct Trainer {
  TrainConfig config;
  Schedule schedule{};
  // State (saved in checkpoints).
  SplatScene params;  // raw parameters, stored SH degree = config.sh_degree
  AdamState adam;
  DensifyStats stats;
  Rng rng{1};
  int iteration = 0;                // iterations done
  std::vector<uint32_t> order;      // current epoch's view permutation
  size_t order_pos = 0;
  float extent = 1.f;
  ExposureState exposure;           // one transform per training view (config.exposure; else empty)
  // Timed runs (config.time_budget_seconds > 0): training time so far (set by train before each step)
  // and the last opacity reset. Not in checkpoints: a timed run does not resume.
  double elapsed_seconds = 0;
  int last_reset_step = 0;
  double last_reset_fraction = 0;
  int opacity_resets = 0;
  // Scratch (not state).
  std::vector<TrainView> coarse_views;  // the views at 1/coarse_factor resolution, made on first use
  ForwardState forward;
  SplatGradients grads;
  std::vector<float> dl_dimage, mean2d_grad;
  Image weighted_target;  // the view's image blended towards the render where its weight is < 1
  Image exposed;          // the render through the view's exposure transform (config.exposure)
  SsimWorkspace ssim_ws;
};

// A trainer starting from `initial` (its SH storage is widened to config.sh_degree).
Trainer make_trainer(SplatScene initial, const std::vector<TrainView>& views, const TrainConfig& config);

struct StepInfo {
  double loss = 0;   // total loss of this step
  double psnr = 0;   // of this step's render against its view
  DensifyReport densify;
  bool densified = false, opacity_reset = false, coarse = false;  // what the schedule did this step
  int sh_degree = 0;
};
// One iteration: view, forward, loss, backward, Adam, density control.
StepInfo train_step(Trainer& trainer, const std::vector<TrainView>& views);

int active_sh_degree(const Trainer& trainer);

// How far the run is, in [0, 1]: iterations done / iterations, or (timed) elapsed / budget (or
// iterations done / max_iterations when that is further).
double run_fraction(const Trainer& trainer);
bool is_timed(const TrainConfig& config);
// Seconds to the run's end at `iterations_per_second`: the iterations left at that rate, or (timed)
// the budget left, or the iterations left to max_iterations when they end sooner.
double seconds_left(const Trainer& trainer, double iterations_per_second);
// Whether the run has reached its end (its iterations, or its time budget or max_iterations).
bool run_finished(const Trainer& trainer);

// The scene to save: quaternions normalised, SH at the active degree's storage.
SplatScene exported_scene(const Trainer& trainer);

struct TrainLoopOptions {
  int progress_every = 100;                  // iterations between progress lines; 0 = none
  const std::atomic<bool>* stop = nullptr;   // set (e.g. by SIGINT) to end after the current step
  int checkpoint_every = 0;                  // 0 = never
  std::filesystem::path checkpoint_path;
  // Called after every iteration (for benchmarks); may be empty.
  std::function<void(const Trainer&, const StepInfo&)> after_step;
};
// Runs until config.iterations (or the time budget) or stop; writes progress lines with
// cine::log::info, with the time left.
Status train(Trainer& trainer, const std::vector<TrainView>& views, const TrainLoopOptions& options);

}  // namespace cine::recon
