#include <filesystem>

#include "editor_session.h"

namespace cine::editor {

void start_dataset_job(EditorSession& s) {
  auto options = ui::reconstruct_options(s.ui.dataset_form);
  if (!options) return void(s.dataset_error = options.message());
  s.dataset_error.clear();
  s.job.reset();  // a previous run's thread ends before the next starts
  s.job = std::make_unique<recon::TrainingJob>(std::move(*options), ui::output_path(s.ui.dataset_form));
  s.forming.reset(), s.forming_framed = false, s.job_opened = false;
}

void follow_dataset_job(EditorSession& s, Actions& actions) {
  s.progress = s.job ? s.job->progress() : recon::TrainingProgress{};
  if (s.ui.show_open_dataset || s.job_running()) {
    bool open = true;
    switch (ui::reconstruct_panel(s.ui.dataset_form, s.job ? &s.progress : nullptr, s.dataset_error, &open)) {
      case ui::ReconstructAction::start: start_dataset_job(s); break;
      case ui::ReconstructAction::cancel: s.job->cancel(); break;
      case ui::ReconstructAction::none: break;
    }
    s.ui.show_open_dataset = open;
  }
  if (s.job) s.progress = s.job->progress();  // a job started above replaces the one read before the panel
  if (s.job_running()) {
    if (auto snapshot = s.job->take_snapshot()) {
      s.forming = std::make_shared<const SplatScene>(std::move(*snapshot));
      if (!s.forming_framed) {  // the first scene is framed, like an opened one
        const auto keep = s.state.scene;
        s.state.scene = s.forming;
        ui::frame_scene(s.state, s.state.has_document() && keep ? s.state.doc.project.camera.up.normalized()
                                                                : Eigen::Vector3f(0, 0, 1));
        s.state.scene = keep;
        s.forming_framed = true;
      }
    }
  } else if (s.job && !s.job_opened) {  // ended: whatever was trained is in the PLY (training_job.h)
    s.job_opened = true, s.forming.reset();
    if (std::filesystem::exists(s.job->output())) {
      actions.push_back(ui::open_path(s.job->output()));
      const Eigen::Vector3f bg = s.progress.background;  // shown on what it was trained on
      actions.push_back(ui::edit("Background of the reconstruction", [bg](Project& p) { p.render.background = bg; }));
    } else {
      s.state.message = {s.progress.message, true};
    }
  }
}

}  // namespace cine::editor
