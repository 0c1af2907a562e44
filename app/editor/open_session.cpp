#include "editor_session.h"
#include "cine/app/arg_parse.h"

namespace cine::editor {

std::optional<std::string> open_session(EditorSession& s) {
  const EditorArgs& args = s.args;
  s.state.recent_list = ui::recent_files_path();
  s.state.view.viewport_w = args.width - 680, s.state.view.viewport_h = args.height - 140;
  if (!args.script.empty()) {
    auto commands = ui::read_script(args.script);
    if (!commands) return commands.message();
    s.script = std::make_unique<ui::ScriptDriver>(std::move(*commands));
    s.state.recent_list.clear();  // scripted sessions leave the user's recent files alone
  }
  if (!args.document.empty()) {
    ui::open_path(args.document).apply(s.state);
    if (!s.state.has_document()) return s.state.message.text;
    if (!args.up.empty()) {
      auto up = args::parse_direction("--up", args.up);
      if (!up) return up.message();
      ui::frame_scene(s.state, up->normalized());
    }
  }
  if (!args.no_recover && !s.script && args.screenshot.empty()) s.ui.recovery = ui::recovery_file(s.state.path);
  s.ui.recent = ui::read_recent(s.state.recent_list);
  s.autosaved_change = s.state.change_count;

  s.ui.dataset_form.downscale = args.downscale, s.ui.dataset_form.iterations = args.iterations;
  s.ui.dataset_form.time_minutes = args.time_s / 60;
  if (!args.dataset.empty()) {
    s.ui.dataset_form.dataset = args.dataset, s.ui.show_open_dataset = true;
    start_dataset_job(s);
    if (!s.dataset_error.empty()) return s.dataset_error;
  }
  return std::nullopt;
}

void autosave_if_due(EditorSession& s) {
  const auto now = Clock::now();
  if (s.state.dirty() && s.state.change_count != s.autosaved_change && now - s.last_autosave > std::chrono::seconds(60)) {
    if (auto st = ui::write_autosave(s.state); !st) s.state.message = {st.message(), true};
    s.last_autosave = now, s.autosaved_change = s.state.change_count;
  }
}

}  // namespace cine::editor
