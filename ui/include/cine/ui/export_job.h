#pragma once
// The editor's export: cine::gpu::export_loop on a worker thread, over the loop the viewport
// plays (shared, immutable), with progress and cancel, so the editor stays usable meanwhile. The
// worker renders with the CPU rasterizer: a GL context is current on the UI thread only, and on a
// software GL driver the CPU path is the faster one anyway (cine/gpu/frame_renderer.h).
#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "cine/gpu/export_loop.h"

namespace cine::ui {

struct ExportStatus {
  bool finished = false, ok = false;
  int frame = 0, total = 0;   // frames written / to write
  double eta_s = -1;
  std::string message;        // the outcome: the report, the error, or "cancelled"
};

class ExportJob {
 public:
  // Starts at once. request.on_progress and request.cancel are the job's own.
  ExportJob(std::shared_ptr<const Cinemagraph> loop, gpu::ExportRequest request);
  ~ExportJob();  // cancels and waits (a cancelled export leaves no file)
  ExportJob(const ExportJob&) = delete;
  ExportJob& operator=(const ExportJob&) = delete;

  ExportStatus status() const;
  void cancel() { cancel_ = true; }

 private:
  std::shared_ptr<const Cinemagraph> loop_;
  std::atomic<bool> cancel_{false};
  mutable std::mutex mutex_;
  ExportStatus status_;
  std::thread thread_;  // last: started after everything it uses exists
};

}  // namespace cine::ui
