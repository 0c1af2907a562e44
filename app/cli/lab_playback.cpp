// Playback cost on the whole scene (issue 12's local-error goal: local error <= 20% at <= 3x the
// rigid playback cost). The physics sweep measures the error on a subsample small enough for the
// per-Gaussian reference; what a model costs when the loop plays depends on the whole scene (the
// pose update is bound by memory there, the subsample fits in cache). For the project's rigid model
// and the posings and per-Gaussian model the sweep measures, on every Gaussian of the scene file:
// the pose update per frame (what playback repeats every frame), the simulation per frame (paid once
// per loop) and the poses a loop stores per frame.
#include "cine/physics/cluster_order.h"
#include "lab.h"

namespace cine::lab {
namespace {

struct PlaybackModel {
  std::string name, sweep_label;  // sweep_label: the physics sweep's point with the same model
  bool per_gaussian = false, skinned = false;
  int relax = -1;
  double sigma_voxels = 0.25;
  int secondary = -1;  // >= 1: rigid poses plus secondary motion with this many sweeps
  int secondary_steps = 1;  // ... and implicit steps a frame
};

}  // namespace

nlohmann::json playback_costs(const LabScene& scene, const LabOptions& options) {
  const SplatScene& full = scene.full;
  const int frames = options.quick ? 4 : 12, repeats = options.quick ? 3 : 7;
  const LoopParams forward{frames, scene.project.loop.fps, LoopMode::forward};
  nlohmann::json out = {{"scene", scene.name}, {"gaussians", full.size()}, {"frames", frames}, {"repeats", repeats},
                        {"models", nlohmann::json::array()}};
  // The sweep's labels (lab_physics_sweep.cpp), present in quick and full mode alike.
  const std::vector<PlaybackModel> models = {
      {"rigid (the project's clusters)", "project default", false, false, -1, 0.25},
      {"skinned, sigma 0.25 voxel", "skinned, sigma 0.25 voxel", false, true, -1, 0.25},
      {"relaxed, sigma 0.5 voxel, 2 sweeps", "relaxed, sigma 0.50 voxel, 2 sweeps", false, true, 2, 0.5},
      {"per-Gaussian, dt 0.1", "per-Gaussian, dt 0.1", true, false, -1, 0.25},
      {"secondary motion, 2 sweeps", "secondary, 2 sweeps", false, false, -1, 0.25, 2},
      {"secondary motion, 2 sweeps, 4 sub-steps", "secondary, 2 sweeps, 4 sub-steps", false, false, -1, 0.25, 2, 4},
      {"secondary motion, 8 sweeps (posing.sweeps default)", "secondary, 8 sweeps", false, false, -1, 0.25, 8},
  };
  double rigid_pose = 0, rigid_sim = 0;
  for (const PlaybackModel& pm : models) {
    if (!options.wants_point(pm.sweep_label, pm.sweep_label == "project default")) continue;
    ModelInputs in = scene.project.model;
    if (pm.per_gaussian) {
      in.per_gaussian = true;
      in.physics.sampling = ForceSampling::per_gaussian;
    }
    nlohmann::json j = {{"name", pm.name}, {"sweep_label", pm.sweep_label}};
    auto t0 = Clock::now();
    auto model = build_physics_model(full, in);
    if (!model) {
      out["error"] = pm.name + ": " + model.message();
      return out;
    }
    // Playback poses the scene regrouped cluster by cluster (cine/physics/cluster_order.h).
    const ClusterOrder order = order_by_cluster(model->clustering.label, model->cluster_count());
    const SplatScene play = gathered(full, order.source);
    SkinningWeights skin;
    RelaxFit relax;
    SecondaryFit secondary;
    if (pm.skinned) {
      SkinningParams sp;
      sp.sigma_voxels = pm.sigma_voxels;
      auto w = skinning_weights(full, *model, sp);
      if (!w) {
        out["error"] = pm.name + ": " + w.message();
        return out;
      }
      skin = gathered(*w, order.source);
    }
    if (pm.relax >= 0) {
      RelaxParams rp;
      rp.iterations = pm.relax;
      rp.neighbours = in.graph.k;
      auto f = relax_fit(play, *model, rp, &order.source);
      if (!f) {
        out["error"] = pm.name + ": " + f.message();
        return out;
      }
      relax = std::move(*f);
    }
    if (pm.secondary >= 1) {
      SecondaryParams sp;
      sp.sweeps = pm.secondary;
      sp.steps_per_frame = pm.secondary_steps;
      sp.neighbours = in.graph.k;
      auto f = secondary_fit(play, *model, sp, &order.source);
      if (!f) {
        out["error"] = pm.name + ": " + f.message();
        return out;
      }
      secondary = std::move(*f);
    }
    PhysicsModel play_model = *model;
    play_model.clustering.label = order.cluster_of;
    const double build = seconds_since(t0);
    t0 = Clock::now();
    double c0 = process_cpu_seconds();
    auto traj = simulate_loop(*model, forward);
    SecondaryMotion motion;
    if (traj && pm.secondary >= 1) {
      auto sm = simulate_secondary(secondary, *model, forward, *traj);
      if (!sm) traj = fail(sm.message());
      else motion = std::move(*sm);
    }
    const double sim_wall = seconds_since(t0), sim_cpu = process_cpu_seconds() - c0;
    if (!traj) {
      out["error"] = pm.name + ": " + traj.message();
      return out;
    }
    const Posing posing{&play_model, pm.skinned ? &skin : nullptr, nullptr, pm.relax >= 0 ? &relax : nullptr,
                        pm.secondary >= 1 ? &motion : nullptr};
    std::vector<float> pos(3 * full.size()), rot(4 * full.size());
    std::vector<double> pose_wall, pose_cpu;
    for (int r = 0; r < repeats; ++r) {
      t0 = Clock::now();
      c0 = process_cpu_seconds();
      for (size_t f = 0; f < traj->poses.size(); ++f) pose_scene(play, posing, *traj, f, pos.data(), rot.data());
      pose_wall.push_back(seconds_since(t0) / double(traj->poses.size()));
      pose_cpu.push_back((process_cpu_seconds() - c0) / double(traj->poses.size()));
    }
    j["clusters"] = model->cluster_count();
    j["build_seconds"] = build;
    j["simulate_cpu_ms_per_frame"] = 1e3 * sim_cpu / frames;
    j["simulate_wall_ms_per_frame"] = 1e3 * sim_wall / frames;
    j["pose_cpu_ms_per_frame"] = 1e3 * median(pose_cpu);
    j["pose_wall_ms_per_frame"] = 1e3 * median(pose_wall);
    // What a loop keeps per frame: the cluster poses, and with secondary motion every Gaussian's offset.
    j["loop_pose_bytes_per_frame"] = model->cluster_count() * sizeof(ClusterPose) + motion.bytes_per_frame();
    if (out["models"].empty()) rigid_pose = median(pose_cpu), rigid_sim = sim_cpu;
    j["pose_vs_rigid"] = rigid_pose > 0 ? median(pose_cpu) / rigid_pose : 0.0;
    j["simulate_vs_rigid"] = rigid_sim > 0 ? sim_cpu / rigid_sim : 0.0;
    std::fprintf(stderr, "lab: %s playback %-34s %6zu clusters  pose %.2f ms/frame (%.2fx)  simulate %.1f ms/frame (%.1fx)\n",
                 scene.name.c_str(), pm.name.c_str(), model->cluster_count(), j["pose_cpu_ms_per_frame"].get<double>(),
                 j["pose_vs_rigid"].get<double>(), j["simulate_cpu_ms_per_frame"].get<double>(), j["simulate_vs_rigid"].get<double>());
    out["models"].push_back(j);
  }
  return out;
}

}  // namespace cine::lab
