// cinesplat-cli animate PROJECT --out loop.mp4: simulate the loop, render every frame (GPU splat
// renderer by default, the CPU reference with --cpu or when no GL 4.5 context exists), encode
// (mp4 / gif / webm, or a PNG folder) with the video encoder. Ctrl-C cancels and leaves no file.
#include <cstdio>

#include "arg_parse.h"
#include "cine/default_view.h"
#include "cine/project/output_path.h"
#include "cine/gpu/video_encoder.h"
#include "command.h"
#include "interrupt.h"
#include "cinemagraph_run.h"
#include "progress_line.h"
#include "render_backend.h"

namespace {

struct AnimateArgs {
  std::string project, out, size;
  int frames = 0;
  bool cpu = false;
};

void run_animate(const AnimateArgs& args) {
  using cine::cli::report_error;
  auto run = cine::cli::run_project_verbose(args.project, args.frames);
  if (!run) return report_error(run.message());
  const cine::Project& p = run->project;
  int w = p.render.width, h = p.render.height;
  if (!args.size.empty()) {
    auto size = cine::cli::parse_size(args.size);
    if (!size) return report_error(size.message());
    std::tie(w, h) = *size;
  }
  // --out is the user's own choice; the project's export path must stay inside the project's folder.
  std::string out = args.out;
  if (out.empty()) {
    auto from_project = cine::project_output_path(run->project_path, p.export_settings.path);
    if (!from_project) return report_error(from_project.message());
    out = from_project->string();
  }
  auto format = cine::gpu::video_format_for_path(out);
  if (!format) return report_error(format.message());
  const cine::Camera camera =
      p.camera.automatic ? cine::three_quarter_view(cine::robust_bounds(run->scene), w, h, p.camera.fov_y_deg, p.camera.up)
                         : cine::Camera::look_at(p.camera.eye, p.camera.target, p.camera.up, p.camera.fov_y_deg, w, h);
  cine::SplatScene posed = run->playback;
  auto renderer = cine::cli::FrameRenderer::create(args.cpu);
  if (auto st = renderer->set_scene(posed); !st) return report_error(st.message());

  const cine::cli::SigintScope sigint;
  const int N = run->loop.frames;
  cine::gpu::VideoOptions vo;
  vo.total_frames = N;
  vo.crf = p.export_settings.crf;
  vo.cancel_flag = sigint.flag();
  cine::gpu::VideoEncoder encoder;
  cine::Status st = encoder.open(out, *format, w, h, run->loop.fps, vo);
  cine::cli::ProgressLine progress("render + encode");
  for (int f = 0; st.ok() && f < N; ++f) {
    cine::pose_frame(*run, f, posed);
    st = renderer->update_pose(posed);
    if (!st) break;
    auto frame = renderer->render(camera, p.render.background);
    if (!frame) {
      st = frame.error();
      break;
    }
    st = encoder.add_frame(frame->color);  // checks the cancel flag
    progress.update(f + 1, N);
  }
  if (st.ok()) st = encoder.finish();
  encoder.cancel();  // no-op after a successful finish; removes the temporary otherwise
  if (!st) {
    if (!sigint.interrupted()) return report_error(st.message());
    report_error("animate cancelled; nothing written to " + out);
    return cine::cli::set_exit_code(130);
  }
  std::printf("wrote %s: %d frames %dx%d at %g fps (%s)\n", out.c_str(), N, w, h, run->loop.fps,
              renderer->name().c_str());
}

const bool registered = cine::cli::register_command([](CLI::App& app) {
  auto* cmd = app.add_subcommand("animate", "Simulate a project's loop, render it and encode a looping video");
  auto args = std::make_shared<AnimateArgs>();
  cmd->add_option("project", args->project, "Project file (*.cine.json)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out, "Video (.mp4 .gif .webm) or a folder for PNGs; default: the project's export path");
  cmd->add_option("--size", args->size, "Override the render size, WxH");
  cmd->add_option("--frames", args->frames, "Override the loop length (frames)")->check(CLI::Range(2, 100000));
  cmd->add_flag("--cpu", args->cpu, "Render with the CPU reference renderer instead of the GPU");
  cmd->callback([args] { run_animate(*args); });
});

}  // namespace
