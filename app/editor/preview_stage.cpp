#include <GLFW/glfw3.h>

#include <algorithm>
#include <cmath>

#include "editor_session.h"

namespace cine::editor {

void follow_preview(EditorSession& s, const ImGuiIO& io) {
  // The preview's newest loop replaces the playing one at the same frame.
  // A draft (the first frames of a periodic loop) plays until its finished loop comes; if the run
  // diverges after the draft, the last finished loop comes back.
  auto take = [&](ui::PreviewLoop loop) {
    s.playing = std::move(loop);
    if (!s.playing->draft) s.settled = s.playing;
    s.posed = s.playing->cinemagraph->playback;
    s.first_frame_pending = true;
    ++s.loop_id;
  };
  if (auto ready = s.preview->take_ready()) take(std::move(*ready));
  s.preview_status = s.preview->status();
  if (s.playing && s.playing->draft && !s.preview_status.error.empty() &&
      s.preview_status.error_change == s.playing->change) {
    if (s.settled && s.settled->cinemagraph->scene.size() == s.playing->cinemagraph->scene.size()) take(*s.settled);
    else s.playing.reset(), s.settled.reset(), ++s.loop_id;
  }
  ui::PreviewInfo& info = s.info;
  info = {};
  info.status = s.preview_status;
  info.has_loop = s.playing.has_value();
  if (s.playing) {
    const Cinemagraph& c = *s.playing->cinemagraph;
    info.frames = c.loop.frames, info.fps = c.loop.fps;
    info.clusters = c.model.cluster_count(), info.gaussians = c.scene.size();
    info.latency_s = s.playing->latency_s;
    info.draft = s.playing->draft;
    info.simulate_s = c.simulate_s;
    info.steps_per_frame = c.model.params.steps_per_frame;
    info.auto_sized = c.model.sizing.automatic;
    info.tolerance = c.model.sizing.tolerance;
    info.estimated_error = s.preview_status.estimated_error;
  }
  info.render_ms = s.frame_view->last_render_ms();
  info.ui_fps = io.Framerate;

  // Playback: the frame follows the clock at the loop's rate.
  ui::UiState& ui = s.ui;
  if (info.frames > 0) {
    if (ui.play_time < 0) ui.play_time = ui.frame / info.fps;
    if (ui.playing) ui.play_time += io.DeltaTime;
    const double period = info.frames / info.fps;
    ui.play_time = std::fmod(ui.play_time, period);
    ui.frame = std::clamp(int(ui.play_time * info.fps), 0, info.frames - 1);
  }
  if (s.playing && ui.playing) s.stats.play_s += io.DeltaTime;
  if (s.playing && ui.playing && s.preview_status.busy) s.stats.busy_s += io.DeltaTime, ++s.stats.busy_ui_frames;
}

void submit_changes(EditorSession& s) {
  // A changed document goes to the preview; an opened one resets playback.
  ui::EditorState& state = s.state;
  if (state.has_document() && state.change_count != s.submitted) {
    if (s.playing && s.playing->cinemagraph->scene.size() != state.scene->size()) s.playing.reset(), s.settled.reset();
    s.preview->submit(state.scene, state.doc.project, state.path.empty() ? state.scene_path : state.path,
                      state.change_count);
    s.submitted = state.change_count;
    s.submit_time[s.submitted] = Clock::now();
  }
  if (const std::string t = ui::window_title(state); t != s.title)
    glfwSetWindowTitle(glfwGetCurrentContext(), t.c_str()), s.title = t;
}

}  // namespace cine::editor
