#include "cine/ui/script.h"

#include "cine/ui/export_dialog.h"

#include <imgui.h>
#include <imgui_internal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "cine/ui/arrow_paint.h"
#include "cine/ui/document.h"
#include "cine/ui/fly_controls.h"

namespace cine::ui {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

// verb -> (least, most) arguments.
const std::map<std::string, std::pair<size_t, size_t>> kVerbs = {
    {"open", {1, 1}},        {"add-field", {1, 64}}, {"add-anchor", {1, 1}},  {"select", {2, 2}},
    {"set", {2, 2}},         {"click", {2, 2}},      {"drag", {4, 6}},        {"drag-handle", {5, 5}},
    {"key", {1, 1}},         {"undo", {0, 0}},       {"redo", {0, 0}},        {"wait", {1, 1}},
    {"wait-preview", {0, 1}}, {"frame", {1, 1}},     {"play", {0, 0}},        {"pause", {0, 0}},
    {"screenshot", {1, 1}},  {"tool", {1, 1}},  {"save", {0, 1}},       {"quit", {0, 0}},        {"quit!", {0, 0}},
    {"export", {0, 2}},      {"view-mode", {1, 1}},  {"fly", {6, 6}},         {"drag-arrow", {4, 5}},
    {"brush-freeze", {3, 4}}, {"brush-stroke", {5, 6}}, {"drag-slider", {2, 16}}, {"spacing", {1, 1}},
    {"wheel", {3, 3}},
    {"repeat", {1, 1}},      {"end", {0, 0}},        {"mark", {1, 1}},
};

// repeat's argument: a count ("20") or a duration with its unit ("90s", "30m", "1.5h").
struct RepeatSpec {
  int count = 0;        // > 0: this many passes
  double seconds = 0;   // else: passes until this much time has gone since the first began
};
std::optional<RepeatSpec> repeat_spec(const std::string& text) {
  try {
    size_t used = 0;
    const double v = std::stod(text, &used);
    const std::string unit = text.substr(used);
    if (v <= 0) return std::nullopt;
    if (unit.empty()) return v == std::floor(v) && v < 1e9 ? std::optional<RepeatSpec>({int(v), 0}) : std::nullopt;
    const double scale = unit == "s" ? 1 : unit == "m" ? 60 : unit == "h" ? 3600 : 0;
    if (scale == 0) return std::nullopt;
    return RepeatSpec{0, v * scale};
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

const std::map<std::string, Handle::Kind> kHandleKinds = {
    {"region_center", Handle::Kind::region_center}, {"region_radius", Handle::Kind::region_radius},
    {"direction", Handle::Kind::direction_tip},     {"spiral_center", Handle::Kind::spiral_center},
    {"axis", Handle::Kind::axis_tip},               {"anchor_center", Handle::Kind::anchor_center},
    {"anchor_size", Handle::Kind::anchor_size},
};

float number(const std::string& s) { return std::stof(s); }

// A JSON value as written in a script: JSON if it parses, else the text as a string.
json script_value(const std::string& text) {
  try {
    return json::parse(text);
  } catch (const json::exception&) {
    return json(text);
  }
}

std::optional<FieldType> field_type(const std::string& name) {
  for (FieldType t : {FieldType::wind, FieldType::spiral, FieldType::oscillatory, FieldType::noise, FieldType::painted})
    if (name == field_type_name(t)) return t;
  return std::nullopt;
}

}  // namespace

Result<std::vector<ScriptCommand>> parse_script(const std::string& text, const std::string& label) {
  std::vector<ScriptCommand> out;
  std::istringstream in(text);
  int line_no = 0;
  std::vector<size_t> open_repeats;  // indices of the repeats not yet closed by an end
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream words(line);
    ScriptCommand c;
    c.line = line_no;
    if (!(words >> c.verb)) continue;
    for (std::string w; words >> w;) c.args.push_back(w);
    auto it = kVerbs.find(c.verb);
    if (it == kVerbs.end()) return fail(label, ":", line_no, ": unknown command '", c.verb, "' (docs/editor.md lists them)");
    if (c.args.size() < it->second.first || c.args.size() > it->second.second)
      return fail(label, ":", line_no, ": ", c.verb, ": expected ", it->second.first, "..", it->second.second,
                  " arguments, found ", c.args.size());
    if (c.verb == "add-field" && !field_type(c.args[0]))
      return fail(label, ":", line_no, ": add-field: expected wind, spiral, oscillatory or noise, found '", c.args[0], "'");
    if (c.verb == "drag-handle" && !kHandleKinds.count(c.args[2]))
      return fail(label, ":", line_no, ": drag-handle: unknown handle '", c.args[2], "'");
    if (c.verb == "drag" && c.args.size() > 4 && c.args[4] != "left" && c.args[4] != "middle" && c.args[4] != "right")
      return fail(label, ":", line_no, ": drag: expected left, middle or right, found '", c.args[4], "'");
    if (c.verb == "drag" && c.args.size() > 5 && c.args[5] != "x" && c.args[5] != "y" && c.args[5] != "z")
      return fail(label, ":", line_no, ": drag: expected the axis x, y or z, found '", c.args[5], "'");
    if (c.verb == "spacing") {
      try {
        (void)number(c.args[0]);
      } catch (const std::exception&) {
        return fail(label, ":", line_no, ": spacing: expected window pixels, found '", c.args[0], "'");
      }
    }
    if (c.verb == "drag-arrow" && c.args[1] != "tail" && c.args[1] != "head")
      return fail(label, ":", line_no, ": drag-arrow: expected tail or head, found '", c.args[1], "'");
    if (c.verb == "view-mode") {
      bool known = false;
      for (int m = 0; m < kViewModeCount; ++m) known |= c.args[0] == view_mode_key(ViewMode(m));
      if (!known)
        return fail(label, ":", line_no, ": view-mode: expected colour, clusters, anchored, mass, force, motion or glyphs, found '",
                    c.args[0], "'");
    }
    if (c.verb == "fly") {
      std::string keys = c.args[4];
      if (keys.rfind("shift+", 0) == 0) keys = keys.substr(6);
      if (keys != "-" && keys.find_first_not_of("wasdqe") != std::string::npos)
        return fail(label, ":", line_no, ": fly: expected keys from wasdqe (or -), found '", c.args[4], "'");
    }
    const bool brush = c.verb == "brush-freeze" || c.verb == "brush-stroke";
    if (brush && c.args.size() == (c.verb == "brush-freeze" ? 4u : 6u) && c.args.back() != "erase")
      return fail(label, ":", line_no, ": ", c.verb, ": expected 'erase' or nothing after the radius, found '",
                  c.args.back(), "'");
    for (const char* v : {"click", "drag", "fly", "brush-freeze", "brush-stroke", "wheel"})
      if (c.verb == v)
        for (size_t i = 0; i < (brush ? (c.verb == "brush-freeze" ? 3u : 5u) : 4u) && i < c.args.size(); ++i) {
          try {
            (void)number(c.args[i]);
          } catch (const std::exception&) {
            return fail(label, ":", line_no, ": ", c.verb, ": expected window coordinates, found '", c.args[i], "'");
          }
        }
    if (c.verb == "drag-slider") {
      try {
        (void)number(c.args[0]);
      } catch (const std::exception&) {
        return fail(label, ":", line_no, ": drag-slider: expected a fraction of the slider's width, found '", c.args[0], "'");
      }
    }
    if (c.verb == "repeat" && !repeat_spec(c.args[0]))
      return fail(label, ":", line_no, ": repeat: expected a count (20) or a duration (90s, 30m, 1.5h), found '", c.args[0], "'");
    if (c.verb == "repeat") open_repeats.push_back(out.size());
    if (c.verb == "end") {
      if (open_repeats.empty()) return fail(label, ":", line_no, ": end: no repeat to end");
      c.partner = open_repeats.back();
      out[open_repeats.back()].partner = out.size();
      open_repeats.pop_back();
    }
    out.push_back(std::move(c));
  }
  if (!open_repeats.empty())
    return fail(label, ":", out[open_repeats.back()].line, ": repeat: no end closes it");
  return out;
}

Result<std::vector<ScriptCommand>> read_script(const fs::path& path) {
  std::ifstream in(path);
  if (!in) return fail(path.string(), ": cannot open the script");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_script(ss.str(), path.string());
}

ScriptDriver::ScriptDriver(std::vector<ScriptCommand> commands) : commands_(std::move(commands)) {}

void ScriptDriver::feed_input(ImGuiIO& io) {
  if (last_.key >= 0) io.KeysDown[last_.key] = false;
  for (int k : last_.held) io.KeysDown[k] = false;
  InputFrame f = last_;
  f.key = -1, f.wheel = 0, f.held.clear();
  if (!input_.empty()) {
    f = input_.front();
    input_.pop_front();
  }
  io.MousePos = ImVec2(f.mouse.x(), f.mouse.y());
  for (int b = 0; b < 3; ++b) io.MouseDown[b] = f.buttons[b];
  io.MouseWheel += f.wheel;
  io.KeyCtrl = f.ctrl, io.KeyShift = f.shift, io.KeyAlt = f.alt;
  if (f.key >= 0) io.KeysDown[f.key] = true;
  for (int k : f.held) io.KeysDown[k] = true;
  last_ = f;
}

void ScriptDriver::drag(const Eigen::Vector2f& from, const Eigen::Vector2f& to, int button, int steps, bool alt, int key_code) {
  InputFrame f;
  f.mouse = from;
  f.alt = alt;  // held from the hover to the release (the brush's erase)
  input_.push_back(f);  // move there (hover) first
  f.buttons[button] = true;
  input_.push_back(f);  // press
  for (int i = 1; i <= steps; ++i) {
    f.mouse = from + (to - from) * (float(i) / float(steps));
    f.key = i == 1 ? key_code : -1;  // a key tapped as the drag starts moving
    input_.push_back(f);
  }
  f.key = -1;
  input_.push_back(f);  // hold at the end one frame
  f.buttons[button] = false;
  input_.push_back(f);  // release
  f.alt = false;
  input_.push_back(f);
}

void ScriptDriver::key(int code, bool ctrl, bool shift) {
  InputFrame f = last_;
  f.buttons[0] = f.buttons[1] = f.buttons[2] = false;
  f.ctrl = ctrl, f.shift = shift, f.key = code;
  input_.push_back(f);
  f.key = -1, f.ctrl = f.shift = false;
  input_.push_back(f);
}

void ScriptDriver::fly(const Eigen::Vector2f& at, const Eigen::Vector2f& look, const std::vector<int>& keys, bool shift,
                       int frames) {
  InputFrame f;
  f.mouse = at;
  input_.push_back(f);  // hover
  f.buttons[1] = true;
  input_.push_back(f);  // press
  f.held = keys, f.shift = shift;
  for (int i = 1; i <= frames; ++i) {
    f.mouse = at + look * (float(i) / float(frames));
    input_.push_back(f);
  }
  f.held.clear(), f.shift = false, f.buttons[1] = false;
  input_.push_back(f);  // release
  input_.push_back(f);
}

void ScriptDriver::fail(const ScriptCommand& c, const std::string& why) {
  error_ = "script line " + std::to_string(c.line) + ": " + c.verb + ": " + why;
  exit_code_ = 1;
  next_ = commands_.size();
  input_.clear();
}

std::vector<Action> ScriptDriver::step(const EditorState& s, UiState& ui, const Frame& frame) {
  std::vector<Action> out;
  const Clock::time_point now = Clock::now();  // step runs once a frame: the frame times `mark` reports
  if (last_frame_ && frame_ms_.size() < kMaxFrameTimes)
    frame_ms_.push_back(std::chrono::duration<float, std::milli>(now - *last_frame_).count());
  last_frame_ = now;
  ++frames_;
  if (!input_.empty() || screenshot_) return out;  // the last command's input is still being fed
  if (wait_frames_ > 0) {
    --wait_frames_;
    return out;
  }
  while (next_ < commands_.size() && input_.empty() && !screenshot_ && wait_frames_ == 0) {
    const ScriptCommand& c = commands_[next_];
    const auto& a = c.args;
    // (`frame` was read before this step's actions: a `set` just pushed is not in it yet, so its
    // loop is waited for from the next frame on)
    if (c.verb == "wait-preview") {
      if (!frame.preview_settled || !out.empty()) {
        const int limit_frames = a.empty() ? 20000 : int(std::stof(a[0]) * 100);  // polled at ~100 Hz
        if (++waited_ > limit_frames) fail(c, "the preview did not finish in time");
        return out;
      }
      waited_ = 0;
    } else if (c.verb == "export") {
      // Waits for the current document's loop, starts the export as the dialog's button would,
      // then waits for it to end; a failed export fails the script.
      if (!exporting_) {
        if (!frame.preview_settled || !out.empty()) return out;
        if (!ui.export_form.filled) ui.export_form = export_form(s.doc.project);
        if (!a.empty()) {  // a path typed into the dialog; none: the project's export path, as the dialog opens
          ui.export_form.path = a[0];
          ui.export_form.path_from_project = false;
          auto format = gpu::parse_video_format(
              a.size() > 1 ? a[1] : fs::path(a[0]).has_extension() ? fs::path(a[0]).extension().string().substr(1) : "png",
              "export format");
          if (!format) return fail(c, format.message()), out;
          ui.export_form.format = *format;
        }
        ui.export_ask = ExportAsk::start;
        exporting_ = true;
        return out;
      }
      if (ui.export_ask != ExportAsk::none || !frame.export_status || !frame.export_status->finished) return out;
      exporting_ = false;
      if (!frame.export_status->ok) return fail(c, frame.export_status->message), out;
    } else if (c.verb == "open") {
      out.push_back(open_path(a[0]));
    } else if (c.verb == "add-field") {
      const Aabb bounds = s.scene ? s.scene->bounds() : Aabb{};
      out.push_back(add_field(*field_type(a[0]), bounds));
      const size_t index = s.doc.project.model.fields.size();
      for (size_t i = 1; i < a.size(); ++i) {
        const auto eq = a[i].find('=');
        if (eq == std::string::npos) return fail(c, "expected key=value, found '" + a[i] + "'"), out;
        out.push_back(set_key("/fields/" + std::to_string(index) + "/" + a[i].substr(0, eq), script_value(a[i].substr(eq + 1))));
      }
    } else if (c.verb == "add-anchor") {
      if (a[0] != "box" && a[0] != "sphere") return fail(c, "expected box or sphere"), out;
      out.push_back(add_anchor(a[0] == "box" ? AnchorRegion::Shape::box : AnchorRegion::Shape::sphere,
                               s.scene ? s.scene->bounds() : Aabb{}));
    } else if (c.verb == "select") {
      out.push_back(select({a[0] == "anchor" ? Selection::Kind::anchor : Selection::Kind::field, std::stoi(a[1])}));
    } else if (c.verb == "set") {
      out.push_back(set_key(a[0], script_value(a[1])));
    } else if (c.verb == "click") {
      const Eigen::Vector2f p(number(a[0]), number(a[1]));
      drag(p, p, 0, 1);
    } else if (c.verb == "drag") {
      const int button = a.size() > 4 && a[4] == "middle" ? 2 : a.size() > 4 && a[4] == "right" ? 1 : 0;
      // An axis key (x, y, z) pressed once the drag is under way: the arrow constraint.
      const int axis_key = a.size() > 5 ? std::toupper(static_cast<unsigned char>(a[5][0])) : -1;
      drag({number(a[0]), number(a[1])}, {number(a[2]), number(a[3])}, button, 8, false, axis_key);
    } else if (c.verb == "brush-freeze" || c.verb == "brush-stroke") {
      // The brush on at the radius (as the checkbox and the slider), then a left drag; "erase"
      // holds Alt through it.
      const bool dab = c.verb == "brush-freeze";
      ui.brush.on = true, ui.arrow_tool = false;
      ui.brush.radius = std::clamp(number(a[dab ? 2 : 4]), kBrushRadiusMin, kBrushRadiusMax);
      const Eigen::Vector2f from(number(a[0]), number(a[1]));
      const Eigen::Vector2f to = dab ? from : Eigen::Vector2f(number(a[2]), number(a[3]));
      drag(from, to, 0, dab ? 1 : 8, a.size() == (dab ? 4u : 6u));
    } else if (c.verb == "drag-handle") {
      if (!frame.view || !s.has_document()) return fail(c, "no viewport"), out;
      const Selection owner{a[0] == "anchor" ? Selection::Kind::anchor : Selection::Kind::field, std::stoi(a[1])};
      const Handle::Kind kind = kHandleKinds.at(a[2]);
      const Eigen::Vector3f right = frame.view->camera.R.transpose() * Eigen::Vector3f::UnitX();
      const Aabb bounds = s.scene->bounds();
      const float arrow = 0.25f * std::max(1e-6f, bounds.size().norm());
      std::optional<Eigen::Vector2f> at;
      for (const Handle& h : handles_of(s.doc.project, frame.hidden_fields, bounds, right, arrow))
        if (h.owner == owner && h.kind == kind) at = frame.view->to_window(h.world);
      if (!at) return fail(c, "no such handle in view"), out;
      drag(*at, *at + Eigen::Vector2f(number(a[3]), number(a[4])), 0, 8);
    } else if (c.verb == "drag-arrow") {
      // The first painted field's arrow N, dragged from where its tail or head is drawn.
      if (!frame.view || !s.has_document()) return fail(c, "no viewport"), out;
      const auto& fields = s.doc.project.model.fields;
      const auto f = std::find_if(fields.begin(), fields.end(), [](const FieldSpec& x) { return x.type == FieldType::painted; });
      const int n = std::stoi(a[0]);
      if (f == fields.end() || n < 0 || n >= int(f->arrows.size())) return fail(c, "no such painted arrow"), out;
      const ArrowGrab g{int(f - fields.begin()), n, a[1] == "tail" ? ArrowEnd::tail : ArrowEnd::head};
      auto at = frame.view->to_window(arrow_end(s.doc.project, g));
      if (!at) return fail(c, "the arrow is behind the camera"), out;
      drag(*at, *at + Eigen::Vector2f(number(a[2]), number(a[3])), a.size() > 4 && a[4] == "right" ? 1 : 0, 8);
    } else if (c.verb == "drag-slider") {
      // A Parameters slider found by its label: focusing its id (as keyboard navigation does)
      // makes ImGui record the slider's rectangle when the panel draws it next frame; the wheel
      // scrolls the panel until the slider shows; then a left drag from its middle to FRACTION of
      // its width, as a hand would.
      ImGuiWindow* w = ImGui::FindWindowByName("Parameters");
      if (!w) return fail(c, "no Parameters panel"), out;
      std::string label = a[1];
      for (size_t i = 2; i < a.size(); ++i) label += " " + a[i];
      const ImGuiID id = ImHashStr(label.c_str(), 0, w->ID);  // the panel draws its sliders at its root id
      const ImGuiContext& g = *ImGui::GetCurrentContext();
      if (slider_probe_ == 0 || g.NavId != id) {
        if (slider_probe_ > 0) return fail(c, "no slider '" + label + "' in the Parameters panel"), out;
        ImGui::SetFocusID(id, w);
        slider_probe_ = 1;
        return out;
      }
      const ImRect r = ImGui::WindowRectRelToAbs(w, w->NavRectRel[0]);
      const ImVec2 lo = r.Min, hi = r.Max;
      const ImRect clip = w->InnerClipRect;
      if (lo.y < clip.Min.y || hi.y > clip.Max.y) {  // scrolled out of the panel: one wheel notch towards it
        if (++slider_probe_ > 60) return fail(c, "cannot scroll to the slider '" + label + "'"), out;
        InputFrame f;
        f.mouse = Eigen::Vector2f(clip.Min.x + 4.f, 0.5f * (clip.Min.y + clip.Max.y));
        f.wheel = hi.y > clip.Max.y ? -1.f : 1.f;
        input_.push_back(f);
        f.wheel = 0;
        input_.push_back(f);
        return out;
      }
      slider_probe_ = 0;
      const float frac = std::clamp(number(a[0]), 0.f, 1.f), y = 0.5f * (lo.y + hi.y);
      drag({0.5f * (lo.x + hi.x), y}, {lo.x + frac * (hi.x - lo.x), y}, 0, 8);
    } else if (c.verb == "wheel") {
      // The mouse moved to X Y, then the wheel turned STEPS notches there (positive: zoom in).
      InputFrame f;
      f.mouse = Eigen::Vector2f(number(a[0]), number(a[1]));
      input_.push_back(f);  // hover
      f.wheel = number(a[2]);
      input_.push_back(f);
      f.wheel = 0;
      input_.push_back(f);
    } else if (c.verb == "view-mode") {
      for (int m = 0; m < kViewModeCount; ++m)
        if (a[0] == view_mode_key(ViewMode(m))) out.push_back(set_view_mode(ViewMode(m)));
    } else if (c.verb == "fly") {
      std::string keys = a[4];
      const bool shift = keys.rfind("shift+", 0) == 0;
      if (shift) keys = keys.substr(6);
      std::vector<int> codes;
      for (char k : keys)
        if (k != '-') codes.push_back(std::toupper(static_cast<unsigned char>(k)));
      fly({number(a[0]), number(a[1])}, {number(a[2]), number(a[3])}, codes, shift, std::max(1, std::stoi(a[5])));
    } else if (c.verb == "key" || c.verb == "undo" || c.verb == "redo") {
      std::string chord = c.verb == "undo" ? "ctrl+z" : c.verb == "redo" ? "ctrl+shift+z" : a[0];
      bool ctrl = false, shift = false;
      for (size_t plus; (plus = chord.find('+')) != std::string::npos; chord = chord.substr(plus + 1)) {
        const std::string mod = chord.substr(0, plus);
        ctrl |= mod == "ctrl", shift |= mod == "shift";
      }
      int code = -1;
      if (chord.size() == 1) code = std::toupper(static_cast<unsigned char>(chord[0]));
      else if (chord == "space") code = ' ';
      else if (chord == "delete") code = ImGui::GetKeyIndex(ImGuiKey_Delete);
      if (code < 0) return fail(c, "unknown key '" + chord + "'"), out;
      key(code, ctrl, shift);
    } else if (c.verb == "wait") {
      wait_frames_ = std::max(0, std::stoi(a[0]));
    } else if (c.verb == "frame") {
      ui.playing = false;
      ui.frame = std::stoi(a[0]);
      ui.play_time = -1;  // the editor re-derives the time from the frame
    } else if (c.verb == "tool") {
      if (a[0] != "arrows" && a[0] != "stroke" && a[0] != "brush" && a[0] != "none")
        return fail(c, "expected arrows, stroke, brush or none"), out;
      ui.arrow_tool = a[0] == "arrows" || a[0] == "stroke";
      if (ui.arrow_tool) ui.arrows.stroke = a[0] == "stroke";
      ui.brush.on = a[0] == "brush";
    } else if (c.verb == "spacing") {
      ui.arrows.spacing = std::clamp(number(a[0]), kArrowSpacingMin, kArrowSpacingMax);
    } else if (c.verb == "play") {
      ui.playing = true;
    } else if (c.verb == "pause") {
      ui.playing = false;
    } else if (c.verb == "screenshot") {
      // Two frames first, so the panels and the picture show the state the commands before made.
      if (shot_countdown_ < 0) shot_countdown_ = 2;
      if (shot_countdown_ > 0) {
        --shot_countdown_;
        return out;
      }
      shot_countdown_ = -1;
      screenshot_ = fs::path(a[0]);
    } else if (c.verb == "save") {
      out.push_back(a.empty() ? save() : save_as(a[0]));
    } else if (c.verb == "quit") {
      (s.dirty() ? ui.confirm_quit : ui.quit) = true;
    } else if (c.verb == "quit!") {
      ui.quit = true;
    } else if (c.verb == "repeat") {
      repeats_.try_emplace(next_, Repeat{0, now});  // a fresh entry unless a pass is under way
    } else if (c.verb == "end") {
      Repeat& r = repeats_[c.partner];
      const RepeatSpec spec = *repeat_spec(commands_[c.partner].args[0]);
      ++r.passes;
      const bool again = spec.count > 0 ? r.passes < spec.count
                                        : std::chrono::duration<double>(now - r.start).count() < spec.seconds;
      if (again) {
        next_ = c.partner + 1;
        return out;  // at least a frame a pass, so an empty block cannot spin inside one frame
      }
      repeats_.erase(c.partner);
    } else if (c.verb == "mark") {
      // A line for scripts/soak.sh: the session's time and frames, and the median frame time since
      // the last mark (a growing frame time shows as growing medians of the same block).
      std::vector<float> ms = frame_ms_;
      float median = 0;
      if (!ms.empty()) {
        std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
        median = ms[ms.size() / 2];
      }
      std::printf("cinesplat: mark %s: %.1f s, frame %ld, median frame %.2f ms over %zu frames\n", a[0].c_str(),
                  std::chrono::duration<double>(now - session_start_).count(), frames_, median, frame_ms_.size());
      std::fflush(stdout);
      frame_ms_.clear();
    }
    ++next_;
    if (!out.empty() && c.verb != "set") break;  // actions that add refer to the state after them: one a frame
  }
  return out;
}

}  // namespace cine::ui
