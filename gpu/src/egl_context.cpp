// Headless OpenGL 4.5 core through EGL, loaded at run time so that a missing libEGL is an error
// message, not a binary that cannot start.
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <dlfcn.h>

#include <cstring>
#include <vector>

#include "cine/gpu/gl_context.h"

namespace cine::gpu {
namespace {

struct Egl {
  void* lib = nullptr;
  PFNEGLGETPROCADDRESSPROC GetProcAddress = nullptr;
  PFNEGLGETDISPLAYPROC GetDisplay = nullptr;
  PFNEGLINITIALIZEPROC Initialize = nullptr;
  PFNEGLTERMINATEPROC Terminate = nullptr;
  PFNEGLQUERYSTRINGPROC QueryString = nullptr;
  PFNEGLBINDAPIPROC BindAPI = nullptr;
  PFNEGLCHOOSECONFIGPROC ChooseConfig = nullptr;
  PFNEGLCREATECONTEXTPROC CreateContext = nullptr;
  PFNEGLDESTROYCONTEXTPROC DestroyContext = nullptr;
  PFNEGLMAKECURRENTPROC MakeCurrent = nullptr;
  PFNEGLGETERRORPROC GetError = nullptr;
  PFNEGLGETPLATFORMDISPLAYEXTPROC GetPlatformDisplayEXT = nullptr;
  PFNEGLQUERYDEVICESEXTPROC QueryDevicesEXT = nullptr;
};

// Loaded once per process and never unloaded (drivers do not like being unloaded).
Result<const Egl*> egl() {
  static Egl e;
  static std::string error;
  static bool tried = false;
  if (!tried) {
    tried = true;
    e.lib = dlopen("libEGL.so.1", RTLD_NOW | RTLD_LOCAL);
    if (!e.lib) e.lib = dlopen("libEGL.so", RTLD_NOW | RTLD_LOCAL);
    if (!e.lib) {
      error = std::string("libEGL is missing (install libegl1 and a driver such as libegl-mesa0): ") + dlerror();
    } else {
      auto sym = [&](auto& fn, const char* name) {
        fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(dlsym(e.lib, name));
        if (!fn && error.empty()) error = std::string("libEGL lacks ") + name;
      };
      sym(e.GetProcAddress, "eglGetProcAddress");
      sym(e.GetDisplay, "eglGetDisplay");
      sym(e.Initialize, "eglInitialize");
      sym(e.Terminate, "eglTerminate");
      sym(e.QueryString, "eglQueryString");
      sym(e.BindAPI, "eglBindAPI");
      sym(e.ChooseConfig, "eglChooseConfig");
      sym(e.CreateContext, "eglCreateContext");
      sym(e.DestroyContext, "eglDestroyContext");
      sym(e.MakeCurrent, "eglMakeCurrent");
      sym(e.GetError, "eglGetError");
      if (error.empty()) {
        e.GetPlatformDisplayEXT =
            reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(e.GetProcAddress("eglGetPlatformDisplayEXT"));
        e.QueryDevicesEXT = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(e.GetProcAddress("eglQueryDevicesEXT"));
      }
    }
  }
  if (!error.empty()) return fail(error);
  return &e;
}

bool has_extension(const char* list, const char* name) {
  if (!list) return false;
  const size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

std::string egl_error_name(EGLint code) {
  switch (code) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    default: return "EGL error " + std::to_string(code);
  }
}

const Egl* g_egl = nullptr;
void (*egl_proc(const char* name))() { return g_egl->GetProcAddress(name); }

class EglContext final : public GlContext {
 public:
  EglContext(const Egl* e, EGLDisplay d, EGLContext c) : e_(e), display_(d), context_(c) {}
  ~EglContext() override {
    e_->MakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    e_->DestroyContext(display_, context_);
    // The display is left initialised: EGL displays are shared per process, and terminating one
    // would pull it from under other contexts on the same display.
  }
  void make_current() override { e_->MakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_); }
  GlInfo& mutable_info() { return info_; }

 private:
  const Egl* e_;
  EGLDisplay display_;
  EGLContext context_;
};

struct Candidate {
  EGLDisplay display;
  std::string name;
};

std::vector<Candidate> candidate_displays(const Egl& e) {
  std::vector<Candidate> out;
  const char* client = e.QueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (e.GetPlatformDisplayEXT && has_extension(client, "EGL_MESA_platform_surfaceless"))
    out.push_back({e.GetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr),
                   "EGL surfaceless"});
  if (e.GetPlatformDisplayEXT && e.QueryDevicesEXT && has_extension(client, "EGL_EXT_platform_device")) {
    EGLDeviceEXT devices[16];
    EGLint count = 0;
    if (e.QueryDevicesEXT(16, devices, &count))
      for (EGLint i = 0; i < count; ++i)
        out.push_back({e.GetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr),
                       "EGL device " + std::to_string(i)});
  }
  out.push_back({e.GetDisplay(EGL_DEFAULT_DISPLAY), "EGL default"});
  return out;
}

// A 4.5 core context without surface on an initialised display, or why not.
Result<EGLContext> create_context(const Egl& e, EGLDisplay d) {
  const char* ext = e.QueryString(d, EGL_EXTENSIONS);
  if (!has_extension(ext, "EGL_KHR_surfaceless_context"))
    return fail("the display lacks EGL_KHR_surfaceless_context");
  if (!e.BindAPI(EGL_OPENGL_API)) return fail("the display has no desktop OpenGL (eglBindAPI failed)");
  EGLConfig config = EGL_NO_CONFIG_KHR;
  if (!has_extension(ext, "EGL_KHR_no_config_context")) {
    const EGLint want[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_NONE};
    EGLint n = 0;
    if (!e.ChooseConfig(d, want, &config, 1, &n) || n < 1) return fail("no EGL config for desktop OpenGL");
  }
  const EGLint attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 5,
                            EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  EGLContext c = e.CreateContext(d, config, EGL_NO_CONTEXT, attribs);
  if (c != EGL_NO_CONTEXT) return c;
  const std::string why = egl_error_name(e.GetError());
  // Find out what the driver does offer, to say so.
  const EGLint any[] = {EGL_NONE};
  EGLContext fallback = e.CreateContext(d, config, EGL_NO_CONTEXT, any);
  std::string offered = "nothing";
  if (fallback != EGL_NO_CONTEXT && e.MakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, fallback)) {
    using GetString = const unsigned char* (*)(unsigned);
    auto get = reinterpret_cast<GetString>(e.GetProcAddress("glGetString"));
    const unsigned char* v = get ? get(0x1F02 /* GL_VERSION */) : nullptr;
    offered = v ? std::string("OpenGL ") + reinterpret_cast<const char*>(v) : "an unknown version";
    e.MakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }
  if (fallback != EGL_NO_CONTEXT) e.DestroyContext(d, fallback);
  return fail("no OpenGL 4.5 core context (", why, "); the driver offers ", offered);
}

}  // namespace

Result<std::unique_ptr<GlContext>> create_headless_gl_context() {
  auto loaded = egl();
  if (!loaded) return fail("headless OpenGL: ", loaded.message());
  const Egl& e = **loaded;
  std::string tried;
  for (const Candidate& cand : candidate_displays(e)) {
    if (cand.display == EGL_NO_DISPLAY) {
      tried += (tried.empty() ? "" : "; ") + cand.name + ": no display";
      continue;
    }
    EGLint major = 0, minor = 0;
    if (!e.Initialize(cand.display, &major, &minor)) {
      tried += (tried.empty() ? "" : "; ") + cand.name + ": eglInitialize failed (" + egl_error_name(e.GetError()) + ")";
      continue;
    }
    auto ctx = create_context(e, cand.display);
    if (!ctx) {
      tried += (tried.empty() ? "" : "; ") + cand.name + ": " + ctx.message();
      continue;
    }
    auto out = std::make_unique<EglContext>(&e, cand.display, *ctx);
    out->make_current();
    g_egl = &e;
    out->mutable_info().platform = cand.name;
    Status s = load_gl_and_check_version(egl_proc, out->mutable_info());
    if (!s) {
      tried += (tried.empty() ? "" : "; ") + cand.name + ": " + s.message();
      continue;
    }
    return std::unique_ptr<GlContext>(std::move(out));
  }
  return fail("headless OpenGL: no usable EGL display (", tried, ")");
}

}  // namespace cine::gpu
