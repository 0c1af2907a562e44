// cinesplat-cli render FILE --out img.png: one view of a splat scene.
// Camera: --transforms T.json --frame N | --look-at eye,target,up --fov DEG | a default 3/4 view.
// --renderer auto (default) picks the GPU renderer (headless EGL) unless GL is a software rasterizer
// or no OpenGL 4.5 context can be made, then the CPU reference (cine/gpu/frame_renderer.h);
// --depth always uses the CPU reference.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>
#include <vector>

#include "cine/dataset/dataset.h"
#include "cine/default_view.h"
#include "cine/log.h"
#include "cine/io/splat_io.h"
#include "cine/render/raster_cpu.h"
#include "command.h"
#include "cine/app/arg_parse.h"
#include "renderer_option.h"

namespace {
using cine::args::parse_numbers;
using cine::args::parse_size;

struct RenderArgs {
  std::string file, out, transforms, look_at, size, background = "0,0,0", depth_out, alpha_out, up = "0,0,1";
  int frame = 0;
  float fov = 40.f;
  cine::cli::RendererOption renderer;
};

// Depth as a grey PNG: near = white, far = dark, uncovered = black (expected depth / alpha).
cine::Image depth_visualisation(const cine::RenderResult& r) {
  cine::Image out(r.depth.width, r.depth.height, 1);
  float lo = INFINITY, hi = -INFINITY;
  for (size_t i = 0; i < r.depth.pixels.size(); ++i)
    if (r.alpha.pixels[i] > 0.5f) {
      const float d = r.depth.pixels[i] / r.alpha.pixels[i];
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
  if (!(hi > lo)) hi = lo + 1.f;
  for (size_t i = 0; i < out.pixels.size(); ++i) {
    const float a = r.alpha.pixels[i];
    if (a <= 0.f) continue;
    const float d = r.depth.pixels[i] / a;
    out.pixels[i] = a * (1.f - 0.85f * std::clamp((d - lo) / (hi - lo), 0.f, 1.f));
  }
  return out;
}

void run_render(const RenderArgs& args) {
  using cine::cli::report_error;
  auto scene = cine::read_splat_file(args.file);
  if (!scene) return report_error(scene.message());
  auto background = cine::args::parse_colour("--background", args.background);
  if (!background) return report_error(background.message());

  std::optional<std::pair<int, int>> size;
  if (!args.size.empty()) {
    auto s = parse_size(args.size);
    if (!s) return report_error(s.message());
    size = *s;
  }
  if (!args.transforms.empty() && !args.look_at.empty())
    return report_error("--transforms and --look-at both given: choose one camera");

  cine::Camera camera;
  if (!args.transforms.empty()) {
    auto cam = cine::transforms_frame_camera(args.transforms, args.frame, size ? size->first : 0, size ? size->second : 0);
    if (!cam) return report_error("--transforms: " + cam.message());
    camera = *cam;
  } else {
    const auto [w, h] = size.value_or(std::pair{800, 800});
    if (auto st = cine::args::check_fov("--fov", args.fov); !st) return report_error(st.message());
    if (!args.look_at.empty()) {
      auto v = parse_numbers("--look-at", args.look_at, 9);
      if (!v) return report_error(v.message());
      const Eigen::Vector3f eye((*v)[0], (*v)[1], (*v)[2]), target((*v)[3], (*v)[4], (*v)[5]), upv((*v)[6], (*v)[7], (*v)[8]);
      if ((target - eye).norm() < 1e-9f) return report_error("--look-at: eye and target are the same point");
      if (upv.norm() < 1e-9f) return report_error("--look-at: the up vector is zero");
      camera = cine::Camera::look_at(eye, target, upv, args.fov, w, h);
    } else {
      auto upv = cine::args::parse_direction("--up", args.up);
      if (!upv) return report_error(upv.message());
      camera = cine::three_quarter_view(cine::robust_bounds(*scene), w, h, args.fov, *upv);
    }
  }

  const auto t0 = std::chrono::steady_clock::now();
  if (!args.depth_out.empty()) {
    // Expected depth is computed by the CPU reference only.
    if (!args.renderer.cpu) cine::log::info("--depth: using the CPU reference renderer (the GPU renderer has no depth output)");
    cine::RenderOptions options;
    options.background = *background;
    const cine::RenderResult result = cine::render_cpu(*scene, camera, options);
    if (auto st = cine::write_png(args.out, result.color); !st) return report_error("--out: " + st.message());
    if (!args.alpha_out.empty())
      if (auto st = cine::write_png(args.alpha_out, result.alpha); !st) return report_error("--alpha: " + st.message());
    if (auto st = cine::write_png(args.depth_out, depth_visualisation(result)); !st) return report_error("--depth: " + st.message());
    cine::log::info(args.out + ": " + std::to_string(camera.width) + "x" + std::to_string(camera.height) + ", " +
                    std::to_string(result.visible_splats) + " of " + std::to_string(scene->size()) +
                    " Gaussians visible, " + std::to_string(int(std::lround(result.timings.total() * 1000))) +
                    " ms (cpu reference)");
    return;
  }
  auto choice = cine::cli::renderer_choice(args.renderer);
  if (!choice) return report_error(choice.message());
  auto renderer = cine::gpu::FrameRenderer::create(*choice);
  if (auto st = renderer->set_scene(*scene); !st) return report_error(st.message());
  const size_t gaussians = scene->size();
  if (renderer->is_gpu()) *scene = cine::SplatScene{};  // uploaded: its host copy would only add to the peak
  auto frame = renderer->render(camera, *background);
  if (!frame) return report_error(frame.message());
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (auto st = cine::write_png(args.out, frame->color); !st) return report_error("--out: " + st.message());
  if (!args.alpha_out.empty())
    if (auto st = cine::write_png(args.alpha_out, frame->alpha); !st) return report_error("--alpha: " + st.message());
  cine::log::info(args.out + ": " + std::to_string(camera.width) + "x" + std::to_string(camera.height) + ", " +
                  std::to_string(gaussians) + " Gaussians, " + std::to_string(int(std::lround(ms))) + " ms (" +
                  renderer->name() + ")");
}

const bool render_registered = cine::cli::register_command([](CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  auto* cmd = app.add_subcommand("render", "Render one view of a splat file to a PNG (GPU or CPU renderer, --renderer)");
  cmd->add_option("file", args->file, "Splat file (.ply, .spz, .splat, compressed .ply)")->required();
  cmd->add_option("--out,-o", args->out, "Output PNG (RGB)")->required();
  cmd->add_option("--transforms", args->transforms, "NeRF-synthetic or instant-ngp camera file (transforms*.json)");
  cmd->add_option("--frame", args->frame, "Frame index in --transforms (default 0)");
  cmd->add_option("--look-at", args->look_at, "Camera as eye,target,up (9 numbers, world units)");
  cmd->add_option("--fov", args->fov, "Vertical field of view in degrees for --look-at and the default view (default 40)");
  cmd->add_option("--size", args->size, "Image size WxH (default: the dataset's image size, else 800x800)");
  cmd->add_option("--up", args->up, "Up vector of the default 3/4 view (default 0,0,1)");
  cmd->add_option("--background", args->background, "Background colour r,g,b in [0,1] (default 0,0,0)");
  cmd->add_option("--depth", args->depth_out, "Also write expected depth as a grey PNG (near = bright)");
  cmd->add_option("--alpha", args->alpha_out, "Also write the accumulated opacity (1 - T) as a grey PNG");
  cine::cli::add_renderer_option(cmd, args->renderer);
  cmd->callback([args] { run_render(*args); });
});

}  // namespace
