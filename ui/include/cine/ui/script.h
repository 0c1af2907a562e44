#pragma once
// The script driver (`cinesplat PROJECT --script FILE`): a list of commands run one after the
// other, for tests and reproducible demos. Mouse and keyboard commands (click, drag, drag-handle, drag-slider,
// brush-freeze, brush-stroke, key, undo, redo) are synthesised input: the driver writes mouse position, buttons and keys into
// ImGui's IO each frame, the same state the GLFW backend fills from the real devices, so they go
// through the panels and the viewport exactly as a user's would. Document commands (open,
// add-field, set, save) apply the Action the menu item or widget would. The commands are listed in
// docs/editor.md.
#include <Eigen/Core>
#include <chrono>
#include <deque>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cine/result.h"
#include "cine/ui/editor_panels.h"
#include "cine/ui/export_job.h"
#include "cine/ui/view_projection.h"

struct ImGuiIO;

namespace cine::ui {

struct ScriptCommand {
  std::string verb;
  std::vector<std::string> args;
  int line = 0;
  size_t partner = 0;  // repeat: the index of its end; end: the index of its repeat
};

// Reads and checks a script: one command a line, '#' starts a comment. Errors name the line.
Result<std::vector<ScriptCommand>> parse_script(const std::string& text, const std::string& label);
Result<std::vector<ScriptCommand>> read_script(const std::filesystem::path& path);

// One frame of synthesised input.
struct InputFrame {
  Eigen::Vector2f mouse = Eigen::Vector2f(-1, -1);
  bool buttons[3] = {false, false, false};
  float wheel = 0;
  int key = -1;  // a key held this frame (GLFW key code)
  std::vector<int> held;  // more keys held this frame (fly: W/A/S/D/Q/E)
  bool ctrl = false, shift = false, alt = false;
};

class ScriptDriver {
 public:
  explicit ScriptDriver(std::vector<ScriptCommand> commands);

  // Before ImGui::NewFrame: this frame's synthesised input into `io`.
  void feed_input(ImGuiIO& io);

  // What the driver needs from the editor after a frame's panels.
  struct Frame {
    bool preview_settled = false;  // no run in flight and the loop (or error) is for the current change
    const ViewProjection* view = nullptr;
    std::vector<uint8_t> hidden_fields;
    const ExportStatus* export_status = nullptr;  // the last export's (or refusal's); null: none yet
  };
  // Runs the next commands whose input has been fed; returns the actions to apply this frame.
  std::vector<Action> step(const EditorState& s, UiState& ui, const Frame& frame);

  // A screenshot the editor should save after rendering this frame (then call screenshot_taken).
  std::optional<std::filesystem::path> pending_screenshot() const { return screenshot_; }
  void screenshot_taken() { screenshot_.reset(); }
  bool finished() const { return next_ >= commands_.size() && input_.empty() && !screenshot_; }
  int exit_code() const { return exit_code_; }
  const std::string& error() const { return error_; }

 private:
  void fail(const ScriptCommand& c, const std::string& why);
  void drag(const Eigen::Vector2f& from, const Eigen::Vector2f& to, int button, int steps, bool alt = false, int key_code = -1);
  void key(int code, bool ctrl, bool shift);
  // The right button held at `at` for `frames` frames, moving by `look` in all, with `keys` held.
  void fly(const Eigen::Vector2f& at, const Eigen::Vector2f& look, const std::vector<int>& keys, bool shift, int frames);

  // A `repeat` block being run: passes done and when its first began.
  struct Repeat {
    int passes = 0;
    std::chrono::steady_clock::time_point start;
  };
  using Clock = std::chrono::steady_clock;

  std::vector<ScriptCommand> commands_;
  size_t next_ = 0;
  std::map<size_t, Repeat> repeats_;  // by the index of the repeat command
  // `mark`: frame times since the last mark (bounded: a mark clears it, and it keeps at most
  // kMaxFrameTimes), and the session's start for the marks' time stamps.
  static constexpr size_t kMaxFrameTimes = 1 << 16;
  std::vector<float> frame_ms_;
  std::optional<Clock::time_point> last_frame_;
  Clock::time_point session_start_ = Clock::now();
  long frames_ = 0;
  std::deque<InputFrame> input_;
  InputFrame last_;
  int wait_frames_ = 0;
  int waited_ = 0;
  int shot_countdown_ = -1;
  int slider_probe_ = 0;  // drag-slider: frames spent finding the slider (0: not started)
  bool exporting_ = false;  // an `export` command started its export
  std::optional<std::filesystem::path> screenshot_;
  int exit_code_ = 0;
  std::string error_;
};

}  // namespace cine::ui
