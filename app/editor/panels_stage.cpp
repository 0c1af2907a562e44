#include "cine/ui/export_dialog.h"
#include "editor_session.h"

namespace cine::editor {

void draw_panels(EditorSession& s, Actions& actions) {
  auto take = [&](Actions more) {
    for (auto& a : more) actions.push_back(std::move(a));
  };
  take(ui::main_menu(s.state, s.ui));
  take(ui::shortcuts(s.state, s.ui));
  take(ui::parameter_panel(s.state, s.info));
  take(ui::fields_panel(s.state, s.ui));
  take(ui::timeline_panel(s.state, s.ui, s.info));
  take(ui::dialogs(s.state, s.ui));
  if (s.export_job) s.export_status = s.export_job->status();
  if (s.ui.show_export && s.state.has_document()) {
    if (!s.ui.export_form.filled) s.ui.export_form = ui::export_form(s.state.doc.project);
    take(ui::export_dialog(s.state, s.ui, s.export_status ? &*s.export_status : nullptr));
  }
}

}  // namespace cine::editor
