// A polite stop for the editor (editor_session.h: install_stop_signals, stop_if_signalled): the
// handler only records the signal; the main loop acts on it between frames, where the export job
// can be cancelled and the document autosaved.
#include <csignal>
#include <cstdio>

#include "editor_session.h"

namespace cine::editor {
namespace {
volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void record_stop_signal(int sig) { g_stop_signal = sig; }
}  // namespace

void install_stop_signals() {
  std::signal(SIGINT, record_stop_signal);
  std::signal(SIGTERM, record_stop_signal);
}

std::optional<int> stop_if_signalled(EditorSession& s) {
  const int sig = g_stop_signal;
  if (sig == 0) return std::nullopt;
  std::string what = "cinesplat: stopped by signal " + std::to_string(sig);
  if (s.export_job && !s.export_job->status().finished) {
    s.export_job.reset();  // cancels and waits: the temporary is removed, the old file kept
    what += "; the export was cancelled";
  }
  if (s.state.dirty()) {
    if (auto st = ui::write_autosave(s.state); st) {
      s.keep_autosave = true;
      what += "; unsaved changes kept in " + ui::autosave_path(s.state).string();
    } else {
      what += "; unsaved changes could not be kept: " + st.message();
    }
  }
  std::fprintf(stderr, "%s\n", what.c_str());
  return 128 + sig;
}

}  // namespace cine::editor
