#include "cine/ui/export_job.h"

#include <cstdio>

#include "cine/escape.h"

namespace cine::ui {

ExportJob::ExportJob(std::shared_ptr<const Cinemagraph> loop, gpu::ExportRequest request) : loop_(std::move(loop)) {
  status_.total = request.frames;
  request.cancel = &cancel_;
  request.on_progress = [this](const gpu::VideoProgress& p) {
    std::lock_guard lock(mutex_);
    status_.frame = p.frame, status_.total = p.total, status_.eta_s = p.eta_s;
  };
  thread_ = std::thread([this, request = std::move(request)] {
    auto report = gpu::export_loop(*loop_, request, gpu::RendererChoice::cpu);
    std::lock_guard lock(mutex_);
    status_.finished = true, status_.ok = report.ok();
    if (report) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "%d frames %dx%d in %.1f s (%s)", report->frames, report->width, report->height,
                    report->seconds, report->renderer.c_str());
      status_.message = escaped("Exported " + report->path.string() + ": " + buf);  // the path may come from the project
    } else {
      status_.message = cancel_ ? "Export cancelled; nothing was written" : escaped(report.message());
    }
  });
}

ExportJob::~ExportJob() {
  cancel_ = true;
  if (thread_.joinable()) thread_.join();
}

ExportStatus ExportJob::status() const {
  std::lock_guard lock(mutex_);
  return status_;
}

}  // namespace cine::ui
