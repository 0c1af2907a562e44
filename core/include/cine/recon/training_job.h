#pragma once
// A reconstruction on a worker thread, for the editor's Open-dataset action: the UI thread polls
// progress and takes the newest scene snapshot (so the viewer shows the scene forming); cancel
// stops after the current iteration. However the run ends (finished, cancelled, failed after
// training started), the scene so far is written to the output PLY: nothing trained is lost.
#include <atomic>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "cine/recon/reconstruction.h"
#include "cine/scene.h"

namespace cine::recon {

struct TrainingProgress {
  enum class Stage { loading, training, saving, done, cancelled, failed };
  Stage stage = Stage::loading;
  int iteration = 0, iterations = 0;
  size_t gaussians = 0;
  double psnr = 0;                 // of the last training view
  double iterations_per_second = 0, eta_seconds = 0;
  double fraction = 0;             // of the run done, in [0, 1] (iterations, or the clock of a timed run)
  double time_budget_seconds = 0;  // > 0 for a timed run (config.time_budget_seconds)
  double remaining_seconds = -1;   // the time left: the budget's, or estimated from the speed; -1 = not yet known
  double held_out_psnr = -1;       // after training, when views were held out
  Vec3f background = Vec3f::Ones();  // what the images were composited on (known once training starts)
  std::string message;             // the dataset summary, then the outcome or the error
  bool finished() const { return stage == Stage::done || stage == Stage::cancelled || stage == Stage::failed; }
};
const char* stage_name(TrainingProgress::Stage stage);

class TrainingJob {
 public:
  // Starts at once; snapshot_every: iterations between published scenes.
  TrainingJob(ReconstructOptions options, std::filesystem::path out_ply, int snapshot_every = 50);
  ~TrainingJob();  // cancels and waits
  TrainingJob(const TrainingJob&) = delete;
  TrainingJob& operator=(const TrainingJob&) = delete;

  TrainingProgress progress() const;
  // The newest published scene, once: empty when nothing new was published since the last call.
  std::optional<SplatScene> take_snapshot();
  void cancel() { stop_ = true; }
  const std::filesystem::path& output() const { return out_; }

 private:
  void run(ReconstructOptions options, int snapshot_every);
  // Progress, and a new scene for take_snapshot when one is given.
  void publish(const TrainingProgress& p, std::optional<SplatScene> scene = std::nullopt);

  std::filesystem::path out_;
  std::atomic<bool> stop_{false};
  mutable std::mutex mutex_;
  TrainingProgress progress_;
  std::optional<SplatScene> snapshot_;
  std::thread thread_;  // last: started after everything it uses exists
};

}  // namespace cine::recon
