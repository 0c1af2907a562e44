// Should the per-Gaussian simulation (`clustering.per_gaussian`, the reference) use the paper's
// appearance-aware Gaussian-level graph (§3.4.2: kNN on position and colour, graph.h
// gaussian_graph) instead of the spatial kNN graph it builds on its one-Gaussian clusters? On every
// 20th Gaussian of the demo plant (its project's wind, anchors and coefficients, 48 frames forward
// from rest): edges of each graph, how many spatial edges the colour term drops, the RMS position
// difference between the two runs over the spatial run's RMS displacement, the RMS change of the
// vectors between spatial-graph neighbours that join different colours (leaf / stem / soil), and
// the cost. Usage: bench_gaussian_graph [--json out.json] [--color-weight W]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "cine/io/splat_io.h"
#include "cine/physics/cluster.h"
#include "cine/physics/cluster_order.h"
#include "cine/physics/graph.h"
#include "cine/physics/loop.h"
#include "cine/physics/loop_seam.h"
#include "cine/physics/sim.h"
#include "cine/project/project.h"
#include "test_support.h"

namespace {
using Clock = std::chrono::steady_clock;
}

int main(int argc, char** argv) {
  std::string json_path;
  double color_weight = 1.0;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--json") && i + 1 < argc) json_path = argv[++i];
    else if (!std::strcmp(argv[i], "--color-weight") && i + 1 < argc) color_weight = std::atof(argv[++i]);
  }
  const auto project_path = cine::test::source_path("assets/plant.cine.json");
  auto project = cine::read_project(project_path);
  if (!project) return std::printf("%s\n", project.message().c_str()), 1;
  auto plant = cine::read_splat_file(cine::project_relative(project_path, project->scene));
  if (!plant) return std::printf("%s\n", plant.message().c_str()), 1;
  std::vector<uint32_t> every_20th;
  for (size_t i = 0; i < plant->size(); i += 20) every_20th.push_back(uint32_t(i));
  const cine::SplatScene sub = cine::gathered(*plant, every_20th);
  cine::ModelInputs in = project->model;
  in.per_gaussian = true;
  auto spatial = cine::build_physics_model(sub, in);
  if (!spatial) return std::printf("%s\n", spatial.message().c_str()), 1;
  // The same model with the appearance-aware graph (position + colour_weight x voxel x colour).
  cine::PhysicsModel appearance = *spatial;
  appearance.graph = cine::gaussian_graph(sub, in.graph.k, color_weight, in.clustering.voxel_size);
  for (auto& e : appearance.graph.edges) e.rest_length = (spatial->bodies.com[e.a] - spatial->bodies.com[e.b]).norm();
  cine::set_coefficient_terms(appearance);
  std::set<std::pair<uint32_t, uint32_t>> app_edges;
  for (const auto& e : appearance.graph.edges) app_edges.insert({e.a, e.b});
  size_t dropped = 0;
  std::vector<std::pair<uint32_t, uint32_t>> colour_pairs;  // spatial edges between different colours
  for (const auto& e : spatial->graph.edges) {
    dropped += !app_edges.count({e.a, e.b});
    if ((cine::base_color(sub, e.a) - cine::base_color(sub, e.b)).norm() > 0.15f) colour_pairs.push_back({e.a, e.b});
  }
  const cine::LoopParams lp{project->loop.frames, project->loop.fps, cine::LoopMode::forward};
  auto t0 = Clock::now();
  auto a = cine::simulate_loop(*spatial, lp);
  const double ta = std::chrono::duration<double>(Clock::now() - t0).count();
  t0 = Clock::now();
  auto b = cine::simulate_loop(appearance, lp);
  const double tb = std::chrono::duration<double>(Clock::now() - t0).count();
  if (!a || !b) return std::printf("%s %s\n", a ? "" : a.message().c_str(), b ? "" : b.message().c_str()), 1;
  double diff = 0, motion = 0, pair_change_a = 0, pair_change_b = 0;
  for (size_t f = 0; f < a->poses.size(); ++f) {
    diff += std::pow(cine::pose_combination_rms(*spatial, {&a->poses[f], &b->poses[f]}, {1.0, -1.0}), 2);
    motion += std::pow(cine::pose_combination_rms(*spatial, {&a->poses[f]}, {1.0}), 2);
    // A one-Gaussian cluster moves its Gaussian by D p0 + t (p0 its rest position, the centre).
    auto disp = [&](const std::vector<cine::ClusterPose>& poses, uint32_t i) {
      const cine::ClusterPose& p = poses[i];
      const Eigen::Vector3d p0 = spatial->bodies.com[i];
      Eigen::Vector3d d;
      for (int r = 0; r < 3; ++r) d[r] = p.t[r] + p.d[3 * r] * p0[0] + p.d[3 * r + 1] * p0[1] + p.d[3 * r + 2] * p0[2];
      return d;
    };
    for (const auto& [i, j] : colour_pairs) {
      pair_change_a += (disp(a->poses[f], i) - disp(a->poses[f], j)).squaredNorm();
      pair_change_b += (disp(b->poses[f], i) - disp(b->poses[f], j)).squaredNorm();
    }
  }
  const double n_pairs = double(colour_pairs.size() * a->poses.size());
  const double rel = std::sqrt(diff / motion);
  std::printf("per-Gaussian plant subsample, %zu Gaussians: spatial kNN graph %zu edges, appearance-aware (colour weight %g) %zu edges, "
              "%zu spatial edges dropped (%.1f%%); %zu spatial edges join different colours (|dc| > 0.15)\n",
              sub.size(), spatial->graph.edges.size(), color_weight, appearance.graph.edges.size(), dropped,
              100.0 * double(dropped) / double(spatial->graph.edges.size()), colour_pairs.size());
  std::printf("48 frames: RMS position difference %.2f%% of the RMS displacement; RMS change of the different-colour pairs' "
              "vectors %.3g (spatial) vs %.3g (appearance) scene units; %.3f s vs %.3f s\n",
              100 * rel, std::sqrt(pair_change_a / n_pairs), std::sqrt(pair_change_b / n_pairs), ta, tb);
  if (!json_path.empty()) {
    nlohmann::json out = {{"gaussians", sub.size()}, {"spatial_edges", spatial->graph.edges.size()},
                          {"appearance_edges", appearance.graph.edges.size()}, {"dropped", dropped},
                          {"colour_pairs", colour_pairs.size()}, {"relative_difference", rel},
                          {"pair_change_spatial", std::sqrt(pair_change_a / n_pairs)},
                          {"pair_change_appearance", std::sqrt(pair_change_b / n_pairs)}, {"spatial_s", ta}, {"appearance_s", tb}};
    std::ofstream(json_path) << out.dump(2) << "\n";
  }
  return 0;
}
