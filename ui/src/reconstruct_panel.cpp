#include "cine/ui/reconstruct_panel.h"

#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "im_text.h"

namespace cine::ui {

std::string output_path(const ReconstructForm& f) {
  if (!f.output.empty()) return f.output;
  std::filesystem::path d(f.dataset);
  if (!d.has_filename()) d = d.parent_path();  // "lego/" -> "lego"
  if (d.extension() == ".json") d = d.parent_path();
  const std::string name = d.filename().string();
  return (name.empty() || name == "." || name == "..") ? "reconstruction.ply" : name + ".ply";
}

Result<recon::ReconstructOptions> reconstruct_options(const ReconstructForm& f) {
  if (f.dataset.empty()) return fail("Dataset: expected a dataset folder or transforms*.json");
  if (f.downscale < 1 || f.downscale > 64) return fail("Downscale: expected 1..64, found ", f.downscale);
  if (f.iterations < 1) return fail("Iterations: expected at least 1, found ", f.iterations);
  if (!(f.time_minutes >= 0 && f.time_minutes <= 7 * 24 * 60))
    return fail("Time budget: expected 0 (train the iterations) to 10080 minutes, found ", f.time_minutes);
  if (f.holdout < 0) return fail("Hold out: expected 0 (none) or more, found ", f.holdout);
  if (f.background == TrainingBackground::colour && !(f.colour.minCoeff() >= 0 && f.colour.maxCoeff() <= 1))
    return fail("Background: expected a colour with parts in 0..1, found ", f.colour.x(), ",", f.colour.y(), ",",
                f.colour.z());
  recon::ReconstructOptions o;
  o.dataset = f.dataset;
  o.dataset_options.downscale = f.downscale;
  o.holdout = f.holdout;
  o.config.iterations = f.iterations;
  o.config.time_budget_seconds = f.time_minutes * 60;
  o.mean_background = f.background == TrainingBackground::mean;  // as cmd_reconstruct.cpp reads --background
  if (f.background == TrainingBackground::colour) o.dataset_options.background = f.colour;
  o.config.random_background = f.random_background;
  o.dataset_options.masks = f.masks_to_background ? MaskUse::background : MaskUse::ignore;
  o.dataset_options.skip_missing_images = f.skip_missing;
  return o;
}

namespace {
// ImGui edits fixed buffers; the form keeps std::string.
bool input_text(const char* label, std::string& value) {
  char buf[1024];
  std::snprintf(buf, sizeof buf, "%s", value.c_str());
  if (!ImGui::InputText(label, buf, sizeof buf)) return false;
  value = buf;
  return true;
}
// "42 s", "3 min 05 s", "1 h 02 min": the time left, as a person reads it.
std::string remaining_text(double seconds) {
  const long s = long(seconds + 0.5);
  char buf[48];
  if (s < 60) std::snprintf(buf, sizeof buf, "%ld s", s);
  else if (s < 3600) std::snprintf(buf, sizeof buf, "%ld min %02ld s", s / 60, s % 60);
  else std::snprintf(buf, sizeof buf, "%ld h %02ld min", s / 3600, (s % 3600) / 60);
  return buf;
}
}  // namespace

ReconstructAction reconstruct_panel(ReconstructForm& form, const recon::TrainingProgress* progress,
                                    const std::string& form_error, bool* open) {
  using Stage = recon::TrainingProgress::Stage;
  ImGui::SetNextWindowPos(ImVec2(350, 30), ImGuiCond_FirstUseEver);  // over the viewport, beside the side panels
  ImGui::SetNextWindowSizeConstraints(ImVec2(330, 0), ImVec2(330, 1e6f));
  ImGui::Begin("Open dataset", open, ImGuiWindowFlags_AlwaysAutoResize);
  const bool running = progress && !progress->finished();
  ReconstructAction action = ReconstructAction::none;
  ImGui::BeginDisabled(running);
  input_text("Dataset", form.dataset);
  input_text("Output", form.output);
  if (form.output.empty() && !form.dataset.empty()) ImGui::TextDisabled("writes %s", output_path(form).c_str());
  ImGui::SliderInt("Downscale", &form.downscale, 1, 16);
  ImGui::BeginDisabled(form.time_minutes > 0);
  ImGui::InputInt("Iterations", &form.iterations, 500, 5000);
  ImGui::EndDisabled();
  ImGui::InputDouble("Time (min)", &form.time_minutes, 1, 10, "%.1f");
  form.time_minutes = std::clamp(form.time_minutes, 0.0, 7 * 24 * 60.0);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("0: train the iterations. Otherwise the schedule is fitted to this wall-clock time\n"
                      "and the run ends on time (as cinesplat-cli reconstruct --time).");
  ImGui::InputInt("Hold out", &form.holdout);
  int bg = int(form.background);
  ImGui::Combo("Background", &bg, "the dataset's\0mean of the photos\0colour\0");
  form.background = TrainingBackground(bg);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("What the photos are trained on (cinesplat-cli reconstruct --background):\n"
                      "the dataset's own (RGBA images are composited on it), the training photos'\n"
                      "mean colour (for opaque captures), or a colour. The scene opens on it.");
  if (form.background == TrainingBackground::colour) ImGui::ColorEdit3("colour", form.colour.data());
  ImGui::Checkbox("Random background each step", &form.random_background);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Opaque photos only: forces opaque scenery (--random-background)");
  ImGui::Checkbox("Masked pixels trained to the background", &form.masks_to_background);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Mask files (masks/ folder, or a frame's mask_path): off, masked pixels take no loss;\n"
                      "on, they are trained to the background (cinesplat-cli reconstruct --masks)");
  ImGui::Checkbox("Skip missing images", &form.skip_missing);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Train without listed images that are missing from the folder (a warning lists\n"
                      "them); off, they are an error listing them (cinesplat-cli reconstruct --skip-missing)");
  ImGui::EndDisabled();
  if (!running && ImGui::Button("Reconstruct")) action = ReconstructAction::start;
  if (running && ImGui::Button("Cancel")) action = ReconstructAction::cancel;
  if (!form_error.empty()) error_text(form_error);
  if (progress) {
    char overlay[64];
    if (progress->time_budget_seconds > 0) std::snprintf(overlay, sizeof overlay, "%d iterations", progress->iteration);
    else std::snprintf(overlay, sizeof overlay, "%d / %d", progress->iteration, progress->iterations);
    ImGui::ProgressBar(float(progress->fraction), ImVec2(-1.f, 0.f), overlay);
    ImGui::Text("%s  %zu Gaussians", recon::stage_name(progress->stage), progress->gaussians);
    if (progress->stage == Stage::training && progress->remaining_seconds >= 0)
      ImGui::Text("PSNR %.2f dB  %.1f it/s  %s left", progress->psnr, progress->iterations_per_second,
                  remaining_text(progress->remaining_seconds).c_str());
    if (!progress->message.empty()) {
      if (progress->stage == Stage::failed) error_text(progress->message);
      else ImGui::TextWrapped("%s", progress->message.c_str());
    }
  }
  ImGui::End();
  return action;
}

}  // namespace cine::ui
