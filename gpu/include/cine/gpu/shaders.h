#pragma once
// GLSL sources from shaders/, embedded at build time by scripts/embed_shaders.cmake.
#include <string_view>

namespace cine::gpu {
// The text of shaders/<name> (e.g. "splat_project.comp"), or nullptr if no such shader was embedded.
const char* shader_source(std::string_view name);
}  // namespace cine::gpu
