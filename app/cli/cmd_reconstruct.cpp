// cinesplat-cli reconstruct DATASET --out scene.ply: trains a 3DGS scene on the CPU (for --iterations,
// or fitted to a --time budget), holding out every N-th view for evaluation; Ctrl-C stops after the
// current iteration and still saves the PLY.
#include <nlohmann/json.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <tuple>
#include <sstream>

#include "cine/log.h"
#include "cine/io/splat_io.h"
#include "cine/recon/checkpoint.h"
#include "cine/recon/evaluate.h"
#include "cine/recon/reconstruction.h"
#include "cine/app/arg_parse.h"
#include "command.h"
#include "interrupt.h"

namespace {

struct Options {
  std::string dataset, out, loss = "l2", background, resume, checkpoint, eval_json, time, masks = "ignore",
      alpha = "background";
  bool skip_missing = false, random_background = false, exposure = false, iterations_given = false;
  int iterations = 7000, downscale = 1, holdout = 8, checkpoint_every = 0, sh_degree = 3, progress_every = 100;
  float shape_lambda = 0.f, densify_threshold = 0.f, ssim_weight = 0.2f;  // 0 = the trainer's default for the loss
  float prune_opacity = cine::recon::DensifyConfig{}.min_opacity, opacity_reset = cine::recon::TrainConfig{}.opacity_reset_value;
  size_t init_points = 0, max_gaussians = 1000000;  // init_points 0 = by image size
  uint64_t seed = 1;
};

void run(const Options& o) {
  namespace r = cine::recon;
  const auto command_start = std::chrono::steady_clock::now();
  r::ReconstructOptions ro;
  ro.dataset = o.dataset;
  ro.dataset_options.downscale = o.downscale;
  ro.mean_background = o.background == "mean";
  if (!ro.mean_background)
    if (auto st = cine::args::override_colour("--background", o.background, ro.dataset_options.background); !st)
      return cine::cli::report_error(st.message());
  if (o.loss != "l2" && o.loss != "l1ssim") return cine::cli::report_error("--loss: expected l2 or l1ssim, found '" + o.loss + "'");
  for (auto [option, text, use] : {std::tuple{"--masks", &o.masks, &ro.dataset_options.masks},
                                   std::tuple{"--alpha", &o.alpha, &ro.dataset_options.alpha}}) {
    if (*text != "ignore" && *text != "background")
      return cine::cli::report_error(std::string(option) + ": expected ignore or background, found '" + *text + "'");
    *use = *text == "ignore" ? cine::MaskUse::ignore : cine::MaskUse::background;
  }
  ro.dataset_options.skip_missing_images = o.skip_missing;
  if (o.opacity_reset <= o.prune_opacity) {
    char why[160];
    std::snprintf(why, sizeof why, "--opacity-reset %g must exceed --prune-opacity %g: a reset would leave every Gaussian to be pruned",
                  double(o.opacity_reset), double(o.prune_opacity));
    return cine::cli::report_error(why);
  }
  if (!o.time.empty()) {
    auto budget = cine::args::parse_duration("--time", o.time);
    if (!budget) return cine::cli::report_error(budget.message());
    if (!o.resume.empty())
      return cine::cli::report_error("--time and --resume cannot be combined: a timed run's schedule follows its own clock");
    ro.config.time_budget_seconds = *budget;
    if (o.iterations_given) ro.config.max_iterations = o.iterations;  // whichever end comes first
  }
  ro.holdout = o.holdout;
  ro.init_points = o.init_points;
  r::TrainConfig& c = ro.config;
  c.iterations = o.iterations;
  c.loss = o.loss == "l2" ? r::PhotoLoss::l2 : r::PhotoLoss::l1_ssim;
  c.shape_lambda = o.shape_lambda;
  c.random_background = o.random_background;
  c.exposure = o.exposure;
  c.ssim_weight = o.ssim_weight;
  c.sh_degree = o.sh_degree;
  c.seed = o.seed;
  c.densify.max_gaussians = o.max_gaussians;
  c.densify_grad_threshold = o.densify_threshold;
  c.densify.min_opacity = o.prune_opacity;
  c.opacity_reset_value = o.opacity_reset;
  auto prepared = r::prepare_reconstruction(ro);
  if (!prepared) return cine::cli::report_error(prepared.message());
  cine::log::info(prepared->summary);
  r::Trainer& t = prepared->trainer;
  char msg[256];
  if (r::is_timed(t.config)) {
    // --time is the whole command's: what loading took, and a reserve for saving the PLY and scoring
    // the held-out views, come off the training loop's budget.
    const double budget = t.config.time_budget_seconds;
    const double spent = std::chrono::duration<double>(std::chrono::steady_clock::now() - command_start).count();
    const double reserve = std::max(2.0, 0.01 * budget);
    t.config.time_budget_seconds = std::max(1.0, budget - spent - reserve);
    std::snprintf(msg, sizeof msg, "time budget %.0f s: %.1f s loading, %.1f s kept for saving and evaluating, %.1f s training",
                  budget, spent, reserve, t.config.time_budget_seconds);
    cine::log::info(msg);
  }
  const auto& train_views = prepared->train;
  const auto& test_views = prepared->test;
  if (!o.resume.empty()) {
    if (auto s = r::load_checkpoint(o.resume, t); !s) return cine::cli::report_error(s.message());
    std::snprintf(msg, sizeof msg, "resumed %s at iteration %d", o.resume.c_str(), t.iteration);
    cine::log::info(msg);
  }

  r::TrainLoopOptions lo;
  lo.progress_every = o.progress_every;
  lo.checkpoint_every = o.checkpoint_every;
  lo.checkpoint_path = o.checkpoint.empty() ? o.out + ".ckpt" : o.checkpoint;
  cine::Status trained = cine::ok_status();
  bool interrupted = false;
  int interrupted_exit = 0;
  {
    const cine::cli::SigintScope sigint;
    lo.stop = sigint.flag();
    trained = r::train(t, train_views, lo);
    interrupted = sigint.interrupted();
    interrupted_exit = sigint.exit_code();
  }
  // Whatever happened, save what we have: a usable PLY (and a checkpoint when interrupted).
  if (auto s = cine::write_splat_file(o.out, r::exported_scene(t)); !s) return cine::cli::report_error(s.message());
  if (interrupted) {
    if (auto s = r::save_checkpoint(lo.checkpoint_path, t); !s) return cine::cli::report_error(s.message());
    std::snprintf(msg, sizeof msg, "interrupted at iteration %d: saved %s and checkpoint %s (continue with --resume)",
                  t.iteration, o.out.c_str(), lo.checkpoint_path.string().c_str());
    cine::log::info(msg);
    return cine::cli::set_exit_code(interrupted_exit);  // 130 / 143, as a shell reports the signal; no evaluation of a partial run
  }
  if (!trained) return cine::cli::report_error(trained.message());
  if (!test_views.empty()) {
    const r::Evaluation e = r::evaluate(r::exported_scene(t), test_views, t.config.background);
    std::printf("held-out views: %zu  PSNR %.3f dB  SSIM %.4f  (%zu Gaussians, %d iterations)\n", e.views.size(),
                e.mean_psnr, e.mean_ssim, t.params.size(), t.iteration);
    const std::string path = o.eval_json.empty() ? o.out + ".eval.json" : o.eval_json;
    std::ostringstream extra;
    extra << "\"dataset\": " << nlohmann::json(o.dataset).dump() << ", \"iterations\": " << t.iteration
          << ", \"gaussians\": " << t.params.size() << ", \"holdout\": " << o.holdout << ", \"downscale\": " << o.downscale;
    if (auto s = r::write_evaluation_json(path, e, extra.str()); !s) return cine::cli::report_error(s.message());
  }
}

const bool reconstruct_registered = cine::cli::register_command([](CLI::App& app) {
  auto* cmd = app.add_subcommand("reconstruct", "Train a 3DGS scene from posed images (NeRF-synthetic or COLMAP) on the CPU");
  auto o = std::make_shared<Options>();
  cmd->add_option("dataset", o->dataset, "Dataset folder or transforms*.json")->required();
  cmd->add_option("--out", o->out, "Output splat file (.ply; .spz or .splat by extension)")->required();
  auto* iterations = cmd->add_option("--iterations", o->iterations, "Training iterations")->check(CLI::PositiveNumber);
  cmd->add_option("--time", o->time,
                  "Wall-clock budget (90s, 10m, 1.5h): the schedule is fitted to it and the run ends on time "
                  "(with --iterations: at whichever end comes first)");
  cmd->add_flag("--skip-missing", o->skip_missing, "Train without listed images that are missing (default: an error listing them)");
  cmd->add_option("--masks", o->masks, "Pixels a mask (masks/ folder) masks out: ignore (no loss, default) or background (trained to it)");
  cmd->add_option("--alpha", o->alpha, "Transparent pixels of RGBA images: background (composited, default) or ignore (no loss)");
  cmd->add_option("--downscale", o->downscale, "Integer image downscale factor")->check(CLI::PositiveNumber);
  cmd->add_option("--holdout", o->holdout, "Hold out every N-th view for evaluation (0 = none)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--background", o->background,
                  "Background colour r,g,b, or mean: the training photos' mean colour (opaque captures) (default: the dataset's)");
  cmd->add_flag("--random-background", o->random_background,
               "Train each step on a random background colour (opaque photos only: forces opaque scenery)");
  cmd->add_option("--loss", o->loss, "Photometric loss: l2 (paper) or l1ssim (3DGS)");
  cmd->add_option("--ssim-weight", o->ssim_weight, "Weight λ of D-SSIM in l1ssim's (1-λ)·L1 + λ·D-SSIM (default 0.2, as 3DGS)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_flag("--exposure", o->exposure,
               "Learn an affine colour (exposure / white balance) per training photo; held-out views and the PLY render the scene alone");
  cmd->add_option("--shape-lambda", o->shape_lambda, "Weight of the eccentricity penalty (paper eq. 4)");
  cmd->add_option("--resume", o->resume, "Resume from a checkpoint");
  cmd->add_option("--checkpoint-every", o->checkpoint_every, "Write a checkpoint every N iterations (0 = never)");
  cmd->add_option("--checkpoint", o->checkpoint, "Checkpoint path (default OUT.ckpt)");
  cmd->add_option("--eval-json", o->eval_json, "Held-out evaluation JSON (default OUT.eval.json)");
  cmd->add_option("--init-points", o->init_points, "Random initial points when the dataset has no sparse points (default: 10k up to 200 px wide, 20k up to 400, else 50k)");
  cmd->add_option("--densify-threshold", o->densify_threshold,
                  "Mean view-space gradient above which a Gaussian is cloned or split (default: 2e-5 for l2, 2e-4 for l1ssim)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--max-gaussians", o->max_gaussians, "Cap on the number of Gaussians");
  cmd->add_option("--prune-opacity", o->prune_opacity,
                  "Densification prunes Gaussians below this opacity (default 0.005, as 3DGS; nerfstudio's splatfacto: 0.1)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--opacity-reset", o->opacity_reset,
                  "Opacity resets cap every opacity at this (default 0.01, as 3DGS; splatfacto: 0.2)")
      ->check(CLI::PositiveNumber)
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--sh-degree", o->sh_degree, "Final SH degree 0..3")->check(CLI::Range(0, 3));
  cmd->add_option("--seed", o->seed, "Random seed (initialisation, view order, splits)");
  cmd->add_option("--progress-every", o->progress_every, "Iterations between progress lines (0 = none)");
  cmd->callback([o, iterations] {
    o->iterations_given = iterations->count() > 0;
    run(*o);
  });
});

}  // namespace
