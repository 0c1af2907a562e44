#include "cine/ui/loop_preview.h"

#include "cine/physics/loop_draft.h"
#include "cine/physics/model_estimate.h"
#include "cine/project/model_update.h"

namespace cine::ui {

LoopPreview::LoopPreview() : worker_([this] { run(); }) {}

LoopPreview::~LoopPreview() {
  {
    std::lock_guard lock(mutex_);
    quit_ = true;
    cancel_ = true;
  }
  wake_.notify_all();
  worker_.join();
}

void LoopPreview::submit(std::shared_ptr<const SplatScene> scene, const Project& project,
                         const std::filesystem::path& project_path, uint64_t change) {
  {
    std::lock_guard lock(mutex_);
    pending_ = Request{std::move(scene), project, project_path, change, std::chrono::steady_clock::now()};
    status_.busy = true;
    cancel_ = true;  // the run in flight (if any) stops at its next frame
    ready_.reset();  // a finished but untaken loop is of an older document: superseded too
  }
  wake_.notify_all();
}

std::optional<PreviewLoop> LoopPreview::take_ready() {
  std::lock_guard lock(mutex_);
  auto out = std::move(ready_);
  ready_.reset();
  return out;
}

PreviewStatus LoopPreview::status() const {
  std::lock_guard lock(mutex_);
  PreviewStatus s = status_;
  s.done = done_;
  s.total = total_;
  return s;
}

void LoopPreview::run() {
  for (;;) {
    Request r;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return quit_ || pending_; });
      if (quit_) return;
      r = std::move(*pending_);
      pending_.reset();
      cancel_ = false;
    }
    compute(r);
    std::lock_guard lock(mutex_);
    if (!pending_) status_.busy = false;
  }
}

void LoopPreview::compute(const Request& r) {
  auto fail_with = [&](const std::string& message) {
    std::lock_guard lock(mutex_);
    if (cancel_) return;  // superseded: its error no longer matters
    status_.error = message;
    status_.error_change = r.change;
  };
  std::shared_ptr<Cinemagraph> c;
  bool rebuilt = false;
  const bool update = base_ && base_scene_ == r.scene && !needs_rebuild(base_->project, r.project);
  {
    std::lock_guard lock(mutex_);
    status_.fitting = needs_fitting(r.project.model.fields, update ? &base_->model.fields : nullptr);
  }
  struct FitDone {  // the fit is over however compute() leaves
    LoopPreview* self;
    ~FitDone() {
      std::lock_guard lock(self->mutex_);
      self->status_.fitting = false;
    }
  } fit_done{this};
  if (update) {
    c = std::make_shared<Cinemagraph>(*base_);
    c->project = r.project;
    c->project_path = r.project_path;
    if (auto st = update_model(*c, &cancel_); !st) return fail_with(st.message());
  } else {
    c = std::make_shared<Cinemagraph>();
    c->project_path = r.project_path;
    c->project = r.project;
    c->scene = *r.scene;
    if (auto st = build_model(*c); !st) return fail_with(st.message());
    rebuilt = true;
  }
  if (cancel_) return;
  {
    std::lock_guard lock(mutex_);
    status_.fitting = false;
  }
  base_ = c, base_scene_ = r.scene;  // a good model, whatever the simulation does
  done_ = 0, total_ = 0;
  const auto progress = [&](int done, int total) { done_ = done, total_ = total; };
  const auto since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  // The draft goes out in c itself (nothing else writes c from then on); the finished loop then
  // goes out in a copy of it, so the UI never reads a Cinemagraph this thread writes.
  const auto sim_start = std::chrono::steady_clock::now();
  bool draft_out = false;
  const LoopDraft draft = [&](LoopTrajectory&& d) {
    c->loop = std::move(d);
    c->secondary_motion = {};  // a draft plays rigid: the offsets follow the finished loop
    c->simulate_s = since(sim_start);
    std::lock_guard lock(mutex_);
    if (cancel_) return;
    ready_ = PreviewLoop{c, r.change, since(r.submitted), rebuilt, true};
    draft_out = true;
  };
  auto loop = simulate_loop(c->model, c->project.loop, progress, &cancel_, draft);
  if (!loop) {
    if (!cancel_) fail_with(c->project_path.filename().string() + ": " + loop.message());  // as cine::simulate
    return;
  }
  if (draft_out) c = std::make_shared<Cinemagraph>(*c), base_ = c;
  c->loop = std::move(*loop);
  // Posing "secondary" simulates its per-Gaussian offsets over the finished loop, as cine::simulate does.
  if (auto st = simulate_posing(*c, &cancel_); !st) {
    if (!cancel_) fail_with(st.message());
    return;
  }
  c->simulate_s = since(sim_start);
  const double latency = since(r.submitted);
  std::unique_lock lock(mutex_);
  if (cancel_) return;
  ready_ = PreviewLoop{c, r.change, latency, rebuilt, false};
  status_.error.clear();
  status_.estimated_error = c->model.sizing.estimated_error;
  if (status_.estimated_error >= 0) return;  // "auto" made it
  lock.unlock();
  estimate(*c);
}

void LoopPreview::estimate(const Cinemagraph& c) {
  // Once per physics setup (what the estimate reads), after the loop is out: it never delays the preview.
  const nlohmann::json j = project_to_json(c.project);
  std::string key;
  for (const char* part : {"physics", "clustering", "graph", "fields", "anchors", "anchor_mask"})
    key += j.contains(part) ? j.at(part).dump() : "-";
  if (key != estimate_key_) {
    estimate_ = -1;
    if (auto pilot = make_model_pilot(c.scene, c.project.model))
      if (auto e = estimate_error(*pilot, c.project.model, c.model.params.steps_per_frame)) estimate_ = e->total();
    estimate_key_ = key;
  }
  std::lock_guard lock(mutex_);
  status_.estimated_error = estimate_;
}

}  // namespace cine::ui
