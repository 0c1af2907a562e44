#pragma once
// The live loop preview's worker: a submitted project is simulated on a worker thread (cancelling
// the run in flight) through the core's cinemagraph pipeline (cine/project/cinemagraph.h). Only a
// change of masses, clusters, graph, anchors or posing rebuilds the model; anything else updates
// the last built one (cine/project/model_update.h) and re-simulates; a painted field is fitted
// again only when its arrows or fit settings changed, on this worker, and a new submit cancels the
// fit in flight as it does a simulation (status().fitting says one runs). The editor keeps playing the
// last good loop until take_ready() hands it a new one; a diverging run leaves the core's message
// in status().error and no new loop. A periodic loop comes twice: a draft half a cycle in (its
// first frames, before the warm-up cycles), then the finished loop, the CLI's bit for bit.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "cine/project/cinemagraph.h"

namespace cine::ui {

struct PreviewLoop {
  std::shared_ptr<const Cinemagraph> cinemagraph;  // model, playback scene and loop
  uint64_t change = 0;      // the EditorState::change_count it was computed for
  double latency_s = 0;     // submit -> ready, seconds
  bool rebuilt = false;     // the model was rebuilt (not only updated)
  // A first look at a periodic loop (cine/physics/loop.h, LoopDraft): shown until the finished
  // loop of the same change follows it. Export and the script's wait-preview wait for the latter.
  bool draft = false;
};

struct PreviewStatus {
  bool busy = false;        // a run is in flight or queued
  bool fitting = false;     // the run in flight is fitting a painted field (its arrows changed)
  int done = 0, total = 0;  // frames simulated of the run in flight
  std::string error;        // the last run's failure (empty after a success)
  uint64_t error_change = 0;
  // The estimated RMS position error of the last loop's model, fraction of the motion
  // (cine/physics/model_estimate.h; computed after the loop is out); < 0: not yet.
  double estimated_error = -1;
};

class LoopPreview {
 public:
  LoopPreview();
  ~LoopPreview();  // cancels and joins
  LoopPreview(const LoopPreview&) = delete;
  LoopPreview& operator=(const LoopPreview&) = delete;

  void submit(std::shared_ptr<const SplatScene> scene, const Project& project,
              const std::filesystem::path& project_path, uint64_t change);
  std::optional<PreviewLoop> take_ready();
  PreviewStatus status() const;

 private:
  struct Request {
    std::shared_ptr<const SplatScene> scene;
    Project project;
    std::filesystem::path project_path;
    uint64_t change = 0;
    std::chrono::steady_clock::time_point submitted;
  };
  void run();
  void compute(const Request& r);
  void estimate(const Cinemagraph& c);

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<Request> pending_;
  std::optional<PreviewLoop> ready_;
  PreviewStatus status_;
  std::atomic<bool> cancel_{false}, quit_{false};
  std::atomic<int> done_{0}, total_{0};
  // Worker-only: the last model built and the scene it was built on.
  std::shared_ptr<const Cinemagraph> base_;
  std::shared_ptr<const SplatScene> base_scene_;
  // Worker-only: the physics setup the last estimate was made for, and the estimate.
  std::string estimate_key_;
  double estimate_ = -1;
  std::thread worker_;
};

}  // namespace cine::ui
