#pragma once
// An OpenGL 4.5 core context, made current on the calling thread, with the glad loader initialised.
// Two implementations: EGL headless (tests, the CLI; no display needed) and a GLFW window (the
// editor). Failing to get one is a value, not a crash: the message says which step failed (no
// libEGL, no EGL display, no 4.5 core context, the version the driver offers), so callers can fall
// back to the CPU reference renderer with a notice.
#include <memory>
#include <string>

#include "cine/result.h"

struct GLFWwindow;

namespace cine::gpu {

struct GlInfo {
  int major = 0, minor = 0;  // GL_MAJOR_VERSION / GL_MINOR_VERSION
  std::string version;       // GL_VERSION, e.g. "4.5 (Core Profile) Mesa 22.3.6"
  std::string renderer;      // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string vendor;        // GL_VENDOR
  std::string platform;      // how it was made: "EGL surfaceless", "EGL device 0", "EGL default", "GLFW"
};

class GlContext {
 public:
  virtual ~GlContext() = default;
  // Makes this context current on the calling thread.
  virtual void make_current() = 0;
  const GlInfo& info() const { return info_; }

 protected:
  GlInfo info_;
};

// Headless: libEGL is loaded at run time (dlopen), so binaries run where it is absent. Tries the
// Mesa surfaceless platform, then EGL devices (EGL_EXT_device_enumeration), then the default display.
// The context has no surface (EGL_KHR_surfaceless_context): render into framebuffer objects.
Result<std::unique_ptr<GlContext>> create_headless_gl_context();

struct WindowOptions {
  int width = 1280, height = 800;  // screen coordinates
  std::string title = "cinesplat";
  bool visible = true;
  bool vsync = true;
};

// A GLFW window with a 4.5 core context (the editor). Needs a display (X11 / Wayland).
class WindowGlContext : public GlContext {
 public:
  ~WindowGlContext() override;
  void make_current() override;
  GLFWwindow* window() const { return window_; }
  void swap_buffers();
  bool should_close() const;

 private:
  friend Result<std::unique_ptr<WindowGlContext>> create_window_gl_context(const WindowOptions&);
  GLFWwindow* window_ = nullptr;
};

Result<std::unique_ptr<WindowGlContext>> create_window_gl_context(const WindowOptions& options = {});

// After a context is current: loads GL entry points through `load`, reads the version strings into
// info, and fails naming the version found if it is below 4.5. Shared by both implementations.
using GlProcLoader = void (*(*)(const char*))();
Status load_gl_and_check_version(GlProcLoader load, GlInfo& info);

}  // namespace cine::gpu
