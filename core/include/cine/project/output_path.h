#pragma once
// Where a project file may make cinesplat write. A project can come from a stranger, so the output
// paths it names (export.path, a PNG sequence folder) must stay inside the project's own folder:
// an absolute path, a ".." that climbs out, or a symlink that leads out is refused. A path the user
// gives themselves (--out on the command line, a file dialog in the editor) is not checked.
// Scene paths may point anywhere: they are only read.
#include <filesystem>
#include <string>

#include "cine/result.h"

namespace cine {

// `rel` (the value at JSON path `json_path` of the project file) resolved against the project's
// folder, or an error naming the file, the JSON path and where it would have led; `elsewhere` says
// how the user writes elsewhere (the CLI: on the command line; the editor: in the Export dialog).
Result<std::filesystem::path> project_output_path(const std::filesystem::path& project_path, const std::string& rel,
                                                  const std::string& json_path = "/export/path",
                                                  const std::string& elsewhere = "give the path on the command line");

}  // namespace cine
