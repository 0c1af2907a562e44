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
  // Tool settings: the user's file, or --settings; a script without --settings keeps the defaults
  // (reproducible, and the user's file stays as it was).
  s.settings_path = !args.settings.empty() ? std::filesystem::path(args.settings)
                    : s.script                ? std::filesystem::path()
                                              : ui::editor_settings_path();
  if (!s.settings_path.empty()) {
    if (auto read = ui::read_editor_settings(s.settings_path)) s.settings_saved = *read;
    else s.state.message = {read.message() + " (using the default tool settings)", true};
  }
  s.ui.brush.radius = s.settings_saved.brush_radius, s.ui.arrows.spacing = s.settings_saved.arrow_spacing;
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
  s.ui.dataset_form.random_background = args.random_background;
  if (args.background == "mean") s.ui.dataset_form.background = ui::TrainingBackground::mean;
  else if (!args.background.empty() &&
           cine::args::override_colour("--background", args.background, s.ui.dataset_form.colour))
    s.ui.dataset_form.background = ui::TrainingBackground::colour;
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
  // Tool settings, once no drag is changing them (a slider writes once, at release).
  const ui::EditorSettings now_settings{s.ui.brush.radius, s.ui.arrows.spacing};
  if (!s.settings_path.empty() && now_settings != s.settings_saved && !ImGui::IsAnyMouseDown()) {
    if (auto st = ui::write_editor_settings(s.settings_path, now_settings); !st) s.state.message = {st.message(), true};
    s.settings_saved = now_settings;
  }
}

}  // namespace cine::editor
