#include "cine/recon/training_job.h"

#include <chrono>
#include <cstdio>

#include "cine/io/ply.h"
#include "cine/recon/evaluate.h"

namespace cine::recon {

const char* stage_name(TrainingProgress::Stage s) {
  switch (s) {
    case TrainingProgress::Stage::loading: return "loading";
    case TrainingProgress::Stage::training: return "training";
    case TrainingProgress::Stage::saving: return "saving";
    case TrainingProgress::Stage::done: return "done";
    case TrainingProgress::Stage::cancelled: return "cancelled";
    case TrainingProgress::Stage::failed: return "failed";
  }
  return "?";
}

TrainingJob::TrainingJob(ReconstructOptions options, std::filesystem::path out_ply, int snapshot_every)
    : out_(std::move(out_ply)), thread_([this, o = std::move(options), snapshot_every]() mutable { run(std::move(o), snapshot_every); }) {}

TrainingJob::~TrainingJob() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

TrainingProgress TrainingJob::progress() const {
  std::lock_guard lock(mutex_);
  return progress_;
}

std::optional<SplatScene> TrainingJob::take_snapshot() {
  std::lock_guard lock(mutex_);
  std::optional<SplatScene> s = std::move(snapshot_);
  snapshot_.reset();
  return s;
}

void TrainingJob::publish(const TrainingProgress& p, std::optional<SplatScene> scene) {
  std::lock_guard lock(mutex_);
  progress_ = p;
  if (scene) snapshot_ = std::move(scene);
}

void TrainingJob::run(ReconstructOptions options, int snapshot_every) {
  using Stage = TrainingProgress::Stage;
  TrainingProgress p;
  p.iterations = is_timed(options.config) ? 0 : options.config.iterations;
  p.time_budget_seconds = options.config.time_budget_seconds;
  publish(p);
  auto prepared = prepare_reconstruction(options);
  if (!prepared) {
    p.stage = Stage::failed, p.message = prepared.message();
    return publish(p);
  }
  Trainer& t = prepared->trainer;
  p.stage = Stage::training, p.message = prepared->summary, p.gaussians = t.params.size();
  p.background = t.config.background;
  publish(p);
  const auto start = std::chrono::steady_clock::now();
  TrainLoopOptions lo;
  lo.progress_every = 0;
  lo.stop = &stop_;
  lo.after_step = [&](const Trainer& tr, const StepInfo& info) {
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    p.iteration = tr.iteration, p.gaussians = tr.params.size(), p.psnr = info.psnr;
    p.iterations_per_second = tr.iteration / std::max(secs, 1e-9);
    p.fraction = run_fraction(tr);
    p.eta_seconds = seconds_left(tr, p.iterations_per_second);
    p.remaining_seconds = p.eta_seconds;
    // The last iteration's scene is published once, below, as the saved result.
    const bool snapshot = snapshot_every > 0 && tr.iteration % snapshot_every == 0 && !run_finished(tr);
    publish(p, snapshot ? std::optional<SplatScene>(exported_scene(tr)) : std::nullopt);
  };
  const Status trained = train(t, prepared->train, lo);
  p.fraction = run_fraction(t);
  if (run_finished(t)) p.remaining_seconds = p.eta_seconds = 0;
  p.stage = Stage::saving;
  publish(p);
  SplatScene result = exported_scene(t);
  const Status saved = write_splat_ply(out_, result);
  if (!trained || !saved) {
    p.stage = Stage::failed;
    p.message = !trained ? trained.message() + (saved ? " (the scene so far is saved in " + out_.string() + ")" : "") : saved.message();
    return publish(p, std::move(result));
  }
  if (stop_) {
    p.stage = Stage::cancelled, p.message = "cancelled at iteration " + std::to_string(t.iteration) + "; saved " + out_.string();
    return publish(p, std::move(result));
  }
  if (!prepared->test.empty()) p.held_out_psnr = evaluate(result, prepared->test, t.config.background).mean_psnr;
  char line[512], score[64] = "";
  if (p.held_out_psnr >= 0) std::snprintf(score, sizeof score, ", held-out PSNR %.2f dB", p.held_out_psnr);
  std::snprintf(line, sizeof line, "saved %s: %zu Gaussians after %d iterations%s", out_.string().c_str(), result.size(),
                t.iteration, score);
  p.stage = Stage::done, p.message = line;
  publish(p, std::move(result));
}

}  // namespace cine::recon
