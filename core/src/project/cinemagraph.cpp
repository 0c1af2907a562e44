#include "cine/project/cinemagraph.h"

#include <chrono>

#include "cine/io/splat_io.h"

namespace cine {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string label_of(const Cinemagraph& c) { return c.project_path.filename().string(); }

}  // namespace

Result<Cinemagraph> load_cinemagraph(const std::filesystem::path& project_path, int frames_override) {
  Cinemagraph c;
  c.project_path = project_path;
  auto project = read_project(project_path);
  if (!project) return project.error();
  c.project = std::move(*project);
  if (frames_override > 0) c.project.loop.frames = frames_override;
  auto scene = read_splat_file(project_relative(project_path, c.project.scene));
  if (!scene) return scene.error();
  c.scene = std::move(*scene);
  return c;
}

Status build_model(Cinemagraph& c) {
  const auto t0 = std::chrono::steady_clock::now();
  auto model = build_physics_model(c.scene, c.project.model);
  if (!model) return fail(label_of(c), ": ", model.message());
  c.model = std::move(*model);
  c.order = order_by_cluster(c.model.clustering.label, c.model.cluster_count());
  c.playback = gathered(c.scene, c.order.source);
  c.skin = {};
  c.affine = {};
  c.relax = {};
  c.secondary = {};
  c.secondary_motion = {};
  if (c.project.posing.blended()) {
    auto skin = skinning_weights(c.scene, c.model, c.project.posing.skinning);
    if (!skin) return fail(label_of(c), ": /posing: ", skin.message());
    c.skin = gathered(*skin, c.order.source);
  }
  if (c.project.posing.mode == PosingMode::affine) {
    auto fit = affine_fit(c.model);
    if (!fit) return fail(label_of(c), ": /posing: ", fit.message());
    c.affine = std::move(*fit);
  }
  if (c.project.posing.mode == PosingMode::relaxed) {
    RelaxParams rp = c.project.posing.relax;
    rp.neighbours = c.project.model.graph.k;
    auto fit = relax_fit(c.playback, c.model, rp, &c.order.source);
    if (!fit) return fail(label_of(c), ": /posing: ", fit.message());
    c.relax = std::move(*fit);
  }
  c.build_s = seconds_since(t0);
  return ok_status();
}

Status simulate(Cinemagraph& c, const Progress& progress, const std::atomic<bool>* cancel) {
  const auto t0 = std::chrono::steady_clock::now();
  auto loop = simulate_loop(c.model, c.project.loop, progress, cancel);
  if (!loop) return fail(label_of(c), ": ", loop.message());
  // The offsets belong to the loop: both replaced, or neither (a cancelled run keeps the last pair).
  std::swap(c.loop, *loop);
  SecondaryMotion last = std::move(c.secondary_motion);
  if (auto st = simulate_posing(c, cancel); !st) {
    std::swap(c.loop, *loop);
    c.secondary_motion = std::move(last);
    return st;
  }
  c.simulate_s = seconds_since(t0);
  return ok_status();
}

Status simulate_posing(Cinemagraph& c, const std::atomic<bool>* cancel) {
  c.secondary_motion = {};
  if (c.project.posing.mode != PosingMode::secondary) {
    c.secondary = {};
    return ok_status();
  }
  // Fitted here rather than in build_model: its masses and terms follow the coefficients, which the
  // editor's live update (model_update.cpp) changes without a rebuild.
  SecondaryParams sp = c.project.posing.secondary;
  sp.neighbours = c.project.model.graph.k;
  auto fit = secondary_fit(c.playback, c.model, sp, &c.order.source);
  if (!fit) return fail(label_of(c), ": /posing: ", fit.message());
  c.secondary = std::move(*fit);
  auto motion = simulate_secondary(c.secondary, c.model, c.project.loop, c.loop, cancel);
  if (!motion) return fail(label_of(c), ": /posing: ", motion.message());
  c.secondary_motion = std::move(*motion);
  return ok_status();
}

Result<Cinemagraph> run_project(const std::filesystem::path& project_path, int frames_override,
                                const Progress& progress, const std::atomic<bool>* cancel) {
  auto c = load_cinemagraph(project_path, frames_override);
  if (!c) return c.error();
  if (auto st = build_model(*c); !st) return st.error();
  if (auto st = simulate(*c, progress, cancel); !st) return st.error();
  return c;
}

std::string describe_model(const Cinemagraph& c) {
  size_t influenced = 0, pinned = 0;
  for (size_t k = 0; k < c.model.cluster_count(); ++k) influenced += c.model.influenced[k], pinned += c.model.pinned[k];
  return std::to_string(c.scene.size()) + " Gaussians in " + std::to_string(c.model.cluster_count()) + " clusters (" +
         std::to_string(c.model.graph.edges.size()) + " graph edges, " + std::to_string(pinned) + " pinned, " +
         std::to_string(influenced) + " reached by a field)";
}

void pose_frame(const Cinemagraph& c, int frame, SplatScene& out) {
  const ClusterPose* poses = c.loop.poses[size_t(frame)].data();
  std::vector<ClusterPose> fitted;  // K poses: small beside the Gaussians
  if (c.project.posing.mode == PosingMode::affine) {
    fitted.resize(c.loop.poses[size_t(frame)].size());
    affine_cluster_poses(c.affine, poses, fitted.data());
    poses = fitted.data();
  }
  if (c.project.posing.mode == PosingMode::relaxed) {
    apply_relaxed_poses(c.relax, c.playback.positions.data(), c.playback.rotations.data(), &c.skin, poses,
                        out.positions.data(), out.rotations.data());
    return;
  }
  if (c.project.posing.mode == PosingMode::secondary && c.secondary_motion.offset.size() == c.loop.poses.size()) {
    apply_cluster_poses_offset(c.playback.size(), c.playback.positions.data(), c.playback.rotations.data(),
                               c.order.cluster_of.data(), poses, c.secondary_motion.offset[size_t(frame)].data(),
                               out.positions.data(), out.rotations.data());
    return;
  }
  if (c.project.posing.blended()) {
    apply_skinned_poses(c.playback.size(), c.playback.positions.data(), c.playback.rotations.data(), c.skin, poses,
                        out.positions.data(), out.rotations.data());
    return;
  }
  apply_cluster_poses(c.playback.size(), c.playback.positions.data(), c.playback.rotations.data(),
                      c.order.cluster_of.data(), poses, out.positions.data(), out.rotations.data());
}

}  // namespace cine
