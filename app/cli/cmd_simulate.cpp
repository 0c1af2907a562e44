// cinesplat-cli simulate PROJECT --out traj.bin [--ply-dir DIR] [--frames-dir DIR --frame-format
// ply|spz|splat] [--frames N]: runs the project's physics and loop, writes every loop frame's
// Gaussian positions and rotations (docs/cli.md has the binary layout) and/or one splat file per
// frame (for other tools; docs/formats.md has the sizes per frame).
// Ctrl-C or SIGTERM stops it cleanly (exit 130 / 143): the trajectory file that was there is kept
// and the temporary removed; frame files already written stay.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cine/io/splat_io.h"
#include "cine/log.h"
#include "cine/physics/loop_seam.h"
#include "cine/project/trajectory_file.h"
#include "cinemagraph_run.h"
#include "command.h"
#include "interrupt.h"
#include "progress_line.h"

namespace {

struct SimulateArgs {
  std::string project, out, ply_dir, frames_dir, frame_format = "ply";
  int frames = 0;
};

void run_simulate(const SimulateArgs& args) {
  using cine::cli::report_error;
  if (args.out.empty() && args.ply_dir.empty() && args.frames_dir.empty())
    return report_error("simulate: give --out FILE and/or --frames-dir DIR (or --ply-dir DIR)");
  const cine::cli::SigintScope sigint;
  bool trajectory_written = false;
  auto stopped = [&] {
    report_error("simulate cancelled; " + (args.out.empty()    ? std::string("no trajectory written")
                                           : trajectory_written ? args.out + " written, frame files incomplete"
                                                                : args.out + " left as it was"));
    return cine::cli::set_exit_code(sigint.exit_code());
  };
  auto run = cine::cli::run_project_verbose(args.project, args.frames, sigint.flag());
  if (!run) return sigint.interrupted() ? stopped() : report_error(run.message());
  const int N = run->loop.frames;
  // Only positions and rotations move: `posed` holds just those (playback order), and the file-order
  // scene is posed in place, so no further copy of the whole scene is made (peak memory, see
  // docs/reliability.md). Nothing below reads run->scene's rest pose.
  cine::SplatScene posed;
  posed.positions = run->playback.positions;
  posed.rotations = run->playback.rotations;
  cine::SplatScene& out = run->scene;  // file order, what is written
  auto pose_in_file_order = [&](int f) {
    cine::pose_frame(*run, f, posed);
    cine::scatter_pose(run->order.source, posed, out);
  };
  if (!args.out.empty()) {
    cine::cli::ProgressLine progress("write " + args.out);
    cine::TrajectoryHeader header;
    header.gaussians = run->scene.size();
    header.frames = uint32_t(N);
    header.fps = float(run->loop.fps);
    header.dt = float(run->model.params.dt);
    auto st = cine::write_trajectory(
        args.out, header,
        [&](uint32_t f, std::vector<float>& positions, std::vector<float>& rotations) {
          pose_in_file_order(int(f));
          positions = out.positions;
          rotations = out.rotations;
        },
        [&](int d, int t) { progress.update(d, t); }, sigint.flag());
    if (!st) return sigint.interrupted() ? stopped() : report_error(st.message());
    trajectory_written = true;
  }
  // One splat file per frame: --ply-dir is --frames-dir with PLY.
  std::vector<std::pair<std::string, std::string>> frame_sets;  // folder, extension
  if (!args.ply_dir.empty()) frame_sets.emplace_back(args.ply_dir, "ply");
  if (!args.frames_dir.empty()) frame_sets.emplace_back(args.frames_dir, args.frame_format);
  for (const auto& [dir, ext] : frame_sets) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) return report_error(dir + ": cannot create the folder: " + ec.message());
    if (ext == "splat" && out.sh_degree > 0)
      cine::log::warning(".splat holds SH degree 0 only: the frames in " + dir + " drop the degree-" +
                         std::to_string(out.sh_degree) + " coefficients");
    cine::cli::ProgressLine progress("write " + dir);
    for (int f = 0; f < N; ++f) {
      if (sigint.interrupted()) return stopped();
      pose_in_file_order(f);
      char name[32];
      std::snprintf(name, sizeof name, "frame_%04d.%s", f, ext.c_str());
      if (auto st = cine::write_splat_file(std::filesystem::path(dir) / name, out); !st) return report_error(st.message());
      progress.update(f + 1, N);
    }
  }
  // Largest displacement of any Gaussian over the loop (a quick sense of the motion's size).
  double max_disp = 0;
  for (int f = 0; f < N; f += std::max(1, N / 12)) {
    cine::pose_frame(*run, f, posed);
    const auto& rest = run->playback.positions;
    for (size_t i = 0; i < posed.positions.size(); i += 3) {
      const double dx = posed.positions[i] - rest[i], dy = posed.positions[i + 1] - rest[i + 1], dz = posed.positions[i + 2] - rest[i + 2];
      max_disp = std::max(max_disp, std::sqrt(dx * dx + dy * dy + dz * dz));
    }
  }
  std::printf("largest Gaussian displacement over the loop: %.4g scene units\n", max_disp);
  for (const std::string& notice : run->loop.notices) std::printf("note: %s\n", notice.c_str());
  if (run->loop.cycles > 0)
    std::printf("periodic: %d cycles from rest, last cycle start moved %.3g x the median step\n", run->loop.cycles,
                run->loop.residual);
  const cine::LoopSeam seam = cine::measure_loop_seam(run->model, run->loop);
  std::printf("%s loop %s\n", cine::loop_mode_name(run->project.loop.mode), seam.describe().c_str());
  std::printf("simulated %d loop frames of %zu Gaussians (%zu clusters): model %.3f s, simulation %.3f s\n", N,
              run->scene.size(), run->model.cluster_count(), run->build_s, run->simulate_s);
}

const bool simulate_registered = cine::cli::register_command([](CLI::App& app) {
  auto* cmd = app.add_subcommand("simulate", "Simulate a project's loop; write per-frame positions+rotations and/or a splat file per frame");
  auto args = std::make_shared<SimulateArgs>();
  cmd->add_option("project", args->project, "Project file (*.cine.json)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out, "Trajectory file (binary, layout in docs/cli.md)");
  cmd->add_option("--ply-dir", args->ply_dir, "Folder for one 3DGS PLY per frame (frame_0000.ply ...)");
  cmd->add_option("--frames-dir", args->frames_dir, "Folder for one splat file per frame (frame_0000.EXT ...), see --frame-format");
  cmd->add_option("--frame-format", args->frame_format, "Format of --frames-dir's files: ply (default), spz or splat (SH degree 0)")
      ->check(CLI::IsMember({"ply", "spz", "splat"}));
  cmd->add_option("--frames", args->frames, "Override the loop length (frames)")->check(CLI::Range(2, 100000));
  cmd->callback([args] { run_simulate(*args); });
});

}  // namespace
