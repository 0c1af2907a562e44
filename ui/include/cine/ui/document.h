#pragma once
// Documents: opening a scene or a project, saving (atomic, through write_project), recent files,
// autosave to a side file and its recovery. Each is an Action (cine/ui/editor_state.h) or a plain
// function; a file that does not load leaves the state as it was, with the loader's message.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cine/ui/editor_state.h"

namespace cine::ui {

// *.cine.json (or any *.json): a project; anything else is read as a splat scene.
bool is_project_path(const std::filesystem::path& path);

// Opens a project, or a scene as a new untitled project on it (default physics, no fields).
Action open_path(std::filesystem::path path);
// Frames the camera on the scene (the view F returns to) with `up` as the up axis.
void frame_scene(EditorState& s, const Eigen::Vector3f& up);
// Writes the project to `path` (atomically), with the scene path made relative to its folder.
Action save_as(std::filesystem::path path);
// save_as(state.path); an untitled document gets a message asking for a path instead.
Action save();

// The side file autosave writes: <project>.autosave, or untitled.autosave.cine.json in the user's
// cache folder for an untitled document.
std::filesystem::path autosave_path(const EditorState& s);
std::filesystem::path untitled_autosave_path();
Status write_autosave(const EditorState& s);
void remove_autosave(const EditorState& s);
// An autosave newer than the project it belongs to (left by a crash), if any.
std::optional<std::filesystem::path> recovery_file(const std::filesystem::path& project_path);
// Replaces the document's content by the autosave's (one undo step; the document stays unsaved).
Action recover(std::filesystem::path autosave);

// Recent files, newest first, one path a line in `list_file` (default: recent_files_path()).
std::filesystem::path recent_files_path();
std::vector<std::string> read_recent(const std::filesystem::path& list_file);
void add_recent(const std::filesystem::path& list_file, const std::filesystem::path& opened, size_t keep = 10);

}  // namespace cine::ui
