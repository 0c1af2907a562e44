// cinesplat-cli animate PROJECT --out loop.mp4: simulate the loop, render every frame with the CPU
// reference renderer, encode (mp4 / gif / webm, or a PNG folder) with the video encoder.
#include <cstdio>

#include "cine/default_view.h"
#include "cine/gpu/video_encoder.h"
#include "cine/raster_cpu.h"
#include "command.h"
#include "physics_run.h"

namespace {

struct AnimateArgs {
  std::string project, out, size;
  int frames = 0;
};

void run_animate(const AnimateArgs& args) {
  using cine::cli::report_error;
  auto run = cine::cli::run_project(args.project, args.frames);
  if (!run) return report_error(run.message());
  const cine::Project& p = run->project;
  int w = p.render.width, h = p.render.height;
  if (!args.size.empty()) {
    char x = 0, extra = 0;
    if (std::sscanf(args.size.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') || w < 1 ||
        h < 1 || w > 16384 || h > 16384)
      return report_error("--size: expected WxH with 1 <= W, H <= 16384, found '" + args.size + "'");
  }
  const std::string out = args.out.empty() ? cine::project_relative(run->project_path, p.export_settings.path).string() : args.out;
  auto format = cine::gpu::video_format_for_path(out);
  if (!format) return report_error(format.message());
  const cine::Camera camera =
      p.camera.automatic ? cine::three_quarter_view(cine::robust_bounds(run->scene), w, h, p.camera.fov_y_deg, p.camera.up)
                         : cine::Camera::look_at(p.camera.eye, p.camera.target, p.camera.up, p.camera.fov_y_deg, w, h);
  cine::RenderOptions ro;
  ro.background = p.render.background;
  const int N = run->loop.frames;
  cine::gpu::VideoOptions vo;
  vo.total_frames = N;
  vo.crf = p.export_settings.crf;
  cine::gpu::VideoEncoder encoder;
  if (auto st = encoder.open(out, *format, w, h, run->loop.fps, vo); !st) return report_error(st.message());
  cine::SplatScene posed = run->scene;
  cine::cli::ProgressLine progress("render + encode");
  for (int f = 0; f < N; ++f) {
    cine::cli::pose_frame(*run, f, posed);
    const cine::RenderResult r = cine::render_cpu(posed, camera, ro);
    if (auto st = encoder.add_frame(r.color); !st) return report_error(st.message());
    progress.update(f + 1, N);
  }
  if (auto st = encoder.finish(); !st) return report_error(st.message());
  std::printf("wrote %s: %d frames %dx%d at %g fps (CPU reference renderer)\n", out.c_str(), N, w, h, run->loop.fps);
}

const bool registered = cine::cli::register_command([](CLI::App& app) {
  auto* cmd = app.add_subcommand("animate", "Simulate a project's loop, render it and encode a looping video");
  auto args = std::make_shared<AnimateArgs>();
  cmd->add_option("project", args->project, "Project file (*.cine.json)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out, "Video (.mp4 .gif .webm) or a folder for PNGs; default: the project's export path");
  cmd->add_option("--size", args->size, "Override the render size, WxH");
  cmd->add_option("--frames", args->frames, "Override the loop length (frames)")->check(CLI::Range(2, 100000));
  cmd->callback([args] { run_animate(*args); });
});

}  // namespace
