#pragma once
// The editor's panels: each draws from the EditorState (and the window-only UiState) and returns
// the Actions the user asked for; nothing here changes the document itself. Call between
// ImGui::NewFrame() and ImGui::Render().
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cine/ui/arrow_paint.h"
#include "cine/ui/editor_state.h"
#include "cine/ui/export_form.h"
#include "cine/ui/field_handles.h"
#include "cine/ui/file_picker.h"
#include "cine/ui/freeze_brush.h"
#include "cine/ui/loop_preview.h"
#include "cine/ui/reconstruct_panel.h"

namespace cine::ui {

// What the window shows besides the document: playback, dialogs, the drag in progress.
struct UiState {
  bool playing = true;
  double play_time = 0;           // seconds into the loop
  int frame = 0;                  // frame shown
  FilePicker picker;
  enum class Pick { none, open, save_as, export_path } pick = Pick::none;
  bool confirm_quit = false;      // quit asked with unsaved changes: the dialog is up
  bool quit = false;              // the main loop ends
  std::optional<std::filesystem::path> recovery;  // an autosave to offer
  std::vector<std::string> recent;
  std::vector<uint8_t> hidden_fields;  // per field index: its handles are hidden
  uint64_t next_gesture = uint64_t(1) << 40;  // ids of handle drags (ImGui item ids are below)
  HandleDrag drag;                // the handle being dragged in the viewport
  bool arrow_tool = false;        // left drags on the scene paint force arrows
  ArrowTool arrows;               // one arrow per drag or a spaced stroke of them
  ArrowStroke stroke;             // the arrow being painted
  BrushTool brush;                // the freeze brush: on, radius, erase (B, [ and ])
  BrushStroke brush_stroke;       // the brush stroke in progress
  // File > Open dataset: the panel is up; its form (the editor owns the reconstruction job).
  bool show_open_dataset = false;
  ReconstructForm dataset_form;
  // File > Export: the dialog is up, its form, and Start / Cancel for the editor to act on.
  bool show_export = false;
  ExportForm export_form;
  ExportAsk export_ask = ExportAsk::none;
};

// What the timeline and the parameter panels show of the preview.
struct PreviewInfo {
  PreviewStatus status;
  bool has_loop = false;
  int frames = 0;                 // of the loop playing
  double fps = 24;
  size_t clusters = 0, gaussians = 0;
  double estimated_error = -1;    // of the playing loop's model, fraction of the motion (< 0: not yet)
  double simulate_s = 0;          // the playing loop's simulation, wall seconds
  int steps_per_frame = 1;        // its sub-steps (what "auto" chose, with voxel_size "auto")
  bool auto_sized = false;        // clustering.voxel_size "auto"
  double tolerance = 0;           // its auto_tolerance
  double latency_s = 0;           // last change -> its loop ready
  bool draft = false;             // the loop playing is a periodic loop's first look (LoopPreview)
  double render_ms = 0;           // last viewport render
  float ui_fps = 0;
};

std::vector<Action> main_menu(const EditorState& s, UiState& ui);
// File picker, quit confirmation, autosave recovery.
std::vector<Action> dialogs(const EditorState& s, UiState& ui);
// Keyboard shortcuts: Ctrl+Z, Ctrl+Shift+Z / Ctrl+Y, Ctrl+S, Ctrl+O, Space (play), F (frame all),
// B (freeze brush on / off), [ and ] (brush radius).
std::vector<Action> shortcuts(const EditorState& s, UiState& ui);
std::vector<Action> parameter_panel(const EditorState& s, const PreviewInfo& info);
std::vector<Action> fields_panel(const EditorState& s, UiState& ui);
std::vector<Action> timeline_panel(const EditorState& s, UiState& ui, const PreviewInfo& info);
void status_bar(const EditorState& s, const PreviewInfo& info);

// Height of the bottom strip (timeline + status bar) the viewport leaves free.
float bottom_strip_height();

// Adds a field of `type` with defaults scaled to the scene, selected (one undo step).
Action add_field(FieldType type, const Aabb& bounds);
Action add_anchor(AnchorRegion::Shape shape, const Aabb& bounds);
Action remove_selected();

}  // namespace cine::ui
