#pragma once
// The Export dialog (File > Export...): path (in-window picker), format, size, frame count,
// quality and camera, Start / Cancel and the running export's progress. The camera choice is an
// undoable edit of the project's export section; Start and Cancel are asked through ui.export_ask
// and the editor runs the job (cine/ui/export_job.h).
#include <optional>
#include <vector>

#include "cine/result.h"
#include "cine/ui/editor_panels.h"
#include "cine/ui/export_job.h"

namespace cine::ui {

// `status`: the current export's, or null when none has run.
std::vector<Action> export_dialog(const EditorState& s, UiState& ui, const ExportStatus* status);

// The form filled from the project's export, render and loop sections.
ExportForm export_form(const Project& p);

// Sets the project's export camera mode; `view` becomes the camera of `view` mode and the start of
// orbit / dolly (one undo step).
Action set_export_camera(ExportCameraSettings::Mode mode, const OrbitCamera& view);

// What the export renders: the loop's project request with the form's path, size, frames and crf,
// and the camera of the current document. An unusable form names the field. A path the form took
// from the project (path_from_project) must stay inside the project's folder, as the CLI checks;
// one the user typed or picked may go anywhere.
Result<gpu::ExportRequest> export_request(const Cinemagraph& loop, const Project& current, const ExportForm& form);

}  // namespace cine::ui
