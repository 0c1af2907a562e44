// Physics: model build (mass + clustering + graph) for the demo plant (~100k Gaussians) and ten
// plants (~1M); a 48-frame loop (forward + backward) on ~1k clusters per integrator; the
// per-Gaussian pose update's GB/s against this machine's copy bandwidth measured in the same run;
// a field touching ~10% of the scene vs a global one; accuracy of the clustered simulation against
// the per-Gaussian one at small dt (the trusted reference); the orientation-restoring choice;
// the local kNN cluster graph vs the global all-pairs one; skinned (blend of neighbouring cluster
// transforms) vs rigid posing, error and cost.
// Loop modes on the demo project (assets/plant.cine.json): seam ratios and cost of blend, ping-pong
// and periodic (`--loops` runs only that).
// Prints medians and ratios, writes JSON to --json. Usage: bench_physics [--json out.json] [--runs N] [--loops]
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cine/physics/pose_update.h"
#include "cine/physics/cluster_order.h"
#include "cine/project/demo_scene.h"
#include "cine/physics/graph.h"
#include "cine/io/splat_io.h"
#include "cine/physics/loop.h"
#include "cine/physics/loop_seam.h"
#include "cine/project/project.h"
#include "cine/physics/mass.h"
#include "cine/parallel.h"
#include "cine/physics/sim.h"
#include "cine/physics/skinning.h"
#include "test_support.h"

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
// CPU seconds of all threads of this process: what the work costs, whatever else the shared
// machine runs (wall time there depends on how many other jobs compete for the 2 cores).
double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

cine::FieldSpec plant_wind(double strength) {
  cine::FieldSpec f;
  f.type = cine::FieldType::wind;
  f.direction = cine::Vec3d(1, 0.3, 0);
  f.strength = strength;
  f.gust = 0.6;
  f.gust_frequency = 0.5;
  f.gust_wavelength = 0.4;
  return f;
}

cine::ModelInputs plant_inputs(double voxel) {
  cine::ModelInputs in;
  in.clustering.voxel_size = voxel;
  in.fields = {plant_wind(3e-4)};
  // The wind above is tuned for k per Gaussian; the tables in docs/physics.md were measured so.
  in.physics.coefficients = cine::CoefficientReading::absolute;
  cine::AnchorRegion pot;
  pot.min = cine::Vec3d(-0.14, -0.14, -0.05);
  pot.max = cine::Vec3d(0.14, 0.14, 0.21);
  in.anchors = {pot};
  return in;
}

struct Build {
  double mass = 0, cluster = 0, bodies_graph = 0, total = 0;
  size_t clusters = 0, edges = 0;
};

Build time_build(const cine::SplatScene& scene, const cine::ModelInputs& in) {
  Build b;
  auto t0 = Clock::now();
  const auto masses = cine::gaussian_masses(scene, in.physics.mass);
  b.mass = seconds_since(t0);
  auto t1 = Clock::now();
  auto c = cine::cluster_gaussians(scene, in.clustering);
  b.cluster = seconds_since(t1);
  auto t2 = Clock::now();
  const auto bodies = cine::cluster_bodies(scene, masses, *c, in.physics.mass.confidence);
  const auto g = cine::cluster_graph(bodies, in.graph.k, in.graph.mode);
  b.bodies_graph = seconds_since(t2);
  b.total = seconds_since(t0);
  b.clusters = bodies.size();
  b.edges = g.edges.size();
  return b;
}

double median(std::vector<double> v) { return cine::test::median(std::move(v)); }

// How a trajectory's poses move the scene's Gaussians: rigidly with their cluster, or skinned
// (blend of neighbouring cluster transforms, cine/physics/skinning.h) when `skin` is set.
struct Posing {
  const cine::PhysicsModel* model = nullptr;
  const cine::SkinningWeights* skin = nullptr;
};
void pose_scene(const cine::SplatScene& scene, const Posing& how, const std::vector<cine::ClusterPose>& poses, float* p, float* q) {
  if (how.skin) cine::apply_skinned_poses(scene.size(), scene.positions.data(), scene.rotations.data(), *how.skin, poses.data(), p, q);
  else cine::apply_cluster_poses(scene.size(), scene.positions.data(), scene.rotations.data(), how.model->clustering.label.data(), poses.data(), p, q);
}

// Trajectory a against the reference b, RMS over frames: the distance of every Gaussian
// (`position`, with the reference's RMS displacement from rest `displacement`), and the error of
// the vector between the two ends of every Gaussian-level neighbour pair (`local`, with the
// reference's RMS change of those vectors `local_motion`): the local deformation, where rigid
// clusters put their seams and skinning should help.
struct Errors {
  double position = 0, displacement = 0, local = 0, local_motion = 0;
};
Errors rms_error(const cine::SplatScene& scene, const cine::Graph& pairs, const Posing& how_a, const cine::LoopTrajectory& a,
                 const Posing& how_b, const cine::LoopTrajectory& b) {
  const size_t n = scene.size();
  std::vector<float> pa(3 * n), pb(3 * n), qa(4 * n), qb(4 * n);
  Errors e;
  size_t count = 0, pair_count = 0;
  const float* r = scene.positions.data();
  for (size_t f = 0; f < a.poses.size(); ++f) {
    pose_scene(scene, how_a, a.poses[f], pa.data(), qa.data());
    pose_scene(scene, how_b, b.poses[f], pb.data(), qb.data());
    for (size_t i = 0; i < 3 * n; ++i) {
      e.position += double(pa[i] - pb[i]) * double(pa[i] - pb[i]);
      e.displacement += double(pb[i] - r[i]) * double(pb[i] - r[i]);
    }
    for (const cine::GraphEdge& g : pairs.edges)
      for (int c = 0; c < 3; ++c) {
        const size_t i = 3 * g.a + size_t(c), j = 3 * g.b + size_t(c);
        const double da = double(pa[i]) - pa[j], db = double(pb[i]) - pb[j], d0 = double(r[i]) - r[j];
        e.local += (da - db) * (da - db);
        e.local_motion += (db - d0) * (db - d0);
      }
    count += n, pair_count += pairs.edges.size();
  }
  e.position = std::sqrt(e.position / double(count)), e.displacement = std::sqrt(e.displacement / double(count));
  e.local = std::sqrt(e.local / double(pair_count)), e.local_motion = std::sqrt(e.local_motion / double(pair_count));
  return e;
}

}  // namespace

// Seam ratios (cine/physics/loop_seam.h) and cost of each loop mode on the demo project.
void bench_loop_modes(int runs, nlohmann::json& out) {
  const auto project_path = cine::test::source_path("assets/plant.cine.json");
  auto project = cine::read_project(project_path);
  if (!project) return (void)std::printf("loop modes: %s\n", project.message().c_str());
  auto scene = cine::read_splat_file(cine::project_relative(project_path, project->scene));
  if (!scene) return (void)std::printf("loop modes: %s\n", scene.message().c_str());
  auto model = cine::build_physics_model(*scene, project->model);
  if (!model) return (void)std::printf("loop modes: %s\n", model.message().c_str());
  double blend_wall = 0, blend_cpu = 0;
  for (auto mode : {cine::LoopMode::blend, cine::LoopMode::pingpong, cine::LoopMode::forward, cine::LoopMode::periodic}) {
    cine::LoopParams lp = project->loop;
    lp.mode = mode;
    std::vector<double> wall, cpu;
    cine::Result<cine::LoopTrajectory> loop = cine::fail("not run");
    for (int r = 0; r < runs; ++r) {
      const auto t0 = Clock::now();
      const double c0 = process_cpu_seconds();
      loop = cine::simulate_loop(*model, lp);
      cpu.push_back(process_cpu_seconds() - c0);
      wall.push_back(seconds_since(t0));
    }
    if (!loop) return (void)std::printf("loop modes: %s\n", loop.message().c_str());
    const cine::LoopSeam s = cine::measure_loop_seam(*model, *loop);
    if (mode == cine::LoopMode::blend) blend_wall = median(wall), blend_cpu = median(cpu);
    std::printf("loop %-8s plant project, %d frames, %zu clusters: median RMS frame step %.3g scene units; step across the wrap %.2fx its median, velocity change "
                "%.2fx (largest anywhere %.2fx at frame %d); median %.4f s wall (%.2fx blend), %.4f s CPU (%.2fx blend)%s%s\n",
                cine::loop_mode_name(mode), lp.frames, model->cluster_count(), s.median_step, s.step_ratio, s.accel_ratio,
                s.worst_accel_ratio, s.worst_accel_frame, median(wall), median(wall) / blend_wall, median(cpu),
                median(cpu) / blend_cpu,
                mode == cine::LoopMode::periodic ? (", " + std::to_string(loop->cycles) + " cycles, residual " +
                                                    std::to_string(loop->residual)).c_str() : "",
                mode == cine::LoopMode::periodic && s.step_ratio <= 1.2 && s.accel_ratio <= 1.2 && median(cpu) <= 4 * blend_cpu
                    ? " [target <= 1.2x, <= 4x blend: met]" : "");
    out["loop_modes"][cine::loop_mode_name(mode)] = {
        {"median_step", s.median_step}, {"step_ratio", s.step_ratio}, {"accel_ratio", s.accel_ratio}, {"worst_accel_ratio", s.worst_accel_ratio},
        {"median_s", median(wall)}, {"cpu_s", median(cpu)}, {"cycles", loop->cycles}, {"residual", loop->residual}};
  }
}

int main(int argc, char** argv) {
  std::string json_path;
  int runs = 5;
  bool loops_only = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--json") && i + 1 < argc) json_path = argv[++i];
    else if (!std::strcmp(argv[i], "--runs") && i + 1 < argc) runs = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--loops")) loops_only = true;
  }
  nlohmann::json out;
  out["threads"] = cine::thread_count();
  std::printf("bench_physics: %d threads, %d runs per median\n", cine::thread_count(), runs);
  bench_loop_modes(runs, out);
  if (loops_only) {
    if (!json_path.empty()) std::ofstream(json_path) << out.dump(2) << "\n";
    return 0;
  }

  // ---- model build ------------------------------------------------------------------------
  const cine::SplatScene plant = cine::make_demo_plant(1);
  const double voxel = 0.045;
  {
    std::vector<double> tot, cl, ms, bg;
    Build b;
    for (int r = 0; r < runs; ++r) {
      b = time_build(plant, plant_inputs(voxel));
      tot.push_back(b.total), cl.push_back(b.cluster), ms.push_back(b.mass), bg.push_back(b.bodies_graph);
    }
    std::printf("model build, plant %zu Gaussians -> %zu clusters, %zu edges: median %.3f s (mass %.4f, clustering %.3f, bodies+graph %.4f) [target < 0.5 s: %s]\n",
                plant.size(), b.clusters, b.edges, median(tot), median(ms), median(cl), median(bg), median(tot) < 0.5 ? "met" : "MISSED");
    out["build_100k"] = {{"gaussians", plant.size()}, {"clusters", b.clusters}, {"edges", b.edges}, {"median_s", median(tot)},
                         {"mass_s", median(ms)}, {"clustering_s", median(cl)}, {"bodies_graph_s", median(bg)}};
  }
  {
    const cine::SplatScene big = cine::make_demo_plant_grid(10);
    std::vector<double> tot, cl;
    Build b;
    const int big_runs = std::max(1, std::min(runs, 3));
    for (int r = 0; r < big_runs; ++r) {
      b = time_build(big, plant_inputs(voxel));
      tot.push_back(b.total), cl.push_back(b.cluster);
    }
    std::printf("model build, 10 plants %zu Gaussians -> %zu clusters: median %.3f s (clustering %.3f) [target < 5 s: %s]; ratio to 100k %.1fx for %.1fx Gaussians\n",
                big.size(), b.clusters, median(tot), median(cl), median(tot) < 5 ? "met" : "MISSED",
                median(tot) / out["build_100k"]["median_s"].get<double>(), double(big.size()) / double(plant.size()));
    out["build_1m"] = {{"gaussians", big.size()}, {"clusters", b.clusters}, {"median_s", median(tot)}, {"clustering_s", median(cl)}};

    // ---- per-Gaussian update vs memory bandwidth (1M Gaussians: larger than the caches) ------
    const size_t n = big.size();
    auto model = cine::build_physics_model(big, plant_inputs(voxel));
    std::vector<cine::ClusterPose> poses(model->cluster_count());
    for (size_t k = 0; k < poses.size(); ++k) poses[k].t[0] = 1e-3f * float(k % 7), poses[k].q[1] = 0.01f;
    std::vector<float> op(3 * n), oq(4 * n);
    // Playback applies poses to the scene regrouped by cluster (cine/physics/cluster_order.h); the file's
    // order is timed too, to show what the regrouping buys.
    const cine::ClusterOrder order = cine::order_by_cluster(model->clustering.label, model->cluster_count());
    const cine::SplatScene playback = cine::gathered(big, order.source);
    size_t runs_of_one_cluster = 1;
    for (size_t i = 1; i < n; ++i) runs_of_one_cluster += model->clustering.label[i] != model->clustering.label[i - 1];
    // Copy bandwidth: 256 MiB buffers, memcpy on one thread and a parallel chunked copy. The
    // machine is shared and its load changes from second to second, so each repetition times the
    // update and both copies back to back, and the ratio is the median of the per-repetition ratios.
    const size_t cb = size_t(256) << 20;
    std::vector<char> src(cb, 1), dst(cb, 0);
    const double bytes = double(cine::apply_bytes_per_gaussian()) * double(n);
    std::vector<double> tapply, tfile, tcopy, tpar, ratios;
    for (int r = 0; r < runs + 1; ++r) {
      auto t = Clock::now();
      cine::apply_cluster_poses(n, playback.positions.data(), playback.rotations.data(), order.cluster_of.data(), poses.data(), op.data(), oq.data());
      const double ta = seconds_since(t);
      t = Clock::now();
      cine::apply_cluster_poses(n, big.positions.data(), big.rotations.data(), model->clustering.label.data(), poses.data(), op.data(), oq.data());
      const double tf = seconds_since(t);
      t = Clock::now();
      std::memcpy(dst.data(), src.data(), cb);
      const double tc = seconds_since(t);
      t = Clock::now();
      cine::parallel_for(cb, size_t(4) << 20, [&](size_t b0, size_t e0) { std::memcpy(dst.data() + b0, src.data() + b0, e0 - b0); });
      const double tp = seconds_since(t);
      if (r == 0) continue;  // first run: page faults of the outputs
      tapply.push_back(ta), tfile.push_back(tf), tcopy.push_back(tc), tpar.push_back(tp);
      ratios.push_back((bytes / ta) / std::max(2.0 * double(cb) / tc, 2.0 * double(cb) / tp));
    }
    const double apply_gbs = bytes / median(tapply) / 1e9, file_gbs = bytes / median(tfile) / 1e9;
    const double copy_gbs = 2.0 * double(cb) / median(tcopy) / 1e9, par_gbs = 2.0 * double(cb) / median(tpar) / 1e9;
    const double ratio = median(ratios);
    std::printf("pose update, %zu Gaussians in %zu clusters, %zu bytes each (read pos 12 + rot 16 + cluster 4, write 12 + 16), %s path:\n"
                "  playback (cluster) order: median %.4f s = %.2f GB/s\n"
                "  file order (%zu runs of one cluster, mean %.1f Gaussians): median %.4f s = %.2f GB/s\n"
                "  copy bandwidth: memcpy %.2f GB/s, parallel copy %.2f GB/s\n"
                "  playback ratio to the best copy of the same repetition: median %.2f (range %.2f-%.2f) [target >= 0.5: %s]\n",
                n, model->cluster_count(), cine::apply_bytes_per_gaussian(), __builtin_cpu_supports("avx2") ? "AVX2" : "4-wide",
                median(tapply), apply_gbs, runs_of_one_cluster, double(n) / double(runs_of_one_cluster), median(tfile), file_gbs,
                copy_gbs, par_gbs, ratio, *std::min_element(ratios.begin(), ratios.end()),
                *std::max_element(ratios.begin(), ratios.end()), ratio >= 0.5 ? "met" : "MISSED");
    out["apply"] = {{"gaussians", n}, {"bytes_per_gaussian", cine::apply_bytes_per_gaussian()}, {"median_s", median(tapply)},
                    {"gb_per_s", apply_gbs}, {"file_order_gb_per_s", file_gbs}, {"file_order_mean_run", double(n) / double(runs_of_one_cluster)},
                    {"memcpy_gb_per_s", copy_gbs}, {"parallel_copy_gb_per_s", par_gbs}, {"ratio_to_copy", ratio}};
  }

  // ---- 48-frame loop on ~1k clusters -------------------------------------------------------
  double full_loop_s = 0;
  {
    for (auto integ : {cine::Integrator::implicit_euler, cine::Integrator::semi_implicit_euler, cine::Integrator::explicit_euler}) {
      auto in = plant_inputs(voxel);
      in.physics.integrator = integ;
      auto model = cine::build_physics_model(plant, in);
      std::vector<double> t, cpu;
      bool ok = true;
      std::string msg;
      for (int r = 0; r < runs; ++r) {
        auto s = Clock::now();
        const double c0 = process_cpu_seconds();
        auto loop = cine::simulate_loop(*model, {48, 24.0, cine::LoopMode::blend});
        cpu.push_back(process_cpu_seconds() - c0);
        t.push_back(seconds_since(s));
        if (!loop) ok = false, msg = loop.message();
      }
      std::printf("48-frame loop (forward + backward, blend), %zu Gaussians in %zu clusters, %s: median %.4f s (min %.4f; CPU %.4f s over all threads) %s [target < 0.1 s: %s]\n",
                  plant.size(), model->cluster_count(), cine::integrator_name(integ), median(t), *std::min_element(t.begin(), t.end()), median(cpu),
                  ok ? "" : ("FAILED: " + msg.substr(0, 120)).c_str(), median(t) < 0.1 ? "met" : "MISSED");
      out["loop48"][cine::integrator_name(integ)] = {{"clusters", model->cluster_count()}, {"median_s", median(t)}, {"min_s", *std::min_element(t.begin(), t.end())},
                                                     {"cpu_s", median(cpu)}, {"ok", ok}};
      if (integ == cine::Integrator::implicit_euler) full_loop_s = median(t);
    }
  }

  // ---- local (kNN) vs global (all-pairs) cluster graph on the plant ---------------------------
  {
    for (auto mode : {cine::GraphMode::knn, cine::GraphMode::global}) {
      auto in = plant_inputs(voxel);
      in.graph.mode = mode;
      std::vector<double> tb, tl;
      cine::Result<cine::PhysicsModel> model = cine::fail("not built");
      for (int r = 0; r < runs; ++r) {
        auto s = Clock::now();
        model = cine::build_physics_model(plant, in);
        tb.push_back(seconds_since(s));
      }
      bool ok = true;
      for (int r = 0; r < runs; ++r) {
        auto s = Clock::now();
        auto loop = cine::simulate_loop(*model, {48, 24.0, cine::LoopMode::blend});
        tl.push_back(seconds_since(s));
        ok = ok && bool(loop);
      }
      const char* name = mode == cine::GraphMode::knn ? "knn" : "global";
      std::printf("cluster graph %-6s (plant, %zu clusters): %7zu edges, model build median %.3f s, 48-frame loop median %.4f s%s\n", name,
                  model->cluster_count(), model->graph.edges.size(), median(tb), median(tl), ok ? "" : " FAILED");
      out["graph_mode"][name] = {{"clusters", model->cluster_count()}, {"edges", model->graph.edges.size()},
                                 {"build_median_s", median(tb)}, {"loop48_median_s", median(tl)}, {"ok", ok}};
    }
  }

  // ---- skinned vs rigid pose update on the plant (97k Gaussians) -------------------------------
  {
    const auto model = *cine::build_physics_model(plant, plant_inputs(voxel));
    const auto traj = *cine::simulate_loop(model, {48, 24.0, cine::LoopMode::blend});
    const auto& poses = traj.poses[24];  // mid-loop: the largest motion
    auto tw = Clock::now();
    const auto weights = *cine::skinning_weights(plant, model);
    const double weights_s = seconds_since(tw);
    // Both in playback (cluster) order, as playback would run them.
    const cine::ClusterOrder order = cine::order_by_cluster(model.clustering.label, model.cluster_count());
    const cine::SplatScene playback = cine::gathered(plant, order.source);
    const cine::SkinningWeights playback_weights = cine::gathered(weights, order.source);
    const size_t n = plant.size();
    size_t blended = 0;
    for (size_t i = 0; i < n; ++i) blended += weights.weight[i * cine::kSkinningInfluences] < 1.0f;
    std::vector<float> op(3 * n), oq(4 * n);
    std::vector<double> trigid, tskin, ratios;
    for (int r = 0; r < 4 * runs + 1; ++r) {
      auto t = Clock::now();
      cine::apply_cluster_poses(n, playback.positions.data(), playback.rotations.data(), order.cluster_of.data(), poses.data(), op.data(), oq.data());
      const double a = seconds_since(t);
      t = Clock::now();
      cine::apply_skinned_poses(n, playback.positions.data(), playback.rotations.data(), playback_weights, poses.data(), op.data(), oq.data());
      const double b = seconds_since(t);
      if (r == 0) continue;  // first run: page faults of the outputs
      trigid.push_back(a), tskin.push_back(b), ratios.push_back(b / a);
    }
    const double ns_rigid = 1e9 * median(trigid) / double(n), ns_skin = 1e9 * median(tskin) / double(n);
    std::printf("pose update, plant %zu Gaussians (%.1f%% blend more than one cluster; weights built in %.3f s): rigid %.2f ns/Gaussian, "
                "skinned (%d influences) %.2f ns/Gaussian: %.1fx the rigid cost (median of per-repetition ratios)\n",
                n, 100.0 * double(blended) / double(n), weights_s, ns_rigid, cine::kSkinningInfluences, ns_skin, median(ratios));
    out["skinning_cost"] = {{"gaussians", n}, {"blended_fraction", double(blended) / double(n)}, {"weights_s", weights_s},
                            {"rigid_ns_per_gaussian", ns_rigid}, {"skinned_ns_per_gaussian", ns_skin}, {"ratio", median(ratios)}};
  }

  // ---- a field reaching ~10% of the scene -----------------------------------------------------
  {
    auto in = plant_inputs(voxel);
    auto local = plant_wind(3e-4);
    local.region.global = false;
    local.region.center = cine::Vec3d(0.25, 0.0, 0.55);
    local.region.radius = 0.09;
    local.region.falloff = 0.05;
    in.fields = {local};
    auto model = cine::build_physics_model(plant, in);
    size_t reached = 0, movable = 0;
    for (size_t k = 0; k < model->cluster_count(); ++k) reached += model->influenced[k], movable += !model->pinned[k];
    std::vector<double> t;
    size_t active_end = 0;
    for (int r = 0; r < runs; ++r) {
      auto s = Clock::now();
      auto loop = cine::simulate_loop(*model, {48, 24.0, cine::LoopMode::blend});
      t.push_back(seconds_since(s));
    }
    auto fwd = cine::run_frames(*model, cine::rest_state(*model), 48);
    for (auto a : fwd.last_good.active) active_end += a;
    const double frac = double(reached) / double(movable);
    std::printf("local field: reaches %zu of %zu movable clusters (%.1f%%), %zu active after 48 frames; loop median %.4f s = %.1f%% of the global field's %.4f s\n",
                reached, movable, 100 * frac, active_end, median(t), 100 * median(t) / full_loop_s, full_loop_s);
    out["local_field"] = {{"reached_clusters", reached}, {"movable_clusters", movable}, {"active_after_48", active_end},
                          {"median_s", median(t)}, {"ratio_to_global", median(t) / full_loop_s}};
  }

  // ---- accuracy: clustered vs per-Gaussian reference at small dt ------------------------------
  {
    // Every 20th Gaussian of the plant (~5k): small enough for the per-Gaussian reference.
    std::vector<uint32_t> every_20th;
    for (size_t i = 0; i < plant.size(); i += 20) every_20th.push_back(uint32_t(i));
    const cine::SplatScene sub = cine::gathered(plant, every_20th);
    auto make = [&](bool per_gaussian, int substeps, cine::ForceSampling sampling, bool restore,
                    cine::GraphMode graph = cine::GraphMode::knn) {
      auto in = plant_inputs(voxel);
      in.graph.mode = graph;
      in.per_gaussian = per_gaussian;
      in.physics.steps_per_frame = substeps;
      in.physics.sampling = sampling;
      in.physics.restore_orientation = restore;
      return std::move(*cine::build_physics_model(sub, in));
    };
    const cine::LoopParams lp{48, 24.0, cine::LoopMode::forward};
    auto t0 = Clock::now();
    const auto ref_model = make(true, 10, cine::ForceSampling::per_gaussian, true);
    const auto ref = *cine::simulate_loop(ref_model, lp);
    const double ref_s = seconds_since(t0);
    struct Case { const char* name; bool per_g; int sub; cine::ForceSampling samp; bool restore; cine::GraphMode graph = cine::GraphMode::knn; };
    const Case cases[] = {
        {"clustered, dt=0.1, sigma-point forces (default)", false, 1, cine::ForceSampling::sigma_points, true},
        {"clustered, dt=0.1, per-Gaussian forces", false, 1, cine::ForceSampling::per_gaussian, true},
        {"clustered, dt=0.01, per-Gaussian forces", false, 10, cine::ForceSampling::per_gaussian, true},
        {"per-Gaussian, dt=0.1", true, 1, cine::ForceSampling::per_gaussian, true},
        {"clustered, dt=0.1, no orientation restore", false, 1, cine::ForceSampling::sigma_points, false},
        {"clustered, dt=0.1, global (all-pairs) cluster graph", false, 1, cine::ForceSampling::sigma_points, true, cine::GraphMode::global},
    };
    // Neighbour pairs for the local error: the Gaussian-level kNN graph (positions only).
    const cine::Graph pairs = cine::gaussian_graph(sub, 8, 0.0, voxel);
    std::printf("accuracy vs per-Gaussian reference (%zu Gaussians, dt = 0.01, %.2f s): RMS position error over 48 forward frames;\n"
                "  local: RMS error of the vectors between %zu neighbour pairs (%% of the reference's RMS change of them)\n",
                sub.size(), ref_s, pairs.edges.size());
    auto report = [&](const char* name, const cine::PhysicsModel& m, const Errors& e, double s) {
      std::printf("  %-52s %5zu clusters: RMS error %.3e (%.1f%% of the reference's RMS displacement %.3e), local %.1f%%", name,
                  m.cluster_count(), e.position, 100 * e.position / e.displacement, e.displacement, 100 * e.local / e.local_motion);
      if (s > 0) std::printf(", %.4f s (%.0fx faster)", s, ref_s / s);
      std::printf("\n");
      out["accuracy"].push_back({{"case", name}, {"clusters", m.cluster_count()}, {"edges", m.graph.edges.size()}, {"rms_error", e.position},
                                 {"reference_rms_displacement", e.displacement}, {"local_rms_error", e.local},
                                 {"reference_local_rms_motion", e.local_motion}, {"seconds", s}, {"speedup", s > 0 ? ref_s / s : 0.0}});
    };
    for (const Case& c : cases) {
      const auto m = make(c.per_g, c.sub, c.samp, c.restore, c.graph);
      auto t = Clock::now();
      const auto traj = *cine::simulate_loop(m, lp);
      const double s = seconds_since(t);
      const Errors e = rms_error(sub, pairs, {&m}, traj, {&ref_model}, ref);
      report(c.name, m, e, s);
    }
    // delta_i of eq. 15 the other way: the default clustered trajectory, each Gaussian posed by the
    // blend of its own and its neighbouring clusters' transforms (cine/physics/skinning.h) instead of its
    // own cluster's alone, at four kernel widths (in voxels; 0.25 is SkinningParams' default).
    {
      const auto m = make(false, 1, cine::ForceSampling::sigma_points, true);
      const auto traj = *cine::simulate_loop(m, lp);
      for (double sigma : {0.15, 0.25, 0.5, 1.0}) {
        cine::SkinningParams sp;
        sp.sigma_voxels = sigma;
        const auto w = *cine::skinning_weights(sub, m, sp);
        char name[96];
        std::snprintf(name, sizeof name, "clustered + skinning, sigma = %.2f voxel", sigma);
        report(name, m, rms_error(sub, pairs, {&m, &w}, traj, {&ref_model}, ref), 0.0);
        out["accuracy"].back()["sigma_voxels"] = sigma;
      }
    }
    // The orientation choice: how far clusters turn in the loop with and without the restoring torque.
    for (bool restore : {true, false}) {
      const auto m = make(false, 1, cine::ForceSampling::sigma_points, restore);
      auto run = cine::run_frames(m, cine::rest_state(m), 48);
      double max_angle = 0;
      for (const auto& st : run.states)
        for (size_t k = 0; k < m.cluster_count(); ++k) max_angle = std::max(max_angle, Eigen::AngleAxisd(st.rotation[k]).angle());
      std::printf("  orientation restore %-3s: largest cluster rotation over 48 frames %.3f rad\n", restore ? "on" : "off", max_angle);
      out["orientation"][restore ? "restore_on_max_angle" : "restore_off_max_angle"] = max_angle;
    }
  }
  if (!json_path.empty()) {
    std::ofstream(json_path) << out.dump(2) << "\n";
    std::printf("wrote %s\n", json_path.c_str());
  }
  return 0;
}
