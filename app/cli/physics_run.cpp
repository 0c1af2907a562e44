#include "physics_run.h"

#include <cstdio>

#include "cine/log.h"
#include "cine/io/splat_io.h"

namespace cine::cli {

ProgressLine::ProgressLine(std::string label)
    : label_(std::move(label)), start_(std::chrono::steady_clock::now()), last_(start_ - std::chrono::seconds(1)) {}

void ProgressLine::update(int done, int total) {
  const auto now = std::chrono::steady_clock::now();
  if (done < total && now - last_ < std::chrono::milliseconds(250)) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double eta = done > 0 ? elapsed * (total - done) / done : 0.0;
  std::fprintf(stderr, "\r%s: frame %d/%d, elapsed %.1f s, ETA %.1f s   %s", label_.c_str(), done, total, elapsed, eta,
               done >= total ? "\n" : "");
  std::fflush(stderr);
}

Result<PhysicsRun> run_project(const std::filesystem::path& project_path, int frames_override) {
  PhysicsRun run;
  run.project_path = project_path;
  auto project = read_project(project_path);
  if (!project) return project.error();
  run.project = std::move(*project);
  if (frames_override > 0) run.project.loop.frames = frames_override;
  const auto scene_path = project_relative(project_path, run.project.scene);
  auto scene = read_splat_file(scene_path);
  if (!scene) return scene.error();
  run.scene = std::move(*scene);
  const auto t0 = std::chrono::steady_clock::now();
  auto model = build_physics_model(run.scene, run.project.model);
  if (!model) return fail(project_path.filename().string(), ": ", model.message());
  run.model = std::move(*model);
  run.order = order_by_cluster(run.model.clustering.label, run.model.cluster_count());
  run.playback = gathered(run.scene, run.order.source);
  if (run.project.posing.skinned) {
    auto skin = skinning_weights(run.scene, run.model, run.project.posing.skinning);
    if (!skin) return fail(project_path.filename().string(), ": /posing: ", skin.message());
    run.skin = gathered(*skin, run.order.source);
  }
  const auto t1 = std::chrono::steady_clock::now();
  run.build_s = std::chrono::duration<double>(t1 - t0).count();
  size_t influenced = 0, pinned = 0;
  for (size_t k = 0; k < run.model.cluster_count(); ++k) influenced += run.model.influenced[k], pinned += run.model.pinned[k];
  log::info(std::to_string(run.scene.size()) + " Gaussians in " + std::to_string(run.model.cluster_count()) +
            " clusters (" + std::to_string(run.model.graph.edges.size()) + " graph edges, " + std::to_string(pinned) +
            " pinned, " + std::to_string(influenced) + " reached by a field), model built in " +
            std::to_string(run.build_s) + " s");
  ProgressLine progress("simulate");
  auto loop = simulate_loop(run.model, run.project.loop, [&](int d, int t) { progress.update(d, t); });
  if (!loop) return fail(project_path.filename().string(), ": ", loop.message());
  run.loop = std::move(*loop);
  run.simulate_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  return run;
}

void pose_frame(const PhysicsRun& run, int frame, SplatScene& out) {
  if (run.project.posing.skinned) {
    apply_skinned_poses(run.playback.size(), run.playback.positions.data(), run.playback.rotations.data(), run.skin,
                        run.loop.poses[size_t(frame)].data(), out.positions.data(), out.rotations.data());
    return;
  }
  apply_cluster_poses(run.playback.size(), run.playback.positions.data(), run.playback.rotations.data(),
                      run.order.cluster_of.data(), run.loop.poses[size_t(frame)].data(), out.positions.data(),
                      out.rotations.data());
}

}  // namespace cine::cli
