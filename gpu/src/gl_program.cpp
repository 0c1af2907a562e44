#include "cine/gpu/gl_program.h"

#include <glad/gl.h>

#include <vector>

#include "cine/gpu/shaders.h"
#include "cine/render/splat_constants.h"

namespace cine::gpu {
namespace {

std::string with_defines(const char* text, const std::string& defines) {
  std::string src = text;
  if (defines.empty()) return src;
  const size_t eol = src.find('\n');  // the first line is #version
  src.insert(eol == std::string::npos ? src.size() : eol + 1, defines + "\n#line 2\n");
  return src;
}

Result<GLuint> compile(GLenum type, std::string_view name, const std::string& defines) {
  const char* text = shader_source(name);
  if (!text) return fail("shader ", std::string(name), " is not embedded (is it in shaders/?)");
  // Every shader sees the 3DGS constants as CINE_* defines (one copy, cine/render/splat_constants.h).
  const std::string src = with_defines(text, splat_constants_glsl() + defines);
  const GLuint sh = glCreateShader(type);
  const char* p = src.c_str();
  glShaderSource(sh, 1, &p, nullptr);
  glCompileShader(sh);
  GLint ok = 0;
  glGetShaderiv(sh, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    GLint len = 0;
    glGetShaderiv(sh, GL_INFO_LOG_LENGTH, &len);
    std::vector<char> log(size_t(std::max(len, 1)));
    glGetShaderInfoLog(sh, GLsizei(log.size()), nullptr, log.data());
    glDeleteShader(sh);
    return fail("shaders/", std::string(name), ": compile error: ", log.data());
  }
  return sh;
}

Result<GLuint> link(const std::vector<GLuint>& shaders, std::string_view name) {
  const GLuint prog = glCreateProgram();
  for (GLuint s : shaders) glAttachShader(prog, s);
  glLinkProgram(prog);
  for (GLuint s : shaders) glDeleteShader(s);
  GLint ok = 0;
  glGetProgramiv(prog, GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint len = 0;
    glGetProgramiv(prog, GL_INFO_LOG_LENGTH, &len);
    std::vector<char> log(size_t(std::max(len, 1)));
    glGetProgramInfoLog(prog, GLsizei(log.size()), nullptr, log.data());
    glDeleteProgram(prog);
    return fail("shaders/", std::string(name), ": link error: ", log.data());
  }
  return prog;
}

}  // namespace

Result<unsigned> compile_compute_program(std::string_view shader, const std::string& defines) {
  auto cs = compile(GL_COMPUTE_SHADER, shader, defines);
  if (!cs) return cs.error();
  auto p = link({*cs}, shader);
  if (!p) return p.error();
  return unsigned(*p);
}

Result<unsigned> compile_render_program(std::string_view vertex_shader, std::string_view fragment_shader,
                                        const std::string& defines) {
  auto vs = compile(GL_VERTEX_SHADER, vertex_shader, defines);
  if (!vs) return vs.error();
  auto fs = compile(GL_FRAGMENT_SHADER, fragment_shader, defines);
  if (!fs) {
    glDeleteShader(*vs);
    return fs.error();
  }
  auto p = link({*vs, *fs}, fragment_shader);
  if (!p) return p.error();
  return unsigned(*p);
}

}  // namespace cine::gpu
