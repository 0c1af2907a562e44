#include "cine/ui/export_dialog.h"

#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>

#include "cine/project/output_path.h"
#include "im_text.h"

namespace fs = std::filesystem;

namespace cine::ui {

namespace {
constexpr const char* kFormats[] = {"MP4 (H.264)", "GIF", "WebM (VP9)", "PNG sequence"};
constexpr const char* kCameras[] = {"Project camera", "Current view", "Orbit", "Dolly"};
}  // namespace

ExportForm export_form(const Project& p) {
  ExportForm f;
  f.filled = true;
  f.path = p.export_settings.path;
  f.path_from_project = true;
  const std::string ext = fs::path(f.path).extension().string();  // none: a PNG folder
  const auto format = gpu::parse_video_format(ext.empty() ? "png" : ext.substr(1), "export path");
  f.format = format ? *format : gpu::VideoFormat::png_sequence;
  f.width = p.export_settings.width > 0 ? p.export_settings.width : p.render.width;
  f.height = p.export_settings.height > 0 ? p.export_settings.height : p.render.height;
  f.frames = p.export_settings.frames > 0 ? p.export_settings.frames : std::max(1, p.loop.frames);
  f.crf = p.export_settings.crf;
  return f;
}

Action set_export_camera(ExportCameraSettings::Mode mode, const OrbitCamera& view) {
  return edit("Export camera", [mode, view](Project& p) {
    ExportCameraSettings& c = p.export_settings.camera;
    c.mode = mode;
    if (mode != ExportCameraSettings::Mode::project) {
      c.has_view = true;
      c.eye = view.eye(), c.target = view.target, c.up = view.up, c.fov_y_deg = view.fov_y_deg;
    }
  });
}

Result<gpu::ExportRequest> export_request(const Cinemagraph& loop, const Project& current, const ExportForm& form) {
  if (form.path.empty()) return Error("export path: empty; expected a file (.mp4 .gif .webm) or a folder for PNGs");
  if (form.width < 16 || form.height < 16 || form.width > 8192 || form.height > 8192)
    return Error("export size: " + std::to_string(form.width) + "x" + std::to_string(form.height) +
                 "; expected 16 to 8192 pixels each way");
  if (form.frames < 1) return Error("export frames: " + std::to_string(form.frames) + "; expected at least 1");
  if (form.crf < 0 || form.crf > 51) return Error("export quality (crf): " + std::to_string(form.crf) + "; expected 0 to 51");
  gpu::ExportRequest r = gpu::export_request(loop);
  fs::path path(form.path);
  if (form.path_from_project && !loop.project_path.empty()) {
    // A project may come from a stranger: its own path may only write inside its folder.
    auto confined = project_output_path(loop.project_path, form.path, "/export/path", "type the path in the Export dialog");
    if (!confined) return confined.error();
    path = *confined;
  } else if (path.is_relative() && !loop.project_path.empty()) {
    path = loop.project_path.parent_path() / path;
  }
  r.path = gpu::with_format(path, form.format);
  r.width = form.width, r.height = form.height, r.frames = form.frames, r.crf = form.crf;
  r.camera = current.export_settings.camera;  // the loop may predate the latest camera edit
  return r;
}

std::vector<Action> export_dialog(const EditorState& s, UiState& ui, const ExportStatus* status) {
  std::vector<Action> out;
  ImGui::SetNextWindowPos(ImVec2(360, 60), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSizeConstraints(ImVec2(360, 0), ImVec2(360, 1e6f));
  if (!ImGui::Begin("Export", &ui.show_export, ImGuiWindowFlags_AlwaysAutoResize)) return ImGui::End(), out;
  ExportForm& f = ui.export_form;
  const bool running = status && !status->finished;
  ImGui::BeginDisabled(running);
  char buf[1024];
  std::snprintf(buf, sizeof buf, "%s", f.path.c_str());
  if (ImGui::InputText("Path", buf, sizeof buf)) f.path = buf, f.path_from_project = false;  // the user's own
  ImGui::SameLine();
  if (ImGui::Button("...")) {
    const fs::path start = fs::path(f.path).is_absolute() ? fs::path(f.path) : fs::current_path() / f.path;
    ui.picker.show("Export to", start, {".mp4", ".gif", ".webm"}, false);
    ui.pick = UiState::Pick::export_path;
  }
  int format = int(f.format);
  if (ImGui::Combo("Format", &format, kFormats, 4)) {
    f.format = gpu::VideoFormat(format);
    f.path = gpu::with_format(f.path, f.format).string();
  }
  int size[2] = {f.width, f.height};
  if (ImGui::InputInt2("Size", size)) f.width = std::clamp(size[0], 16, 8192), f.height = std::clamp(size[1], 16, 8192);
  if (ImGui::InputInt("Frames", &f.frames)) f.frames = std::clamp(f.frames, 1, 100000);
  if (ImGui::SliderInt("Quality (crf)", &f.crf, 0, 51)) f.crf = std::clamp(f.crf, 0, 51);
  int camera = int(s.doc.project.export_settings.camera.mode);
  if (ImGui::Combo("Camera", &camera, kCameras, 4))
    out.push_back(set_export_camera(ExportCameraSettings::Mode(camera), s.view.orbit));
  if (camera != int(ExportCameraSettings::Mode::project) && ImGui::Button("Use the current view"))
    out.push_back(set_export_camera(ExportCameraSettings::Mode(camera), s.view.orbit));
  ImGui::EndDisabled();
  if (running) {
    const float fraction = status->total > 0 ? float(status->frame) / status->total : 0.f;
    std::snprintf(buf, sizeof buf, "%d / %d frames", status->frame, status->total);
    ImGui::ProgressBar(fraction, ImVec2(-1, 0), buf);
    if (status->eta_s >= 0) ImGui::TextDisabled("%.0f s left", status->eta_s);
    if (ImGui::Button("Cancel")) ui.export_ask = ExportAsk::cancel;
  } else {
    ImGui::BeginDisabled(!s.has_document());
    if (ImGui::Button("Export")) ui.export_ask = ExportAsk::start;
    ImGui::EndDisabled();
    if (status) (status->ok ? done_text : error_text)(status->message);
  }
  ImGui::End();
  return out;
}

}  // namespace cine::ui
