#pragma once
// The CLI's face of the core pipeline (cine/project/cinemagraph.h): runs a project with the model
// summary and a progress line on stderr.
#include <filesystem>

#include "cine/project/cinemagraph.h"

namespace cine::cli {

// A set `cancel` flag (Ctrl-C) stops the simulation with an error ending in "cancelled".
Result<Cinemagraph> run_project_verbose(const std::filesystem::path& project_path, int frames_override,
                                        const std::atomic<bool>* cancel = nullptr);

}  // namespace cine::cli
