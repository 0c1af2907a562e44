#pragma once
// The editor's own settings, per user rather than per project: the tools' sizes are about the
// hand and the screen (window pixels), not the scene, so they follow the artist from project to
// project. Kept in $XDG_CONFIG_HOME/cinesplat/editor.json (else ~/.config/cinesplat/editor.json),
// beside the recent-files list, written atomically when a value changed.
#include <filesystem>

#include "cine/result.h"

namespace cine::ui {

struct EditorSettings {
  float brush_radius = 24.f;   // the freeze brush's radius, window pixels
  float arrow_spacing = 40.f;  // the arrow stroke's spacing, window pixels
  bool operator==(const EditorSettings&) const = default;
};

// The settings file's path; empty when neither XDG_CONFIG_HOME nor HOME is set.
std::filesystem::path editor_settings_path();
// The settings in `file`: defaults for a missing file and for keys it lacks; a value out of its
// range is clamped into it; a file that does not parse is an error naming it (the editor then
// keeps the defaults and says so).
Result<EditorSettings> read_editor_settings(const std::filesystem::path& file);
// Writes the settings atomically (cine/atomic_file.h), creating the folder.
Status write_editor_settings(const std::filesystem::path& file, const EditorSettings& settings);

}  // namespace cine::ui
