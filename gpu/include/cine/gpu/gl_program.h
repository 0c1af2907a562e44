#pragma once
// Compiling and linking the embedded shaders (shaders/*), with the compiler log in the error.
// Needs a current GL context.
#include <string>
#include <string_view>

#include "cine/result.h"

namespace cine::gpu {

// A linked program name (GLuint) owned by the caller (glDeleteProgram).
// `defines` is inserted after the #version line ("#define X 1\n..."), for compile-time variants,
// after the 3DGS constants every shader gets (CINE_TILE_SIZE, CINE_MAX_ALPHA, ...: splat_constants_glsl).
Result<unsigned> compile_compute_program(std::string_view shader, const std::string& defines = {});
Result<unsigned> compile_render_program(std::string_view vertex_shader, std::string_view fragment_shader,
                                        const std::string& defines = {});

}  // namespace cine::gpu
