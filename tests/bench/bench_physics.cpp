// Physics: model build (mass + clustering + graph) for the demo plant (~100k Gaussians) and ten
// plants (~1M); a 48-frame loop (forward + backward) on ~1k clusters per integrator; the
// per-Gaussian pose update's GB/s against this machine's copy bandwidth measured in the same run;
// a field touching ~10% of the scene vs a global one; accuracy of the clustered simulation against
// the per-Gaussian one at small dt (the trusted reference); the orientation-restoring choice.
// Prints medians and ratios, writes JSON to --json. Usage: bench_physics [--json out.json] [--runs N]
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

#include "cine/apply.h"
#include "cine/cluster_order.h"
#include "cine/demo_scene.h"
#include "cine/loop.h"
#include "cine/mass.h"
#include "cine/parallel.h"
#include "cine/sim.h"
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

// RMS over Gaussians and frames of the distance between two posed trajectories, and the RMS
// displacement of the reference from rest.
std::pair<double, double> rms_error(const cine::SplatScene& scene, const cine::PhysicsModel& ma,
                                    const cine::LoopTrajectory& a, const cine::PhysicsModel& mb,
                                    const cine::LoopTrajectory& b) {
  const size_t n = scene.size();
  std::vector<float> pa(3 * n), pb(3 * n), qa(4 * n), qb(4 * n);
  double err = 0, disp = 0;
  size_t count = 0;
  for (size_t f = 0; f < a.poses.size(); ++f) {
    cine::apply_cluster_poses(n, scene.positions.data(), scene.rotations.data(), ma.clustering.label.data(), a.poses[f].data(), pa.data(), qa.data());
    cine::apply_cluster_poses(n, scene.positions.data(), scene.rotations.data(), mb.clustering.label.data(), b.poses[f].data(), pb.data(), qb.data());
    for (size_t i = 0; i < 3 * n; ++i) {
      err += double(pa[i] - pb[i]) * double(pa[i] - pb[i]);
      disp += double(pb[i] - scene.positions[i]) * double(pb[i] - scene.positions[i]);
    }
    count += n;
  }
  return {std::sqrt(err / double(count)), std::sqrt(disp / double(count))};
}

}  // namespace

int main(int argc, char** argv) {
  std::string json_path;
  int runs = 5;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--json") && i + 1 < argc) json_path = argv[++i];
    else if (!std::strcmp(argv[i], "--runs") && i + 1 < argc) runs = std::max(1, std::atoi(argv[++i]));
  }
  nlohmann::json out;
  out["threads"] = cine::thread_count();
  std::printf("bench_physics: %d threads, %d runs per median\n", cine::thread_count(), runs);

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
    // Playback applies poses to the scene regrouped by cluster (cine/cluster_order.h); the file's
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
    cine::SplatScene sub;
    for (size_t i = 0; i < plant.size(); i += 20) {
      sub.positions.insert(sub.positions.end(), &plant.positions[3 * i], &plant.positions[3 * i + 3]);
      sub.log_scales.insert(sub.log_scales.end(), &plant.log_scales[3 * i], &plant.log_scales[3 * i + 3]);
      sub.rotations.insert(sub.rotations.end(), &plant.rotations[4 * i], &plant.rotations[4 * i + 4]);
      sub.opacity_logits.push_back(plant.opacity_logits[i]);
      sub.sh.insert(sub.sh.end(), &plant.sh[3 * i], &plant.sh[3 * i + 3]);
    }
    auto make = [&](bool per_gaussian, int substeps, cine::ForceSampling sampling, bool restore) {
      auto in = plant_inputs(voxel);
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
    struct Case { const char* name; bool per_g; int sub; cine::ForceSampling samp; bool restore; };
    const Case cases[] = {
        {"clustered, dt=0.1, sigma-point forces (default)", false, 1, cine::ForceSampling::sigma_points, true},
        {"clustered, dt=0.1, per-Gaussian forces", false, 1, cine::ForceSampling::per_gaussian, true},
        {"clustered, dt=0.01, per-Gaussian forces", false, 10, cine::ForceSampling::per_gaussian, true},
        {"per-Gaussian, dt=0.1", true, 1, cine::ForceSampling::per_gaussian, true},
        {"clustered, dt=0.1, no orientation restore", false, 1, cine::ForceSampling::sigma_points, false},
    };
    std::printf("accuracy vs per-Gaussian reference (%zu Gaussians, dt = 0.01, %.2f s): RMS position error over 48 forward frames\n", sub.size(), ref_s);
    for (const Case& c : cases) {
      const auto m = make(c.per_g, c.sub, c.samp, c.restore);
      auto t = Clock::now();
      const auto traj = *cine::simulate_loop(m, lp);
      const double s = seconds_since(t);
      const auto [err, disp] = rms_error(sub, m, traj, ref_model, ref);
      std::printf("  %-48s %5zu clusters: RMS error %.3e (%.1f%% of the reference's RMS displacement %.3e), %.4f s (%.0fx faster)\n",
                  c.name, m.cluster_count(), err, 100 * err / disp, disp, s, ref_s / s);
      out["accuracy"].push_back({{"case", c.name}, {"clusters", m.cluster_count()}, {"rms_error", err}, {"reference_rms_displacement", disp},
                                 {"seconds", s}, {"speedup", ref_s / s}});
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
