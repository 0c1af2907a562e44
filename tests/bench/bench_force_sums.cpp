// External force sums (cine/physics/force_sums.h, issue 11 §3): sigma points alone, sigma points
// with the per-Gaussian fallback on clusters where the field is not linear (the default), and
// per-Gaussian sums everywhere. Per scene and field: the clusters the fallback marks, the worst
// force and torque error over every moving cluster a field reaches at the check times and at
// other times (force_sum_error: |dF| / sum |f_i|, |dtau| / sum |r_i| |f_i|), in motion (frames
// 12-48 of the simulation, with the checks in motion and with the marks at rest alone, and how far
// the clusters moved in units of their reach), and the cost of one
// force pass over those clusters (median of --runs), of marking (once per model) and of 48
// simulated frames from rest with and without the fallback.
// Scenes: the demo plant (its project's gusty wind; a spiral about the stem) and the shared-data
// donut (45,624 Gaussians of a real capture, skipped when absent) under a spiral about its axis,
// a wind whose region's falloff edge crosses it, and noise with cells of about a cluster; the
// lab's donut and guitar (docs/lab.md) with their projects' fields (skipped when absent).
// Usage: bench_force_sums [--json out.json] [--runs N]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cine/io/splat_io.h"
#include "cine/physics/force_sums.h"
#include "cine/physics/sim.h"
#include "cine/physics/sim_stages.h"
#include "cine/project/project.h"
#include "test_support.h"

namespace {

using Clock = std::chrono::steady_clock;

struct Case {
  std::string name;
  const cine::SplatScene* scene;
  cine::ModelInputs inputs;
};

enum class Sum { sigma, adaptive, per_gaussian };

double force_pass_seconds(const cine::PhysicsModel& m, const std::vector<size_t>& clusters, Sum how, int runs) {
  std::vector<double> t;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  volatile double sink = 0;
  for (int r = 0; r < runs; ++r) {
    const auto t0 = Clock::now();
    double acc = 0;
    for (size_t k : clusters) {
      const auto s = how == Sum::sigma ? cine::sigma_point_sum(m, k, m.bodies.com[k], I, 0.3)
                     : how == Sum::adaptive ? cine::external_sum(m, k, m.bodies.com[k], I, 0.3)
                                            : cine::per_gaussian_sum(m, k, m.bodies.com[k], I, 0.3);
      acc += s.force.x() + s.torque.y();
    }
    sink = sink + acc;
    t.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
  }
  return cine::test::median(t);
}

}  // namespace

int main(int argc, char** argv) {
  std::string json_path;
  int runs = 9;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--json") && i + 1 < argc) json_path = argv[++i];
    else if (!std::strcmp(argv[i], "--runs") && i + 1 < argc) runs = std::max(1, std::atoi(argv[++i]));
  }
  const auto project_path = cine::test::source_path("assets/plant.cine.json");
  auto project = cine::read_project(project_path);
  if (!project) return std::printf("%s\n", project.message().c_str()), 1;
  auto plant = cine::read_splat_file(cine::project_relative(project_path, project->scene));
  if (!plant) return std::printf("%s\n", plant.message().c_str()), 1;
  std::vector<Case> cases;
  cases.push_back({"plant, project wind", &*plant, project->model});
  {
    cine::ModelInputs in = project->model;
    cine::FieldSpec spiral;
    spiral.type = cine::FieldType::spiral;
    spiral.center = cine::Vec3d(0, 0, 0.3);
    spiral.axis = cine::Vec3d(0, 0, 1);
    spiral.tangential = 1.0;
    spiral.strength = 4e-5;
    in.fields = {spiral};
    cases.push_back({"plant, spiral about the stem", &*plant, in});
  }
  cine::SplatScene donut;
  const auto donut_path = cine::test::shared_data("ply/donut-sh0.ply");
  if (std::filesystem::exists(donut_path)) {
    auto d = cine::read_splat_file(donut_path);
    if (!d) return std::printf("%s\n", d.message().c_str()), 1;
    donut = std::move(*d);
    const cine::Vec3d c = donut.bounds().center().cast<double>();
    const double size = donut.bounds().size().norm();
    cine::ModelInputs in;
    in.physics.active_set = false;
    cine::FieldSpec spiral;
    spiral.type = cine::FieldType::spiral;
    spiral.center = c;
    spiral.axis = cine::Vec3d(0, 0, 1);
    spiral.tangential = 1.0;
    spiral.radial = 0.3;
    spiral.strength = 1e-5;
    cine::FieldSpec edge;
    edge.type = cine::FieldType::wind;
    edge.direction = cine::Vec3d(0, 1, 0);
    edge.strength = 1e-5;
    edge.region.global = false;
    edge.region.center = c + cine::Vec3d(0.25 * size, 0, 0);
    edge.region.radius = 0.15 * size;
    edge.region.falloff = 0.1 * size;
    cine::FieldSpec noise;
    noise.type = cine::FieldType::noise;
    noise.strength = 1e-5;
    noise.frequency = 1.0;
    noise.noise_scale = size / 20;  // about one cluster (voxel = diagonal / 20)
    for (auto [name, f] : {std::pair{"donut, spiral about its axis", spiral}, std::pair{"donut, wind region edge", edge},
                           std::pair{"donut, noise (cells ~ a cluster)", noise}}) {
      in.fields = {f};
      cases.push_back({name, &donut, in});
    }
  } else {
    std::printf("donut: %s absent, skipped\n", donut_path.c_str());
  }
  // The lab's other scenes with their projects' fields (assets/lab; docs/lab.md).
  std::vector<cine::SplatScene> lab_scenes;
  lab_scenes.reserve(2);
  for (const char* name : {"donut", "guitar"}) {
    const auto path = cine::test::source_path(std::string("assets/lab/") + name + ".cine.json");
    auto p = cine::read_project(path);
    if (!p) return std::printf("%s\n", p.message().c_str()), 1;
    const auto scene_path = cine::project_relative(path, p->scene);
    if (!std::filesystem::exists(scene_path)) {
      std::printf("%s: %s absent, skipped\n", name, scene_path.c_str());
      continue;
    }
    auto sc = cine::read_splat_file(scene_path);
    if (!sc) return std::printf("%s\n", sc.message().c_str()), 1;
    lab_scenes.push_back(std::move(*sc));
    cases.push_back({std::string(name) + ", its lab project", &lab_scenes.back(), p->model});
  }
  nlohmann::json out;
  const std::vector<double> other_times = {0.3, 2.2, 3.7, 5.1, 7.3, 9.9};
  for (const Case& c : cases) {
    auto m = cine::build_physics_model(*c.scene, c.inputs);
    if (!m) return std::printf("%s: %s\n", c.name.c_str(), m.message().c_str()), 1;
    std::vector<size_t> clusters;
    for (size_t k = 0; k < m->cluster_count(); ++k)
      if (!m->pinned[k] && m->influenced[k]) clusters.push_back(k);
    const auto t0 = Clock::now();
    cine::mark_nonlinear_clusters(*m);
    const double mark_s = std::chrono::duration<double>(Clock::now() - t0).count();
    size_t marked = 0, parts = 0, gaussians = 0, marked_gaussians = 0;
    for (size_t k : clusters) {
      marked += m->exact_sum[k] != cine::kSumSigmaPoints;
      parts += m->exact_sum[k] == cine::kSumParts;
      gaussians += m->clustering.size_of(int(k));
      if (m->exact_sum[k]) marked_gaussians += m->clustering.size_of(int(k));
    }
    // Worst errors: sigma points alone and with the fallback, at the check times and at others.
    double sigma_worst = 0, adaptive_check = 0, adaptive_other = 0;
    const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
    for (size_t k : clusters) {
      auto worst = [](const cine::ForceSumError& e) { return std::max(e.force, e.torque); };
      for (double t : cine::nonlinearity_check_times()) {
        sigma_worst = std::max(sigma_worst, worst(cine::force_sum_error(*m, k, t, cine::sigma_point_sum(*m, k, m->bodies.com[k], I, t))));
        adaptive_check = std::max(adaptive_check, worst(cine::force_sum_error(*m, k, t, cine::external_sum(*m, k, m->bodies.com[k], I, t))));
      }
      for (double t : other_times)
        adaptive_other = std::max(adaptive_other, worst(cine::force_sum_error(*m, k, t, cine::external_sum(*m, k, m->bodies.com[k], I, t))));
    }
    const double ts = force_pass_seconds(*m, clusters, Sum::sigma, runs);
    const double ta = force_pass_seconds(*m, clusters, Sum::adaptive, runs);
    const double tp = force_pass_seconds(*m, clusters, Sum::per_gaussian, runs);
    // What a simulation pays: 48 frames from rest (implicit Euler), sigma points alone vs fallback.
    cine::RunResult moved;
    auto loop_seconds = [&](const cine::PhysicsModel& model) {
      std::vector<double> v;
      for (int r = 0; r < std::max(1, runs / 3); ++r) {
        const auto l0 = Clock::now();
        auto run = cine::run_frames(model, cine::rest_state(model), 48);
        v.push_back(std::chrono::duration<double>(Clock::now() - l0).count());
        if (!run.ok) std::printf("%s: %s\n", c.name.c_str(), run.message.c_str());
        moved = std::move(run);
      }
      return cine::test::median(v);
    };
    cine::PhysicsModel sigma_only = *m;
    sigma_only.exact_sum.clear();  // sigma points everywhere, never re-checked
    const double ls = loop_seconds(sigma_only), la = loop_seconds(*m);
    // In motion: the fallback against the per-Gaussian sums at the simulated states (x, R) of
    // frames 12, 24, 36 and 48 (the marking saw the clusters at rest only).
    // With the checks in motion (the state's sums, as the next step uses them) and with the
    // marks at rest alone.
    double moved_worst = 0, moved_reach = 0, rest_marks_worst = 0;
    size_t flagged = 0;
    for (size_t f : {size_t(11), size_t(23), size_t(35), size_t(47)}) {
      if (f >= moved.states.size()) break;
      cine::SimState st = moved.states[f];
      cine::recheck_sums_in_motion(*m, cine::moving_clusters(*m, st), st.time, st);
      flagged = size_t(std::count(st.sum_per_gaussian.begin(), st.sum_per_gaussian.end(), 1));
      for (size_t k : clusters) {
        const Eigen::Matrix3d Rk = st.rotation[k].toRotationMatrix();
        const auto e0 = cine::force_sum_error(*m, k, st.position[k], Rk, st.time,
                                              cine::external_sum(*m, k, st.position[k], Rk, st.time));
        rest_marks_worst = std::max({rest_marks_worst, e0.force, e0.torque});
        // How far it moved, in units of the reach the marking checks around rest (force_sums.cpp).
        const cine::Vec3d mean = m->bodies.offset_sum[k] / m->bodies.count[k];
        double reach = 0;
        for (int j = 0; j < 6; ++j) reach = std::max(reach, (m->sample_offset[6 * k + j] - mean).norm());
        if (reach > 0) moved_reach = std::max(moved_reach, (st.position[k] - m->bodies.com[k]).norm() / reach);
        const Eigen::Matrix3d R = st.rotation[k].toRotationMatrix();
        const auto sum = cine::external_sum(*m, k, st.position[k], R, st.time, cine::sum_mode(*m, st, k));
        const auto e = cine::force_sum_error(*m, k, st.position[k], R, st.time, sum);
        moved_worst = std::max({moved_worst, e.force, e.torque});
      }
    }
    std::printf("%-34s %5zu clusters (%zu Gaussians): %zu marked (%zu split into parts; %.1f%% of the Gaussians); worst error sigma points %.2f%%, "
                "with fallback %.3f%% (check times) / %.3f%% (other times, in motion: %.3f%%; rest marks alone %.3f%%; moved up to %.2f reach, %zu per Gaussian at frame 48) [target <= 1%%: %s]; force pass sigma %.3g ms, "
                "fallback %.3g ms (%.2fx) [target <= 1.5x: %s], per-Gaussian %.3g ms (%.1fx); marking %.3g ms; 48 frames %.3g s vs %.3g s sigma only (%.2fx) [target <= 1.5x: %s]\n",
                c.name.c_str(), clusters.size(), gaussians, marked, parts, 100.0 * double(marked_gaussians) / double(std::max<size_t>(1, gaussians)),
                100 * sigma_worst, 100 * adaptive_check, 100 * adaptive_other, 100 * moved_worst, 100 * rest_marks_worst, moved_reach, flagged,
                std::max({adaptive_check, adaptive_other, moved_worst}) <= 0.01 ? "met" : "MISSED", 1e3 * ts, 1e3 * ta, ta / ts,
                ta <= 1.5 * ts ? "met" : "MISSED", 1e3 * tp, tp / ts, 1e3 * mark_s, la, ls, la / ls, la <= 1.5 * ls ? "met" : "MISSED");
    out[c.name] = {{"clusters", clusters.size()}, {"marked", marked}, {"parts", parts}, {"sigma_worst", sigma_worst},
                   {"fallback_worst_check_times", adaptive_check}, {"fallback_worst_other_times", adaptive_other}, {"fallback_worst_in_motion", moved_worst}, {"moved_reach", moved_reach}, {"rest_marks_worst_in_motion", rest_marks_worst}, {"flagged_frame48", flagged},
                   {"sigma_s", ts}, {"fallback_s", ta}, {"per_gaussian_s", tp}, {"mark_s", mark_s},
                   {"frames48_fallback_s", la}, {"frames48_sigma_s", ls}};
  }
  if (!json_path.empty()) std::ofstream(json_path) << out.dump(2) << "\n";
  return 0;
}
