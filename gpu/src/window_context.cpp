// The editor's context: a GLFW window with OpenGL 4.5 core.
#include <glad/gl.h>
// glad first: it provides the GL declarations GLFW would otherwise take from the system.
#include <GLFW/glfw3.h>

#include "cine/gpu/gl_context.h"

namespace cine::gpu {

WindowGlContext::~WindowGlContext() {
  if (window_) glfwDestroyWindow(window_);
  glfwTerminate();
}

void WindowGlContext::make_current() { glfwMakeContextCurrent(window_); }
void WindowGlContext::swap_buffers() { glfwSwapBuffers(window_); }
bool WindowGlContext::should_close() const { return glfwWindowShouldClose(window_); }

Result<std::unique_ptr<WindowGlContext>> create_window_gl_context(const WindowOptions& options) {
  if (!glfwInit()) {
    const char* why = nullptr;
    glfwGetError(&why);
    return fail("cannot open a window: GLFW cannot initialise (is a display available? DISPLAY / WAYLAND_DISPLAY): ",
                why ? why : "unknown reason");
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_VISIBLE, options.visible ? GLFW_TRUE : GLFW_FALSE);
  std::unique_ptr<WindowGlContext> ctx(new WindowGlContext());
  ctx->window_ = glfwCreateWindow(options.width, options.height, options.title.c_str(), nullptr, nullptr);
  if (!ctx->window_) {
    const char* why = nullptr;
    glfwGetError(&why);
    return fail("cannot create a window with OpenGL 4.5 core: ", why ? why : "unknown reason");
  }
  ctx->make_current();
  glfwSwapInterval(options.vsync ? 1 : 0);
  ctx->info_.platform = "GLFW";
  Status s = load_gl_and_check_version(glfwGetProcAddress, ctx->info_);
  if (!s) return fail("window: ", s.message());
  return ctx;
}

}  // namespace cine::gpu
