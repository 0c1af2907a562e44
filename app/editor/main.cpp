// cinesplat: the interactive editor (GLFW window + Dear ImGui) over the same core as the CLI.
//   cinesplat [SCENE.ply] [--up x,y,z] [--open-dataset DIR [--downscale N] [--iterations N]]
//             [--screenshot out.png [--frames N]]
// Shows the scene with the GPU splat renderer; drag to rotate, wheel to zoom. The Open-dataset
// panel (or --open-dataset, which starts it at once) reconstructs a scene from posed images on a
// worker thread while the viewer shows it forming. --screenshot renders N frames (default 5; after a
// started reconstruction has finished), saves the window's framebuffer (scene + panels) and exits,
// for checks under Xvfb.
#include <glad/gl.h>
// glad first: it provides the GL declarations GLFW would otherwise pull from the system.
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>

#include "cine/default_view.h"
#include "cine/gpu/gl_context.h"
#include "cine/gpu/splat_renderer.h"
#include "cine/image.h"
#include "cine/io/splat_io.h"
#include "cine/recon/training_job.h"
#include "cine/ui/orbit_controls.h"
#include "cine/ui/reconstruct_panel.h"
#include "cine/ui/viewer_panels.h"

namespace {

struct EditorArgs {
  std::string scene, screenshot, dataset;
  int frames = 5, downscale = 4, iterations = 3000;
  Eigen::Vector3f up = Eigen::Vector3f::UnitZ();
};

constexpr const char* kUsage =
    "cinesplat [SCENE.ply] [--up x,y,z] [--open-dataset DIR [--downscale N] [--iterations N]] "
    "[--screenshot out.png [--frames N]]";

int usage(const char* why) {
  std::fprintf(stderr,
               "cinesplat: error: %s\nusage: %s\n",
               why, kUsage);
  return 2;
}

std::optional<EditorArgs> parse_args(int argc, char** argv, int& exit_code) {
  EditorArgs a;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&](const char* name) -> const char* {
      if (i + 1 >= argc) {
        exit_code = usage((std::string(name) + " needs a value").c_str());
        return nullptr;
      }
      return argv[++i];
    };
    if (arg == "--screenshot") {
      const char* v = value("--screenshot");
      if (!v) return std::nullopt;
      a.screenshot = v;
    } else if (arg == "--frames" || arg == "--downscale" || arg == "--iterations") {
      const char* v = value(arg.c_str());
      if (!v) return std::nullopt;
      char* end = nullptr;
      const long n = std::strtol(v, &end, 10);
      const long most = arg == "--downscale" ? 64 : 1000000;
      if (*end || n < 1 || n > most) {
        exit_code = usage((arg + ": expected a count 1.." + std::to_string(most)).c_str());
        return std::nullopt;
      }
      (arg == "--frames" ? a.frames : arg == "--downscale" ? a.downscale : a.iterations) = int(n);
    } else if (arg == "--open-dataset") {
      const char* v = value("--open-dataset");
      if (!v) return std::nullopt;
      a.dataset = v;
    } else if (arg == "--up") {
      const char* v = value("--up");
      if (!v) return std::nullopt;
      float x, y, z;
      char extra;
      if (std::sscanf(v, "%f,%f,%f%c", &x, &y, &z, &extra) != 3 || Eigen::Vector3f(x, y, z).norm() < 1e-9f) {
        exit_code = usage("--up: expected x,y,z (not zero)");
        return std::nullopt;
      }
      a.up = Eigen::Vector3f(x, y, z).normalized();
    } else if (arg == "-h" || arg == "--help") {
      std::printf("usage: %s\n", kUsage);
      exit_code = 0;
      return std::nullopt;
    } else if (!arg.empty() && arg[0] == '-') {
      exit_code = usage(("unknown option " + arg).c_str());
      return std::nullopt;
    } else if (a.scene.empty()) {
      a.scene = arg;
    } else {
      exit_code = usage("more than one scene given");
      return std::nullopt;
    }
  }
  return a;
}

// Copies the renderer's output texture (row 0 = top) to the window, flipped to GL's bottom-up rows.
class Presenter {
 public:
  ~Presenter() {
    if (fbo_) glDeleteFramebuffers(1, &fbo_);
  }
  void present(GLuint texture, int w, int h) {
    if (!fbo_) glCreateFramebuffers(1, &fbo_);
    if (texture != attached_) {
      glNamedFramebufferTexture(fbo_, GL_COLOR_ATTACHMENT0, texture, 0);
      attached_ = texture;
    }
    glBlitNamedFramebuffer(fbo_, 0, 0, 0, w, h, 0, h, w, 0, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }

 private:
  GLuint fbo_ = 0, attached_ = 0;
};

// Everything a splat render depends on, to skip renders of an unchanged view.
using RenderKey = std::array<float, 16>;
RenderKey render_key(int w, int h, const cine::OrbitCamera& o, const Eigen::Vector3f& background, int scene_generation) {
  return {float(w), float(h), o.target.x(), o.target.y(), o.target.z(), o.up.x(), o.up.y(), o.up.z(), o.distance,
          o.azimuth_deg, o.elevation_deg, o.fov_y_deg, background.x(), background.y(), background.z(),
          float(scene_generation)};
}

cine::Status save_back_buffer(const std::string& path, int w, int h) {
  std::vector<uint8_t> rgb(size_t(w) * h * 3);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, rgb.data());
  cine::Image img(w, h, 3);
  for (int y = 0; y < h; ++y)  // GL rows are bottom-up
    for (int x = 0; x < w * 3; ++x) img.pixels[size_t(y) * w * 3 + x] = rgb[size_t(h - 1 - y) * w * 3 + x] / 255.f;
  return cine::write_png(path, img);
}

}  // namespace

int main(int argc, char** argv) {
  int exit_code = 0;
  auto parsed = parse_args(argc, argv, exit_code);
  if (!parsed) return exit_code;
  const EditorArgs& args = *parsed;

  cine::SplatScene scene;
  if (!args.scene.empty()) {
    auto loaded = cine::read_splat_file(args.scene);
    if (!loaded) {
      std::fprintf(stderr, "cinesplat: error: %s\n", loaded.message().c_str());
      return 1;
    }
    scene = std::move(*loaded);
  }

  cine::gpu::WindowOptions wo;
  wo.title = args.scene.empty() ? "cinesplat" : "cinesplat - " + args.scene;
  wo.vsync = args.screenshot.empty();
  auto window = cine::gpu::create_window_gl_context(wo);
  if (!window) {
    std::fprintf(stderr, "cinesplat: error: %s\n", window.message().c_str());
    return 1;
  }
  auto& ctx = **window;
  auto renderer = cine::gpu::SplatRenderer::create();
  if (!renderer) {
    std::fprintf(stderr, "cinesplat: error: %s\n", renderer.message().c_str());
    return 1;
  }
  if (auto st = (*renderer)->set_scene(scene); !st) {
    std::fprintf(stderr, "cinesplat: error: %s\n", st.message().c_str());
    return 1;
  }

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini next to the user's files
  ImGui_ImplGlfw_InitForOpenGL(ctx.window(), true);
  ImGui_ImplOpenGL3_Init("#version 450");

  int fb_w = 0, fb_h = 0;
  glfwGetFramebufferSize(ctx.window(), &fb_w, &fb_h);
  auto framing = [&](const cine::SplatScene& s) {
    const cine::Aabb box = s.size() ? cine::robust_bounds(s) : cine::Aabb{};
    return cine::OrbitCamera::framing(box, std::max(fb_w, 1), std::max(fb_h, 1), 40.f, args.up);
  };
  cine::OrbitCamera home = framing(scene);
  cine::OrbitCamera orbit = home;
  cine::ui::ViewSettings view;
  cine::ui::SceneInfo info = cine::ui::describe_scene(args.scene, scene, ctx.info().renderer);
  Presenter presenter;

  // Open dataset: the form, the running reconstruction and whether its first scene has been framed.
  cine::ui::ReconstructForm form;
  form.downscale = args.downscale, form.iterations = args.iterations;
  std::unique_ptr<cine::recon::TrainingJob> job;
  std::string form_error;
  bool job_framed = false;
  int scene_generation = 0;  // bumped when the viewed scene is replaced
  RenderKey last_render{};
  auto start_job = [&] {
    auto options = cine::ui::reconstruct_options(form);
    form_error = options ? "" : options.message();
    if (!options) return;
    job = std::make_unique<cine::recon::TrainingJob>(std::move(*options), cine::ui::output_path(form));
    job_framed = false;
  };
  if (!args.dataset.empty()) {
    form.dataset = args.dataset;
    start_job();
  }

  int frame = 0;
  while (!ctx.should_close()) {
    glfwPollEvents();
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    const ImGuiIO& io = ImGui::GetIO();
    if (!io.WantCaptureMouse) {
      cine::ui::OrbitInput input;
      if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
        input.drag_dx = io.MouseDelta.x;
        input.drag_dy = io.MouseDelta.y;
      }
      input.wheel = io.MouseWheel;
      cine::ui::apply_orbit_input(orbit, input);
    }
    cine::ui::scene_panel(info, io.Framerate);
    cine::ui::view_panel(view, orbit, home);
    const cine::recon::TrainingProgress progress = job ? job->progress() : cine::recon::TrainingProgress{};
    switch (cine::ui::reconstruct_panel(form, job ? &progress : nullptr, form_error)) {
      case cine::ui::ReconstructAction::start: start_job(); break;
      case cine::ui::ReconstructAction::cancel: job->cancel(); break;
      case cine::ui::ReconstructAction::none: break;
    }
    ImGui::Render();
    // The reconstruction's newest scene replaces the viewed one; the first is framed.
    if (job) {
      if (auto snapshot = job->take_snapshot()) {
        if (auto st = (*renderer)->set_scene(*snapshot); !st) {
          std::fprintf(stderr, "cinesplat: error: %s\n", st.message().c_str());
          return 1;
        }
        info = cine::ui::describe_scene(job->output().string(), *snapshot, ctx.info().renderer);
        ++scene_generation;
        if (!job_framed) {  // the first scene: framed, on the background it was trained on
          home = framing(*snapshot), orbit = home, job_framed = true;
          view.background = job->progress().background;
        }
      }
    }

    glfwGetFramebufferSize(ctx.window(), &fb_w, &fb_h);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, fb_w, fb_h);
    glClearColor(view.background.x(), view.background.y(), view.background.z(), 1.f);
    glClear(GL_COLOR_BUFFER_BIT);
    if (fb_w > 0 && fb_h > 0) {
      // Re-render only when the view or the scene changed: on the software rasterizer a render per
      // frame would take the CPU from a running reconstruction.
      const RenderKey key = render_key(fb_w, fb_h, orbit, view.background, scene_generation);
      if (key != last_render) {
        cine::gpu::RenderSettings settings;
        settings.background = view.background;
        if (auto st = (*renderer)->render(orbit.camera(fb_w, fb_h), settings); !st) {
          std::fprintf(stderr, "cinesplat: error: %s\n", st.message().c_str());
          return 1;
        }
        last_render = key;
      }
      presenter.present((*renderer)->output_texture(), fb_w, fb_h);
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, fb_w, fb_h);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    // A screenshot waits for a started reconstruction to finish, then counts its frames (polling
    // at ~20 Hz meanwhile: screenshot mode has no vsync to pace it).
    const bool waiting = job && !progress.finished();
    if (!waiting) ++frame;
    else if (!args.screenshot.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (!args.screenshot.empty() && frame >= args.frames) {
      glFinish();
      auto st = save_back_buffer(args.screenshot, fb_w, fb_h);
      if (!st) {
        std::fprintf(stderr, "cinesplat: error: %s\n", st.message().c_str());
        exit_code = 1;
      } else {
        std::printf("cinesplat: %s: %dx%d after %d frames\n", args.screenshot.c_str(), fb_w, fb_h, frame);
      }
      break;
    }
    ctx.swap_buffers();
  }
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  renderer->reset();  // GL objects go before the context
  return exit_code;
}
