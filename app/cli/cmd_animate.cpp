// cinesplat-cli animate PROJECT [--out loop.mp4]: simulate the loop, then the export engine
// (cine/gpu/export_loop.h, the editor's too) renders every frame from the export camera and
// encodes it (mp4 / gif / webm, or a PNG folder). Options override the project's export section;
// the renderer is chosen by --renderer (auto: the CPU reference where GL is a software
// rasterizer). Ctrl-C cancels and leaves no file. --flow FILE.png writes the loop's average 2D
// motion from the export camera's first view as a flow colour wheel (cine/physics/loop_flow.h)
// instead of the video; --flow-frames OUT (a video or a PNG folder) the per-frame motion, one
// image per loop frame on one colour scale (the paper's Figs. 2-3).
#include <algorithm>
#include <cstdio>
#include <vector>

#include "cine/app/arg_parse.h"
#include "cine/gpu/export_loop.h"
#include "cine/physics/loop_flow.h"
#include "cine/project/export_camera.h"
#include "cine/project/output_path.h"
#include "cinemagraph_run.h"
#include "command.h"
#include "interrupt.h"
#include "progress_line.h"
#include "renderer_option.h"

namespace {

struct AnimateArgs {
  std::string project, out, size, format, camera, view, flow, flow_frames;
  int frames = 0, video_frames = 0, crf = -1;
  double orbit_degrees = 0, dolly = 0;
  float fov = 0;
  cine::cli::RendererOption renderer;
};

// The project's export section with the command line's overrides.
cine::Status apply_overrides(const AnimateArgs& args, cine::gpu::ExportRequest& r) {
  if (!args.out.empty()) r.path = args.out;
  if (!args.format.empty()) {
    auto format = cine::gpu::parse_video_format(args.format, "--format");
    if (!format) return format.error();
    r.path = cine::gpu::with_format(r.path, *format);
  }
  if (!args.size.empty()) {
    auto size = cine::args::parse_size(args.size);
    if (!size) return size.error();
    std::tie(r.width, r.height) = *size;
  }
  if (args.video_frames > 0) r.frames = args.video_frames;
  if (args.crf >= 0) r.crf = args.crf;
  if (!args.camera.empty()) {
    auto mode = cine::parse_export_camera_mode(args.camera, "--camera");
    if (!mode) return mode.error();
    r.camera.mode = *mode;
  }
  if (!args.view.empty()) {
    auto v = cine::args::parse_numbers("--view", args.view, 9);
    if (!v) return v.error();
    const auto& n = *v;
    r.camera.has_view = true;
    r.camera.eye = {n[0], n[1], n[2]};
    r.camera.target = {n[3], n[4], n[5]};
    r.camera.up = {n[6], n[7], n[8]};
    if (args.camera.empty()) r.camera.mode = cine::ExportCameraSettings::Mode::view;
  }
  if (args.fov > 0) r.camera.fov_y_deg = args.fov;
  if (args.orbit_degrees > 0) r.camera.orbit_degrees = args.orbit_degrees;
  if (args.dolly > 0) r.camera.dolly = args.dolly;
  return cine::check_export_camera(r.camera, "--camera");
}

void run_animate(const AnimateArgs& args) {
  using cine::cli::report_error;
  auto choice = cine::cli::renderer_choice(args.renderer);
  if (!choice) return report_error(choice.message());
  auto run = cine::cli::run_project_verbose(args.project, args.frames);
  if (!run) return report_error(run.message());
  cine::gpu::ExportRequest request = cine::gpu::export_request(*run);
  // --out is the user's own choice; the project's export path must stay inside the project's folder.
  if (args.out.empty()) {
    auto from_project = cine::project_output_path(run->project_path, run->project.export_settings.path);
    if (!from_project) return report_error(from_project.message());
  }
  if (auto st = apply_overrides(args, request); !st) return report_error(st.message());
  if (!args.flow.empty() || !args.flow_frames.empty()) {
    // Both from the export camera's first view: the motion of the scene, not of the camera.
    const cine::Camera camera = cine::export_camera_path(request.camera, run->project.camera, run->scene)
                                    .camera(0, std::max(1, request.frames), request.width, request.height);
    if (!args.flow.empty()) {
      const cine::LoopFlow flow = cine::loop_flow(run->scene, run->model, run->loop, camera);
      if (auto st = cine::write_png(args.flow, cine::flow_colour_image(flow)); !st) return report_error(st.message());
      std::printf("wrote %s: average 2D motion over the loop, %dx%d, largest %.3g pixels (hue = direction, saturation = magnitude)\n",
                  args.flow.c_str(), flow.width, flow.height, flow.max_magnitude);
    }
    if (!args.flow_frames.empty()) {
      auto format = cine::gpu::video_format_for_path(args.flow_frames);
      if (!format) return report_error(format.message());
      const std::vector<cine::LoopFlow> flows = cine::loop_frame_flows(run->scene, run->model, run->loop, camera);
      float largest = 0;
      for (const auto& f : flows) largest = std::max(largest, f.max_magnitude);
      cine::gpu::VideoOptions options;
      options.crf = request.crf;
      if (auto st = cine::gpu::encode_video(args.flow_frames, *format, cine::flow_colour_images(flows), run->loop.fps, options);
          !st)
        return report_error(st.message());
      std::printf("wrote %s: per-frame 2D motion, %zu frames %dx%d, largest %.3g pixels a frame (one colour scale)\n",
                  args.flow_frames.c_str(), flows.size(), camera.width, camera.height, largest);
    }
    return;
  }

  const cine::cli::SigintScope sigint;
  cine::cli::ProgressLine progress("render + encode");
  request.cancel = sigint.flag();
  request.on_progress = [&](const cine::gpu::VideoProgress& p) { progress.update(p.frame, p.total); };
  auto report = cine::gpu::export_loop(*run, request, *choice);
  if (!report) {
    if (!sigint.interrupted()) return report_error(report.message());
    report_error("animate cancelled; nothing written to " + request.path.string());
    return cine::cli::set_exit_code(sigint.exit_code());
  }
  std::printf("wrote %s: %d frames %dx%d at %g fps, camera %s, %.2f s (%s)\n", report->path.c_str(), report->frames,
              report->width, report->height, report->fps, cine::export_camera_mode_name(request.camera.mode),
              report->seconds, report->renderer.c_str());
}

const bool animate_registered = cine::cli::register_command([](CLI::App& app) {
  auto* cmd = app.add_subcommand("animate", "Simulate a project's loop, render it and encode a looping video");
  auto args = std::make_shared<AnimateArgs>();
  cmd->add_option("project", args->project, "Project file (*.cine.json)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out, "Video (.mp4 .gif .webm) or a folder for PNGs; default: the project's export path");
  cmd->add_option("--format", args->format, "mp4, gif, webm or png (a folder of PNGs): replaces the output's extension");
  cmd->add_option("--size", args->size, "Override the export size, WxH");
  cmd->add_option("--frames", args->frames, "Override the loop length (frames simulated)")->check(CLI::Range(2, 100000));
  cmd->add_option("--video-frames", args->video_frames, "Frames of video (default: the project's, else one loop); the loop repeats")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--crf", args->crf, "H.264 quality, lower is better (default: the project's, 18)")->check(CLI::Range(0, 51));
  cmd->add_option("--camera", args->camera, "project, view (needs --view), orbit or dolly (default: the project's export camera)");
  cmd->add_option("--view", args->view, "A given view as eye,target,up (9 numbers): the camera of 'view', the start of orbit / dolly");
  cmd->add_option("--fov", args->fov, "Vertical field of view of --view in degrees");
  cmd->add_option("--orbit-degrees", args->orbit_degrees, "Orbit: degrees over the video (360 turns; less swings back and forth)");
  cmd->add_option("--dolly", args->dolly, "Dolly: fraction of the distance moved in and back, (0, 0.9]");
  cmd->add_option("--flow", args->flow, "Write the loop's average 2D motion as a flow colour wheel PNG (hue = direction, saturation = magnitude) instead of the video");
  cmd->add_option("--flow-frames", args->flow_frames,
                  "Write the per-frame 2D motion (frame f to f + 1) as a flow colour wheel video (.mp4 .gif .webm) or PNG folder, instead of the video");
  cine::cli::add_renderer_option(cmd, args->renderer);
  cmd->callback([args] { run_animate(*args); });
});

}  // namespace
