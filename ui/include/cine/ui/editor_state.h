#pragma once
// The editor's state and the actions on it, as plain data and free functions (no ImGui, no GL), so
// every edit is testable without a window. Panels draw from an EditorState and return Actions; the
// main loop applies them in order (apply_actions). An Action is a function from state to state,
// applied in place. Every change to the document goes through `edit`, which records an undo step;
// edits carrying the same gesture id (one slider drag, one handle drag) form one step.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "cine/escape.h"
#include "cine/orbit_camera.h"
#include "cine/project/project.h"
#include "cine/scene.h"
#include "cine/ui/undo_stack.h"

namespace cine::ui {

// What is selected: a field or an anchor region, by index into the project's lists, or one arrow
// of a painted field (index: the field, arrow: into its arrows).
struct Selection {
  enum class Kind { none, field, anchor, arrow } kind = Kind::none;
  int index = -1;
  int arrow = -1;
  bool operator==(const Selection&) const = default;
};

// The part of the state that undo restores: the project, the selection made with it, and a
// revision id that tells whether the document equals the saved one.
struct Snapshot {
  Project project;
  Selection selection;
  uint64_t revision = 0;
};

// What the viewport colours the splats by (cine/ui/view_mode_colours.h); number keys 1-7 in order.
enum class ViewMode { colour, clusters, anchored, mass, force, motion, glyphs };
inline constexpr int kViewModeCount = 7;
const char* view_mode_name(ViewMode m);  // for the View menu: "Clusters"
const char* view_mode_key(ViewMode m);   // for scripts: "clusters"

struct ViewState {
  OrbitCamera orbit, home;          // current camera, and the framing F returns to
  ViewMode mode = ViewMode::colour;
  bool show_handles = true;         // field regions and direction handles in the viewport
  float preview_scale = 0.5f;       // preview render size / viewport size (halved while the camera moves)
  int viewport_w = 1280, viewport_h = 800;  // window size in pixels, for framing
};

// A message shown in the window's status bar (errors in red). Its text is escaped (cine/escape.h)
// as it is made: messages quote names, paths and values from files, whose control characters must
// show as \xNN, not reach the screen or the terminal (the editor's log) as they are.
struct Message {
  std::string text;
  bool error = false;
  Message() = default;
  Message(std::string_view message, bool is_error) : text(escaped(message)), error(is_error) {}
};

struct EditorState {
  Snapshot doc;                               // the document being edited
  std::filesystem::path path;                 // its .cine.json; empty until saved
  std::filesystem::path scene_path;           // the scene file the project names, resolved
  std::shared_ptr<const SplatScene> scene;    // loaded scene (shared with the preview worker)
  uint64_t saved_revision = 0;                // doc.revision when last saved or opened
  uint64_t next_revision = 1;
  uint64_t change_count = 0;                  // bumped on every document change (edit, undo, open)
  ViewState view;
  UndoStack<Snapshot> history;
  uint64_t open_gesture = 0;                  // gesture whose edits merge into the last undo step
  std::vector<std::string> undo_labels, redo_labels;  // parallel to the history, for the Edit menu
  Message message;
  std::filesystem::path recent_list;          // recent-files list opened/saved files go to (empty: none)
  bool has_document() const { return scene != nullptr; }
  bool dirty() const { return doc.revision != saved_revision; }
};

struct Action {
  std::string label;
  std::function<void(EditorState&)> apply;
};

void apply_actions(EditorState& s, const std::vector<Action>& actions);

// An edit of the project. `gesture` != 0 joins the previous edit with the same gesture into one
// undo step (a drag); 0 is a step of its own.
Action edit(std::string label, std::function<void(Project&)> change, uint64_t gesture = 0);
// The same edit on the project's JSON (keys as docs/project.md names them, `pointer` like
// "/physics/C_k"), checked by the project reader: an out-of-range value changes nothing and
// leaves the reader's message in state.message.
Action set_key(const std::string& pointer, nlohmann::json value, uint64_t gesture = 0);
// Ends the open gesture, so that the next edit is a step of its own (mouse released).
Action end_gesture();
Action undo();
Action redo();
Action select(Selection s);
Action show_message(std::string text, bool error);

// The project's value at a JSON pointer (null when absent).
nlohmann::json project_value(const Project& p, const std::string& pointer);
// A project with one key changed, through the project reader (its message on a bad value).
Result<Project> with_key(const Project& p, const std::string& pointer, const nlohmann::json& value);

// The title bar: "cinesplat - plant.cine.json *" (the star: unsaved changes).
std::string window_title(const EditorState& s);

}  // namespace cine::ui
