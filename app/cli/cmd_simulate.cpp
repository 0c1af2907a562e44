// cinesplat-cli simulate PROJECT --out traj.bin [--ply-dir DIR] [--frames N]: runs the project's
// physics and loop, writes every loop frame's Gaussian positions and rotations (docs/cli.md has the
// binary layout) and/or a PLY per frame.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "cine/atomic_file.h"
#include "cine/log.h"
#include "cine/io/ply.h"
#include "command.h"
#include "physics_run.h"

namespace {

struct SimulateArgs {
  std::string project, out, ply_dir;
  int frames = 0;
};

template <class T>
void put(std::ostream& os, T v) {
  os.write(reinterpret_cast<const char*>(&v), sizeof v);
}

void run_simulate(const SimulateArgs& args) {
  using cine::cli::report_error;
  if (args.out.empty() && args.ply_dir.empty()) return report_error("simulate: give --out FILE and/or --ply-dir DIR");
  auto run = cine::cli::run_project(args.project, args.frames);
  if (!run) return report_error(run.message());
  const int N = run->loop.frames;
  cine::SplatScene posed = run->playback;  // playback order
  cine::SplatScene out = run->scene;        // file order, what is written
  auto pose_in_file_order = [&](int f) {
    cine::cli::pose_frame(*run, f, posed);
    cine::scatter_pose(run->order.source, posed, out);
  };
  if (!args.out.empty()) {
    cine::cli::ProgressLine progress("write " + args.out);
    auto st = cine::write_file_atomic(args.out, [&](std::ostream& os) -> cine::Status {
      os.write("CINETRAJ", 8);
      put<uint32_t>(os, 1);                                  // version
      put<uint32_t>(os, 1);                                  // flags: bit 0 = rotations present
      put<uint64_t>(os, uint64_t(run->scene.size()));        // Gaussians
      put<uint32_t>(os, uint32_t(N));                        // frames (frame N == frame 0, not stored)
      put<float>(os, float(run->loop.fps));                  // playback fps
      put<float>(os, float(run->model.params.dt));           // simulated seconds per frame
      put<uint32_t>(os, 0);                                  // reserved
      for (int f = 0; f < N; ++f) {
        pose_in_file_order(f);
        os.write(reinterpret_cast<const char*>(out.positions.data()), std::streamsize(out.positions.size() * 4));
        os.write(reinterpret_cast<const char*>(out.rotations.data()), std::streamsize(out.rotations.size() * 4));
        progress.update(f + 1, N);
      }
      return cine::ok_status();
    });
    if (!st) return report_error(st.message());
  }
  if (!args.ply_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(args.ply_dir, ec);
    if (ec) return report_error(args.ply_dir + ": cannot create the folder: " + ec.message());
    cine::cli::ProgressLine progress("write " + args.ply_dir);
    for (int f = 0; f < N; ++f) {
      pose_in_file_order(f);
      char name[32];
      std::snprintf(name, sizeof name, "frame_%04d.ply", f);
      if (auto st = cine::write_splat_ply(std::filesystem::path(args.ply_dir) / name, out); !st)
        return report_error(st.message());
      progress.update(f + 1, N);
    }
  }
  // Largest displacement of any Gaussian over the loop (a quick sense of the motion's size).
  double max_disp = 0;
  for (int f = 0; f < N; f += std::max(1, N / 12)) {
    cine::cli::pose_frame(*run, f, posed);
    const auto& rest = run->playback.positions;
    for (size_t i = 0; i < 3 * posed.size(); i += 3) {
      const double dx = posed.positions[i] - rest[i], dy = posed.positions[i + 1] - rest[i + 1], dz = posed.positions[i + 2] - rest[i + 2];
      max_disp = std::max(max_disp, std::sqrt(dx * dx + dy * dy + dz * dz));
    }
  }
  std::printf("largest Gaussian displacement over the loop: %.4g scene units\n", max_disp);
  std::printf("simulated %d loop frames of %zu Gaussians (%zu clusters): model %.3f s, simulation %.3f s\n", N,
              run->scene.size(), run->model.cluster_count(), run->build_s, run->simulate_s);
}

const bool registered = cine::cli::register_command([](CLI::App& app) {
  auto* cmd = app.add_subcommand("simulate", "Simulate a project's loop; write per-frame positions+rotations and/or PLYs");
  auto args = std::make_shared<SimulateArgs>();
  cmd->add_option("project", args->project, "Project file (*.cine.json)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out, "Trajectory file (binary, layout in docs/cli.md)");
  cmd->add_option("--ply-dir", args->ply_dir, "Folder for one 3DGS PLY per frame (frame_0000.ply ...)");
  cmd->add_option("--frames", args->frames, "Override the loop length (frames)")->check(CLI::Range(2, 100000));
  cmd->callback([args] { run_simulate(*args); });
});

}  // namespace
