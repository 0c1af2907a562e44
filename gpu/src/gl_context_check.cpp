// Loading the GL entry points and checking the version: common to the EGL and GLFW contexts.
#include <glad/gl.h>

#include "cine/gpu/gl_context.h"

namespace cine::gpu {

Status load_gl_and_check_version(GlProcLoader load, GlInfo& info) {
  const int glad_version = gladLoadGL(reinterpret_cast<GLADloadfunc>(load));
  if (!glad_version || !glGetString) return fail("cannot load the OpenGL functions of the context");
  glGetIntegerv(GL_MAJOR_VERSION, &info.major);
  glGetIntegerv(GL_MINOR_VERSION, &info.minor);
  auto str = [](GLenum name) {
    const GLubyte* s = glGetString(name);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  info.version = str(GL_VERSION);
  info.renderer = str(GL_RENDERER);
  info.vendor = str(GL_VENDOR);
  if (info.major < 4 || (info.major == 4 && info.minor < 5))
    return fail("OpenGL 4.5 core is needed, but the driver (", info.renderer, ") offers only ", info.version);
  return ok_status();
}

}  // namespace cine::gpu
