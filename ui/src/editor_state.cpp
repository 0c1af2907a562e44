#include "cine/ui/editor_state.h"

namespace cine::ui {

const char* view_mode_name(ViewMode m) {
  switch (m) {
    case ViewMode::colour: return "Colour";
    case ViewMode::clusters: return "Clusters";
    case ViewMode::anchored: return "Anchored / frozen";
    case ViewMode::mass: return "Mass";
    case ViewMode::force: return "Force heat map";
    case ViewMode::motion: return "Motion";
    case ViewMode::glyphs: return "Force arrows";
  }
  return "?";
}

const char* view_mode_key(ViewMode m) {
  switch (m) {
    case ViewMode::colour: return "colour";
    case ViewMode::clusters: return "clusters";
    case ViewMode::anchored: return "anchored";
    case ViewMode::mass: return "mass";
    case ViewMode::force: return "force";
    case ViewMode::motion: return "motion";
    case ViewMode::glyphs: return "glyphs";
  }
  return "?";
}

void apply_actions(EditorState& s, const std::vector<Action>& actions) {
  for (const Action& a : actions)
    if (a.apply) a.apply(s);
}

Action edit(std::string label, std::function<void(Project&)> change, uint64_t gesture) {
  return {label, [label, change = std::move(change), gesture](EditorState& s) {
            const bool joins = gesture != 0 && gesture == s.open_gesture && s.history.can_undo();
            if (!joins) {
              s.history.commit(s.doc);
              s.undo_labels.push_back(label);
              s.redo_labels.clear();
              // The stack drops its oldest step past its limit; the labels follow.
              if (s.undo_labels.size() > s.history.undo_count())
                s.undo_labels.erase(s.undo_labels.begin(), s.undo_labels.end() - long(s.history.undo_count()));
            }
            change(s.doc.project);
            s.doc.revision = s.next_revision++;
            s.open_gesture = gesture;
            ++s.change_count;
          }};
}

nlohmann::json project_value(const Project& p, const std::string& pointer) {
  const nlohmann::json j = project_to_json(p);
  const nlohmann::json::json_pointer ptr(pointer);
  return j.contains(ptr) ? j.at(ptr) : nlohmann::json();
}

Result<Project> with_key(const Project& p, const std::string& pointer, const nlohmann::json& value) {
  nlohmann::json j = project_to_json(p);
  try {
    j[nlohmann::json::json_pointer(pointer)] = value;
  } catch (const nlohmann::json::exception& e) {
    return fail(pointer, ": not a project key (", e.what(), ")");
  }
  return project_from_json(j, "project");
}

Action set_key(const std::string& pointer, nlohmann::json value, uint64_t gesture) {
  return {"Set " + pointer, [pointer, value = std::move(value), gesture](EditorState& s) {
            auto changed = with_key(s.doc.project, pointer, value);
            if (!changed) {
              s.message = {changed.message(), true};
              return;
            }
            edit("Set " + pointer, [p = std::move(*changed)](Project& out) { out = p; }, gesture).apply(s);
          }};
}

Action end_gesture() {
  return {"", [](EditorState& s) { s.open_gesture = 0; }};
}

Action undo() {
  return {"Undo", [](EditorState& s) {
            if (!s.history.undo(s.doc)) return;
            s.redo_labels.push_back(s.undo_labels.back());
            s.undo_labels.pop_back();
            s.open_gesture = 0;
            ++s.change_count;
          }};
}

Action redo() {
  return {"Redo", [](EditorState& s) {
            if (!s.history.redo(s.doc)) return;
            s.undo_labels.push_back(s.redo_labels.back());
            s.redo_labels.pop_back();
            s.open_gesture = 0;
            ++s.change_count;
          }};
}

Action select(Selection sel) {
  return {"Select", [sel](EditorState& s) { s.doc.selection = sel; }};
}

Action show_message(std::string text, bool error) {
  return {"", [m = Message{std::move(text), error}](EditorState& s) { s.message = m; }};
}

std::string window_title(const EditorState& s) {
  std::string name = !s.path.empty() ? s.path.filename().string()
                     : s.has_document() ? "untitled (" + s.scene_path.filename().string() + ")"
                                        : "";
  if (name.empty()) return "cinesplat";
  return "cinesplat - " + name + (s.dirty() ? " *" : "");
}

}  // namespace cine::ui
