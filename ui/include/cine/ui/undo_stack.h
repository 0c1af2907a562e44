#pragma once
// Undo by snapshots: the editor's document is plain data, so an edit is recorded by copying the
// state before it. Widgets commit when released (ImGui::IsItemDeactivatedAfterEdit), so one drag
// of a slider is one undo step.
#include <cstddef>
#include <utility>
#include <vector>

namespace cine::ui {

template <class State>
class UndoStack {
 public:
  explicit UndoStack(size_t limit = 256) : limit_(limit) {}

  // Records `before` as the state to return to, and clears the redo history.
  void commit(State before) {
    undo_.push_back(std::move(before));
    if (undo_.size() > limit_) undo_.erase(undo_.begin());
    redo_.clear();
  }
  bool can_undo() const { return !undo_.empty(); }
  bool can_redo() const { return !redo_.empty(); }
  size_t undo_count() const { return undo_.size(); }
  size_t redo_count() const { return redo_.size(); }
  // Swaps `current` with the previous state; returns false if there is none.
  bool undo(State& current) { return step(undo_, redo_, current); }
  bool redo(State& current) { return step(redo_, undo_, current); }

 private:
  static bool step(std::vector<State>& from, std::vector<State>& to, State& current) {
    if (from.empty()) return false;
    to.push_back(std::move(current));
    current = std::move(from.back());
    from.pop_back();
    return true;
  }
  size_t limit_;
  std::vector<State> undo_, redo_;
};

}  // namespace cine::ui
