#pragma once
// One run of the editor: everything its main loop keeps between frames, and the stages a frame
// runs through, in the order main.cpp calls them. Panels (ui/) draw from the EditorState and return
// Actions; the stages gather them, apply them once, and then act on what changed: the preview
// re-simulates on a worker, the viewport renders the loop's frame, exports and reconstructions run
// on their own threads. Stages that need ImGui run between ImGui::NewFrame() and ImGui::Render().
#include <imgui.h>

#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cine/recon/training_job.h"
#include "cine/ui/document.h"
#include "cine/ui/editor_panels.h"
#include "cine/ui/editor_settings.h"
#include "cine/ui/export_job.h"
#include "cine/ui/frame_view.h"
#include "cine/ui/loop_preview.h"
#include "cine/ui/script.h"
#include "cine/ui/view_mode_colours.h"
#include "cine/ui/view_projection.h"
#include "editor_args.h"

namespace cine::editor {

using Clock = std::chrono::steady_clock;
using Actions = std::vector<ui::Action>;

// Everything the viewport picture depends on, to skip renders of an unchanged frame.
struct RenderKey {
  Camera camera;
  uint64_t loop = 0;  // the playing loop's loop_id (0: no loop)
  const void* scene = nullptr;
  int frame = -1;
  Eigen::Vector3f background = Eigen::Vector3f::Zero();
  ui::ViewMode mode = ui::ViewMode::colour;
  bool operator==(const RenderKey& o) const;
};

// --stats: loop frames shown while playing, over the wall time they took; and the same while the
// preview computes a new loop (the old one plays on), with the UI frames drawn meanwhile.
struct PlaybackStats {
  long frames = 0, rendered = 0;
  double render_ms = 0, play_s = 0;
  long busy_frames = 0, busy_ui_frames = 0;
  double busy_s = 0;
  // Pictures rendered while a slider, handle or arrow end was held, and the size of the last of
  // them; the size of the last one rendered with the mouse free.
  long drag_renders = 0;
  int drag_w = 0, drag_h = 0, still_w = 0, still_h = 0;
};

struct EditorSession {
  EditorArgs args;
  ui::EditorState state;
  ui::UiState ui;
  std::unique_ptr<ui::ScriptDriver> script;  // --script: its commands drive the input

  // Open dataset: the running reconstruction and the newest scene it published. While it runs the
  // viewport shows that scene forming; when it ends with a saved PLY, the PLY opens as a document.
  std::unique_ptr<recon::TrainingJob> job;
  recon::TrainingProgress progress;  // the job's, read this frame
  std::shared_ptr<const SplatScene> forming;
  bool forming_framed = false, job_opened = false;
  std::string dataset_error;

  // Export: the running (or last) export, or the reason the last Start was refused.
  std::unique_ptr<ui::ExportJob> export_job;
  std::optional<ui::ExportStatus> export_status;

  // The live preview and the loop the viewport plays.
  std::unique_ptr<ui::LoopPreview> preview;
  std::optional<ui::PreviewLoop> playing;
  // The last finished (not draft) loop: what a draft falls back to when its run diverges.
  std::optional<ui::PreviewLoop> settled;
  uint64_t loop_id = 0;  // new for every loop taken (a draft and its finished loop share a change)
  uint64_t submitted = 0;  // change_count last sent to the preview
  ui::PreviewStatus preview_status;
  ui::PreviewInfo info;
  bool first_frame_pending = false;  // a new loop whose first frame is not shown yet
  std::map<uint64_t, Clock::time_point> submit_time;

  // The viewport.
  std::unique_ptr<ui::FrameView> frame_view;
  SplatScene posed;  // the playing loop's frame, posed
  ui::ModePicture mode_picture;  // the view mode's recolouring of it
  struct GlyphKey {
    uint64_t loop = 0;
    int frame = -1, only = -1;
    bool operator==(const GlyphKey&) const = default;
  } glyph_key;
  std::vector<FieldGlyph> glyphs;  // the force-arrow mode's, for glyph_key
  ui::ViewProjection view;
  RenderKey last_render;
  bool camera_moving = false;  // the camera changed last frame
  bool editing_drag = false;   // the mouse holds a slider, handle or arrow end this frame
  PlaybackStats stats;

  // The per-user tool settings: where they live (empty: not kept) and what the file holds now.
  std::filesystem::path settings_path;
  ui::EditorSettings settings_saved;

  Clock::time_point last_autosave = Clock::now();
  uint64_t autosaved_change = 0;
  bool keep_autosave = false;  // stopped by a signal: the side file holds the unsaved changes
  std::string title;
  int frame_count = 0;

  bool job_running() const { return job && !progress.finished(); }
};

// Before the window: the document, the script, the recovery offer, an Open-dataset run. Returns
// an error message when the editor cannot start.
std::optional<std::string> open_session(EditorSession& s);
// Starts a reconstruction from the Open-dataset form (a running one ends first).
void start_dataset_job(EditorSession& s);

// --- the stages of one frame, in order ---
// The preview's newest loop replaces the playing one; the clock picks the frame to show.
void follow_preview(EditorSession& s, const ImGuiIO& io);
// Menu, shortcuts, parameter / fields / timeline panels, dialogs, export dialog.
void draw_panels(EditorSession& s, Actions& actions);
// The Open-dataset panel and its job: the forming scene, and opening its result.
void follow_dataset_job(EditorSession& s, Actions& actions);
// The viewport's picture, the handles and arrows over it, and the camera under the rest of the mouse.
void viewport_input(EditorSession& s, int window_w, int window_h, Actions& actions);
// Over the viewport's picture (top-left corner at x, y): the view mode's glyphs and legend.
void viewport_overlay(EditorSession& s, float x, float y, const ui::DepthAt& depth_at, ImDrawList* draw);
// A drag ends when the mouse lets go of every widget and handle: the next edit is a new step.
void end_finished_gesture(const EditorSession& s, Actions& actions);
// --script: the commands whose input has been fed this frame.
void run_script(EditorSession& s, Actions& actions);
// (the actions are applied here)
// Export Start / Cancel from the dialog or the script.
void act_on_export(EditorSession& s);
// (ImGui::Render here) A changed document goes to the preview; the window title follows it.
void submit_changes(EditorSession& s);
// The viewport picture for the next frame: the loop's frame, or the still scene before it.
void render_viewport(EditorSession& s);
// Every 60 s while there are changes not yet in the side file; the tool settings when they changed.
void autosave_if_due(EditorSession& s);
// After the frame is drawn: the script's screenshots and end, or --screenshot. Returns the exit
// code when the editor should stop.
std::optional<int> finish_frame(EditorSession& s, int window_w, int window_h);

// SIGINT / SIGTERM (Ctrl-C in the terminal, `kill`, a logout): from then on the next frame stops
// the editor cleanly (stop_if_signalled) instead of the process dying mid-export.
void install_stop_signals();
// At the start of a frame, once a stop signal has come: cancels a running export (its temporary is
// removed, the old file kept), keeps unsaved changes in the autosave side file, and returns the
// exit code 128 + the signal (130, 143).
std::optional<int> stop_if_signalled(EditorSession& s);

// At exit with --stats: the playback frame rate.
void print_playback_stats(const EditorSession& s);

}  // namespace cine::editor
