#include <glad/gl.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include "cine/image.h"
#include "editor_session.h"

namespace cine::editor {
namespace {

Status save_back_buffer(const std::string& path, int w, int h) {
  std::vector<uint8_t> rgb(size_t(w) * h * 3);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, rgb.data());
  Image img(w, h, 3);
  for (int y = 0; y < h; ++y)  // GL rows are bottom-up
    for (int x = 0; x < w * 3; ++x) img.pixels[size_t(y) * w * 3 + x] = rgb[size_t(h - 1 - y) * w * 3 + x] / 255.f;
  return write_png(path, img);
}

}  // namespace

void run_script(EditorSession& s, Actions& actions) {
  if (!s.script) return;
  ui::ScriptDriver::Frame f;
  // (a draft is not the loop of the document: its finished loop follows it)
  const bool has_loop = s.playing && s.playing->change == s.submitted && !s.playing->draft;
  f.preview_settled = !s.preview_status.busy && s.submitted == s.state.change_count &&
                      (has_loop || s.preview_status.error_change == s.submitted || !s.state.has_document()) &&
                      !s.job_running() && (!s.job || s.job_opened);
  f.view = &s.view;
  f.hidden_fields = s.ui.hidden_fields;
  f.export_status = s.export_status ? &*s.export_status : nullptr;
  for (auto& a : s.script->step(s.state, s.ui, f)) actions.push_back(std::move(a));
}

std::optional<int> finish_frame(EditorSession& s, int window_w, int window_h) {
  ++s.frame_count;
  glFinish();
  if (s.script) {
    if (auto shot = s.script->pending_screenshot()) {
      if (auto st = save_back_buffer(shot->string(), window_w, window_h); !st) return error_exit(st.message());
      std::printf("cinesplat: %s: %dx%d\n", shot->string().c_str(), window_w, window_h);
      s.script->screenshot_taken();
    }
    if (!s.script->error().empty()) {
      std::fprintf(stderr, "cinesplat: error: %s\n", s.script->error().c_str());
      return s.script->exit_code();
    }
    if (s.script->finished() && !s.ui.confirm_quit) return 0;
    if (s.preview_status.busy) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  } else if (!s.args.screenshot.empty()) {
    // --screenshot: once the preview has its loop (or its error) and a reconstruction has opened.
    const bool settled = (!s.job || s.job_opened) &&
                         (!s.state.has_document() ||
                          (!s.preview_status.busy && ((s.playing && !s.playing->draft) || !s.preview_status.error.empty())));
    if (!settled) {
      --s.frame_count;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    } else if (s.frame_count >= s.args.frames) {
      if (auto st = save_back_buffer(s.args.screenshot, window_w, window_h); !st) return error_exit(st.message());
      std::printf("cinesplat: %s: %dx%d after %d frames\n", s.args.screenshot.c_str(), window_w, window_h, s.frame_count);
      return 0;
    }
  }
  return std::nullopt;
}

}  // namespace cine::editor
