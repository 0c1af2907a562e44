// Held-out PSNR against wall time for CPU reconstruction of NeRF-synthetic lego (every 8th given view
// held out), or of any dataset (--dataset, e.g. a COLMAP capture). Long: skipped by scripts/bench.sh
// unless asked for by name.
//   bench_long_recon [--json PATH] [--size 200] [--downscale N] [--minutes 10] [--timed 0|1]
//                    [--iterations N] [--eval-every S] [--init-points N] [--loss l2|l1ssim]
//                    [--dataset PATH] [--grad-threshold G] [--coarse-fraction F] [--random-background 0|1]
//                    [--background r,g,b|mean] [--exposure 0|1] [--ssim-weight L] [--sh-degree D]
//                    [--max-gaussians N] [--prune-opacity O] [--opacity-reset O] [--max-iterations N]
// --size picks the downscale 800/size (lego); --downscale gives it directly. --timed 1 runs the
// trainer's time-budget schedule (reconstruct --time) on --minutes instead of an iteration count;
// it also ends at --max-iterations (reconstruct --time with --iterations; default: as reconstruct
// --time, r::default_max_iterations of the training photos; 0 = on the clock only).
// Training time excludes the evaluations (the clock stops while held-out views are scored); the
// JSON also gives the wall time since the program started (loading included) at each point and at
// the end of training, which is what scripts/peer_opensplat_capture.sh compares a peer against.
// Prints the curve and the point reached at 5, 10 and 30 minutes; writes them to JSON.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string>

#include "cine/atomic_file.h"
#include "cine/dataset/dataset.h"
#include "cine/parallel.h"
#include "cine/recon/dataset_views.h"
#include "cine/recon/evaluate.h"
#include "cine/recon/reconstruction.h"
#include "cine/recon/trainer.h"
#include "test_support.h"

int main(int argc, char** argv) {
  namespace r = cine::recon;
  std::string json_path, dataset_path, loss = "l2", background;
  using clock = std::chrono::steady_clock;
  const auto program_start = clock::now();
  const auto wall = [&] { return std::chrono::duration<double>(clock::now() - program_start).count(); };
  int size = 200, iterations = 0, downscale = 0, max_iterations = -1;  // -1 = r::default_max_iterations
  double minutes = 10, eval_every = 30;
  bool timed = false, random_background = false, exposure = false;
  float ssim_weight = 0.2f;
  int sh_degree = 3;
  size_t init_points = 0, max_gaussians = 0;
  float grad_threshold = 0.f, coarse_fraction = -1.f, prune_opacity = -1.f, opacity_reset = -1.f;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--json") json_path = v;
    else if (a == "--size") size = std::atoi(v.c_str());
    else if (a == "--minutes") minutes = std::atof(v.c_str());
    else if (a == "--iterations") iterations = std::atoi(v.c_str());
    else if (a == "--eval-every") eval_every = std::atof(v.c_str());
    else if (a == "--init-points") init_points = size_t(std::atol(v.c_str()));
    else if (a == "--loss") loss = v;
    else if (a == "--dataset") dataset_path = v;
    else if (a == "--grad-threshold") grad_threshold = float(std::atof(v.c_str()));
    else if (a == "--downscale") downscale = std::atoi(v.c_str());
    else if (a == "--timed") timed = v == "1";
    else if (a == "--random-background") random_background = v == "1";
    else if (a == "--exposure") exposure = v == "1";
    else if (a == "--ssim-weight") ssim_weight = float(std::atof(v.c_str()));
    else if (a == "--sh-degree") sh_degree = std::atoi(v.c_str());
    else if (a == "--max-gaussians") max_gaussians = size_t(std::atol(v.c_str()));
    else if (a == "--background") background = v;
    else if (a == "--coarse-fraction") coarse_fraction = float(std::atof(v.c_str()));
    else if (a == "--prune-opacity") prune_opacity = float(std::atof(v.c_str()));
    else if (a == "--opacity-reset") opacity_reset = float(std::atof(v.c_str()));
    else if (a == "--max-iterations") max_iterations = std::atoi(v.c_str());
    else { std::fprintf(stderr, "bench_long_recon: unknown option %s\n", a.c_str()); return 2; }
  }
  if (dataset_path.empty()) dataset_path = cine::test::shared_data("nerf_synthetic/lego").string();
  if (dataset_path.empty()) { std::printf("bench_long_recon: ../shared/data/nerf_synthetic/lego absent, skipped\n"); return 0; }
  cine::DatasetOptions dopt;
  dopt.downscale = downscale > 0 ? downscale : std::max(1, 800 / size);
  auto ds = cine::load_dataset(dataset_path, dopt);
  if (!ds) { std::fprintf(stderr, "%s\n", ds.message().c_str()); return 1; }
  const r::ViewSplit split = r::split_views(ds->views.size(), 8);
  auto train = r::load_views(*ds, split.train);
  auto test = r::load_views(*ds, split.test);
  if (!train || !test) { std::fprintf(stderr, "%s\n", (!train ? train.message() : test.message()).c_str()); return 1; }
  const int w = train->front().camera.width;
  // Iterations sized to the budget unless given: about what 2 unloaded cores do at this size.
  if (iterations <= 0) iterations = int(minutes * 60.0 * (w <= 200 ? 12.0 : 7.0));
  if (init_points == 0) init_points = r::default_init_points(w);
  r::TrainConfig c;
  c.iterations = iterations;
  c.background = ds->background;
  if (background == "mean") {
    c.background = r::mean_colour(*train);
  } else if (!background.empty()) {
    if (std::sscanf(background.c_str(), "%f,%f,%f", &c.background.x(), &c.background.y(), &c.background.z()) != 3) {
      std::fprintf(stderr, "bench_long_recon: --background: expected r,g,b or mean, found '%s'\n", background.c_str());
      return 2;
    }
  }
  c.densify_grad_threshold = grad_threshold;
  c.loss = loss == "l1ssim" ? r::PhotoLoss::l1_ssim : r::PhotoLoss::l2;
  if (coarse_fraction >= 0.f) c.coarse_fraction = coarse_fraction;
  c.random_background = random_background;
  c.exposure = exposure;
  c.ssim_weight = ssim_weight;
  c.sh_degree = sh_degree;
  if (max_gaussians > 0) c.densify.max_gaussians = max_gaussians;
  if (prune_opacity >= 0.f) c.densify.min_opacity = prune_opacity;
  if (opacity_reset >= 0.f) c.opacity_reset_value = opacity_reset;
  if (timed) {
    c.time_budget_seconds = minutes * 60.0;
    c.max_iterations = max_iterations >= 0 ? max_iterations : r::default_max_iterations(train->size());
  }
  r::Trainer t = r::make_trainer(r::initial_scene(*ds, *train, init_points, 1), *train, c);
  std::printf("bench_long_recon: %s %dx%d, %zu train / %zu held-out views, %s, budget %.1f min, %d threads\n",
              dataset_path.c_str(), w, train->front().camera.height, train->size(), test->size(),
              timed ? "timed schedule" : (std::to_string(iterations) + " iterations").c_str(), minutes, cine::thread_count());
  const double load_seconds = wall();
  double train_end_wall = 0;
  double trained_s = 0, next_eval = eval_every;
  auto last = clock::now();
  nlohmann::json curve = nlohmann::json::array();
  auto record = [&](const r::Trainer& tr) {
    // SSIM too: a few small held-out views, and it is the score the peer comparison is lost or won on.
    const r::Evaluation e = r::evaluate(tr.params, *test, c.background, r::active_sh_degree(tr), true);
    curve.push_back({{"seconds", trained_s}, {"wall_seconds", wall()}, {"iteration", tr.iteration}, {"psnr", e.mean_psnr},
                     {"ssim", e.mean_ssim}, {"gaussians", tr.params.size()}});
    std::printf("  t %7.1f s  iteration %6d  held-out PSNR %6.2f dB  SSIM %.4f  gaussians %zu\n", trained_s, tr.iteration,
                e.mean_psnr, e.mean_ssim, tr.params.size());
    std::fflush(stdout);
  };
  std::atomic<bool> stop{false};
  r::TrainLoopOptions o;
  o.progress_every = 0;
  o.stop = &stop;
  o.after_step = [&](const r::Trainer& tr, const r::StepInfo&) {
    const auto now = clock::now();
    trained_s += std::chrono::duration<double>(now - last).count();
    if (trained_s >= next_eval || trained_s >= minutes * 60.0 || r::run_finished(tr)) {
      record(tr);
      while (next_eval <= trained_s) next_eval += eval_every;
      if (trained_s >= minutes * 60.0) stop = true;
    }
    last = clock::now();  // evaluation time is not training time
  };
  if (auto s = r::train(t, *train, o); !s) { std::fprintf(stderr, "%s\n", s.message().c_str()); return 1; }
  train_end_wall = wall();
  // A timed run ends on the trainer's clock (which the evaluations count against), possibly between points.
  if (curve.empty() || curve.back()["iteration"].get<int>() != t.iteration) record(t);
  const r::Evaluation final_eval = r::evaluate(t.params, *test, c.background, r::active_sh_degree(t), true);
  nlohmann::json marks = nlohmann::json::object();
  // The point at m minutes: the last evaluation within m minutes of training; a run that finished
  // its iterations sooner holds its final point from then on.
  const bool finished = r::run_finished(t);
  for (double m : {5.0, 10.0, 30.0}) {
    if (m > minutes + 1e-9) break;  // beyond the budget asked for
    nlohmann::json best = nullptr;
    for (const auto& p : curve)
      if (p["seconds"].get<double>() <= m * 60.0 + 1.0) best = p;
    const bool reached = trained_s + 1.0 >= m * 60.0 || finished;
    marks[std::to_string(int(m)) + "min"] = reached ? best : nlohmann::json(nullptr);
    if (reached && !best.is_null())
      std::printf("at %2.0f min: iteration %d, held-out PSNR %.2f dB%s\n", m, best["iteration"].get<int>(), best["psnr"].get<double>(),
                  trained_s + 1.0 < m * 60.0 ? " (the run finished sooner)" : "");
    else
      std::printf("at %2.0f min: not reached (run was %.1f min)\n", m, trained_s / 60.0);
  }
  std::printf("final: %.1f s, %d iterations (%.2f it/s), held-out PSNR %.2f dB, SSIM %.4f, %zu Gaussians\n", trained_s,
              t.iteration, t.iteration / std::max(trained_s, 1e-9), final_eval.mean_psnr, final_eval.mean_ssim, t.params.size());
  if (!json_path.empty()) {
    nlohmann::json j = {{"benchmark", "long_recon"}, {"dataset", dataset_path}, {"width", w},
                        {"threads", cine::thread_count()}, {"iterations", t.iteration}, {"train_seconds", trained_s},
                        {"iterations_per_second", t.iteration / std::max(trained_s, 1e-9)},
                        {"final_psnr", final_eval.mean_psnr}, {"final_ssim", final_eval.mean_ssim},
                        {"gaussians", t.params.size()}, {"curve", curve}, {"at", marks}, {"timed", timed},
                        {"downscale", dopt.downscale}, {"load_seconds", load_seconds}, {"train_end_wall_seconds", train_end_wall},
                        {"loss", loss}, {"coarse_fraction", c.coarse_fraction}, {"densify_threshold", grad_threshold},
                        {"random_background", random_background}, {"exposure", exposure},
                        {"ssim_weight", ssim_weight}, {"sh_degree", sh_degree},
                        {"max_gaussians", c.densify.max_gaussians}, {"prune_opacity", c.densify.min_opacity},
                        {"opacity_reset", c.opacity_reset_value}, {"max_iterations", c.max_iterations},
                        {"background", {c.background.x(), c.background.y(), c.background.z()}}};
    if (auto s = cine::write_file_atomic(json_path, j.dump(2) + "\n"); !s) { std::fprintf(stderr, "%s\n", s.message().c_str()); return 1; }
  }
  return 0;
}
