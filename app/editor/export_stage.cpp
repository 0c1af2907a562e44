#include <cstdio>

#include "cine/ui/export_dialog.h"
#include "editor_session.h"

namespace cine::editor {

// The export renders the loop the viewport plays, which must be the current document's; on a
// worker with the CPU renderer.
void act_on_export(EditorSession& s) {
  ui::UiState& ui = s.ui;
  if (ui.export_ask == ui::ExportAsk::cancel && s.export_job) s.export_job->cancel();
  if (ui.export_ask == ui::ExportAsk::start && !(s.export_status && !s.export_status->finished)) {
    auto refuse = [&](std::string why) { s.export_status = ui::ExportStatus{true, false, 0, 0, -1, std::move(why)}; };
    if (!s.playing || s.playing->change != s.state.change_count || s.playing->draft) {
      refuse("The loop of the current settings is not ready yet; export when the preview has it.");
    } else if (auto request = ui::export_request(*s.playing->cinemagraph, s.state.doc.project, ui.export_form);
               !request) {
      refuse(request.message());
    } else {
      s.export_job.reset();
      s.export_job = std::make_unique<ui::ExportJob>(s.playing->cinemagraph, std::move(*request));
      s.export_status = s.export_job->status();
    }
  }
  if (ui.export_ask != ui::ExportAsk::none && s.export_status)
    std::fprintf(stderr, "cinesplat: export: %s\n",
                 s.export_status->message.empty() ? "started" : s.export_status->message.c_str());
  ui.export_ask = ui::ExportAsk::none;
}

}  // namespace cine::editor
