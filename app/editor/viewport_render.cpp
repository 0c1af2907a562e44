#include <cstdio>

#include "cine/project/cinemagraph.h"
#include "editor_session.h"

namespace cine::editor {

bool RenderKey::operator==(const RenderKey& o) const {
  return camera.width == o.camera.width && camera.height == o.camera.height && camera.fx == o.camera.fx &&
         camera.R == o.camera.R && camera.t == o.camera.t && loop == o.loop && scene == o.scene && frame == o.frame &&
         background == o.background && mode == o.mode;
}

namespace {

// The view part of a key (everything but the frame), for the frames the viewport keeps.
uint64_t view_hash(const RenderKey& k) {
  uint64_t h = 1469598103934665603ull;
  auto mix = [&h](const void* p, size_t n) {
    for (size_t i = 0; i < n; ++i) h = (h ^ static_cast<const unsigned char*>(p)[i]) * 1099511628211ull;
  };
  mix(&k.camera.width, sizeof(int)), mix(&k.camera.height, sizeof(int)), mix(&k.camera.fx, sizeof(float));
  mix(k.camera.R.data(), 9 * sizeof(float)), mix(k.camera.t.data(), 3 * sizeof(float));
  mix(&k.loop, sizeof(k.loop)), mix(&k.scene, sizeof(k.scene)), mix(k.background.data(), 3 * sizeof(float));
  mix(&k.mode, sizeof(k.mode));
  return h;
}

// --stats: the time from a change to the first frame of its loop.
void print_first_frame_latency(EditorSession& s) {
  const auto t = s.submit_time.find(s.playing->change);
  if (s.args.stats && t != s.submit_time.end()) {
    const Cinemagraph& c = *s.playing->cinemagraph;
    std::printf("cinesplat: stats: change %llu -> first frame of its %s %.3f s (%s %.3f s, simulate %.3f s, "
                "render %.0f ms)\n",
                (unsigned long long)s.playing->change, s.playing->draft ? "draft" : "loop",
                std::chrono::duration<double>(Clock::now() - t->second).count(),
                s.playing->rebuilt ? "build" : "update", s.playing->rebuilt ? c.build_s : 0.0, c.simulate_s,
                s.frame_view->last_render_ms());
  }
  s.submit_time.erase(s.submit_time.begin(), t);
}

// --stats: the size of each picture, while an edit drags and with the mouse free.
void note_render(EditorSession& s) {
  PlaybackStats& st = s.stats;
  if (s.editing_drag) ++st.drag_renders, st.drag_w = s.frame_view->width(), st.drag_h = s.frame_view->height();
  else if (!s.camera_moving) st.still_w = s.frame_view->width(), st.still_h = s.frame_view->height();
}

// Loop frames of an unchanged view are rendered once, then shown from memory.
void show_loop_frame(EditorSession& s, const RenderKey& key) {
  ui::FrameView& view = *s.frame_view;
  const int frame = s.ui.frame;
  view.use_view(view_hash(key), s.playing->cinemagraph->loop.frames);
  if (view.show_kept(frame)) return;
  const Cinemagraph& c = *s.playing->cinemagraph;
  pose_frame(c, frame, s.posed);
  view.render(s.mode_picture.of(c, s.loop_id, key.mode, s.posed, frame), key.camera, key.background);
  view.keep(frame);
  note_render(s);
  if (s.ui.playing) s.stats.render_ms += view.last_render_ms(), ++s.stats.rendered;
}

}  // namespace

void render_viewport(EditorSession& s) {
  const Camera& camera = s.view.camera;
  if (s.forming) {  // a reconstruction running: its newest scene, on the background it trains on
    RenderKey key{camera, 0, s.forming.get(), -1, s.progress.background, ui::ViewMode::colour};
    if (!(key == s.last_render)) s.frame_view->render(*s.forming, camera, key.background), s.last_render = key;
    return;
  }
  if (!s.state.has_document()) return;
  // Before the first loop there is no model to colour by: the still scene in colour.
  RenderKey key{camera, s.playing ? s.loop_id : 0, s.state.scene.get(), s.playing ? s.ui.frame : -1,
                s.state.doc.project.render.background, s.playing ? s.state.view.mode : ui::ViewMode::colour};
  if (key == s.last_render) return;
  if (s.playing) {
    if (s.ui.playing) ++s.stats.frames, s.stats.busy_frames += s.preview_status.busy ? 1 : 0;
    show_loop_frame(s, key);
  } else {
    s.frame_view->render(*s.state.scene, camera, key.background);
    note_render(s);
  }
  s.last_render = key;
  if (s.playing && s.first_frame_pending) {
    s.first_frame_pending = false;
    print_first_frame_latency(s);
  }
}

void print_playback_stats(const EditorSession& s) {
  const PlaybackStats& st = s.stats;
  if (!s.args.stats) return;
  if (st.drag_renders > 0)
    std::printf("cinesplat: stats: %ld pictures rendered while a slider or handle was held, at %dx%d; with the mouse free "
                "%dx%d\n",
                st.drag_renders, st.drag_w, st.drag_h, st.still_w, st.still_h);
  if (st.frames == 0) return;
  std::printf("cinesplat: stats: playback %.1f fps over %ld frames, %ld of them rendered (%.1f ms each at %dx%d), "
              "the others shown from memory\n",
              st.play_s > 0 ? st.frames / st.play_s : 0.0, st.frames, st.rendered,
              st.rendered ? st.render_ms / st.rendered : 0.0, s.frame_view->width(), s.frame_view->height());
  if (st.busy_s > 0)
    std::printf("cinesplat: stats: while a preview computed (%.1f s in all): playback %.1f fps, UI %.1f fps\n", st.busy_s,
                st.busy_frames / st.busy_s, st.busy_ui_frames / st.busy_s);
}

}  // namespace cine::editor
