// cinesplat-cli orbit FILE --frames 48 --out orbit.mp4: a looping turntable of a static scene.
// Frame i looks from azimuth 45 + 360 i / N degrees (orbit_camera.h), so frame N would be frame 0
// again and is never rendered: the video loops without a repeated frame. Ctrl-C cancels (the
// encoder removes its temporary file; nothing is left under the output name).
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>

#include "cine/app/arg_parse.h"
#include "cine/default_view.h"
#include "cine/gpu/video_encoder.h"
#include "cine/log.h"
#include "cine/orbit_camera.h"
#include "cine/io/splat_io.h"
#include "command.h"
#include "interrupt.h"
#include "renderer_option.h"

namespace {

struct OrbitArgs {
  std::string file, out, size = "900x900", background = "0,0,0", up = "0,0,1";
  int frames = 48;
  double fps = 24;
  float fov = 40.f;
  cine::cli::RendererOption renderer;
};

void print_progress(const cine::gpu::VideoProgress& p) {
  if (cine::log::level() < cine::log::Level::info) return;
  const bool tty = ::isatty(2);
  std::fprintf(stderr, "%sorbit: frame %d/%d, %.1f s elapsed, ETA %.1f s%s", tty ? "\r" : "", p.frame, p.total,
               p.elapsed_s, p.eta_s, tty ? (p.frame == p.total ? "\n" : "") : "\n");
  std::fflush(stderr);
}

void run_orbit(const OrbitArgs& args) {
  using cine::cli::report_error;
  if (args.frames < 1 || args.frames > 100000) return report_error("--frames: expected 1..100000, found " + std::to_string(args.frames));
  if (!(args.fps > 0 && args.fps <= 1000)) return report_error("--fps: expected (0, 1000], found " + std::to_string(args.fps));
  if (auto st = cine::args::check_fov("--fov", args.fov); !st) return report_error(st.message());
  auto size = cine::args::parse_size(args.size);
  if (!size) return report_error(size.message());
  auto background = cine::args::parse_colour("--background", args.background);
  if (!background) return report_error(background.message());
  auto upv = cine::args::parse_direction("--up", args.up);
  if (!upv) return report_error(upv.message());
  auto format = cine::gpu::video_format_for_path(args.out);
  if (!format) return report_error("--out: " + format.message());
  auto scene = cine::read_splat_file(args.file);
  if (!scene) return report_error(scene.message());

  const auto [w, h] = *size;
  const cine::OrbitCamera orbit = cine::OrbitCamera::framing(cine::robust_bounds(*scene), w, h, args.fov, *upv);
  auto choice = cine::cli::renderer_choice(args.renderer);
  if (!choice) return report_error(choice.message());
  auto renderer = cine::gpu::FrameRenderer::create(*choice);
  if (auto st = renderer->set_scene(*scene); !st) return report_error(st.message());
  cine::log::info("orbit: " + std::to_string(args.frames) + " frames of " + std::to_string(w) + "x" + std::to_string(h) +
                  " (" + renderer->name() + ") -> " + args.out);

  const cine::cli::SigintScope sigint;
  cine::gpu::VideoOptions options;
  options.total_frames = args.frames;
  options.cancel_flag = sigint.flag();
  options.on_progress = print_progress;
  cine::gpu::VideoEncoder encoder;
  cine::Status st = encoder.open(args.out, *format, w, h, args.fps, options);
  for (int i = 0; st.ok() && i < args.frames; ++i) {
    auto frame = renderer->render(cine::turntable_camera(orbit, i, args.frames, w, h), *background);
    if (!frame) {
      st = frame.error();
      break;
    }
    st = encoder.add_frame(frame->color);  // checks the cancel flag
  }
  if (st.ok()) st = encoder.finish();
  encoder.cancel();  // no-op after a successful finish
  if (!st) {
    if (sigint.interrupted()) {
      std::fprintf(stderr, "\n");
      report_error("orbit cancelled; nothing written to " + args.out);
      cine::cli::set_exit_code(sigint.exit_code());
      return;
    }
    return report_error(st.message());
  }
  cine::log::info("orbit: wrote " + args.out);
}

const bool orbit_registered = cine::cli::register_command([](CLI::App& app) {
  auto args = std::make_shared<OrbitArgs>();
  auto* cmd = app.add_subcommand("orbit", "Render a looping turntable video around a splat scene");
  cmd->add_option("file", args->file, "Splat file (.ply, .spz, .splat, compressed .ply)")->required();
  cmd->add_option("--out,-o", args->out, "Output: .mp4 (H.264), .gif, .webm (VP9), or a folder for PNG frames")->required();
  cmd->add_option("--frames", args->frames, "Frames in one turn (default 48)");
  cmd->add_option("--size", args->size, "Frame size WxH (default 900x900)");
  cmd->add_option("--fps", args->fps, "Frames per second (default 24)");
  cmd->add_option("--fov", args->fov, "Vertical field of view in degrees (default 40)");
  cmd->add_option("--up", args->up, "Up vector: the turntable axis (default 0,0,1)");
  cmd->add_option("--background", args->background, "Background colour r,g,b in [0,1] (default 0,0,0)");
  cine::cli::add_renderer_option(cmd, args->renderer);
  cmd->callback([args] { run_orbit(*args); });
});

}  // namespace
