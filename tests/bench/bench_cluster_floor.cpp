// Why the lab's clustered plant misses its per-Gaussian reference under per_mass (docs/lab.md,
// "On the plant, rigid clusters cannot follow the per_mass motion"). On the lab's full-mode
// subsample of the demo plant (every stride-th Gaussian, ~4,500), under the project's reading and
// under the other one (same wind; only relative errors are compared), it prints:
//   - the project default's RMS position error against the lab's reference (every Gaussian its own
//     body, 10 sub-steps, per-Gaussian force sums, implicit Euler; 48 forward frames), in % of the
//     reference's RMS displacement, as the lab measures it;
//   - the floors of any model that moves each default cluster's Gaussians by one map: the best
//     translation and the best affine map per cluster and frame, least-squares fitted to the
//     reference's own motion. A rigid cluster's motion is an affine map, so its error cannot be
//     below the affine floor;
//   - the reference's RMS displacement of the moving Gaussians by mass quintile (eq. 12 masses).
// Usage: bench_cluster_floor [--json out.json]
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numeric>
#include <vector>

#include "cine/io/splat_io.h"
#include "cine/physics/cluster_order.h"
#include "cine/physics/loop.h"
#include "cine/physics/mass.h"
#include "cine/physics/pose_update.h"
#include "cine/physics/sim.h"
#include "cine/project/project.h"
#include "test_support.h"

namespace {

using namespace cine;

constexpr size_t kLabFullGaussians = 4500;  // app/cli/lab_scenes.cpp, full mode

std::vector<float> posed_positions(const SplatScene& rest, const PhysicsModel& m, const std::vector<ClusterPose>& poses) {
  std::vector<float> p(3 * rest.size()), q(4 * rest.size());
  apply_cluster_poses(rest.size(), rest.positions.data(), rest.rotations.data(), m.clustering.label.data(), poses.data(),
                      p.data(), q.data());
  return p;
}

nlohmann::json measure(const SplatScene& sub, ModelInputs base, const char* reading_name) {
  ModelInputs ri = base;
  ri.per_gaussian = true;
  ri.physics.steps_per_frame = 10;
  ri.physics.sampling = ForceSampling::per_gaussian;
  ri.physics.integrator = Integrator::implicit_euler;
  auto ref_model = build_physics_model(sub, ri);
  auto model = build_physics_model(sub, base);
  if (!ref_model || !model) return {{"error", !ref_model ? ref_model.message() : model.message()}};
  const LoopParams forward{48, 24.0, LoopMode::forward};
  auto ref = simulate_loop(*ref_model, forward);
  auto traj = simulate_loop(*model, forward);
  if (!ref || !traj) return {{"error", !ref ? ref.message() : traj.message()}};
  const size_t n = sub.size();
  const int clusters = int(model->cluster_count());
  const std::vector<int>& label = model->clustering.label;
  const std::vector<double> mass = gaussian_masses(sub, base.physics.mass);
  const float* r0 = sub.positions.data();
  auto at = [](const std::vector<float>& v, size_t i) { return Eigen::Vector3d(v[3 * i], v[3 * i + 1], v[3 * i + 2]); };
  const std::vector<float> rest(r0, r0 + 3 * n);
  std::vector<Eigen::Vector3d> centre(clusters, Eigen::Vector3d::Zero());
  std::vector<double> count(clusters, 0);
  for (size_t i = 0; i < n; ++i) centre[label[i]] += at(rest, i), count[label[i]] += 1;
  for (int c = 0; c < clusters; ++c) centre[c] /= std::max(1.0, count[c]);
  double motion2 = 0, error2 = 0, floor_translation2 = 0, floor_affine2 = 0;
  std::vector<double> displacement2(n, 0.0);
  const size_t frames = std::min(ref->poses.size(), traj->poses.size());
  for (size_t f = 0; f < frames; ++f) {
    const std::vector<float> pr = posed_positions(sub, *ref_model, ref->poses[f]);
    const std::vector<float> pm = posed_positions(sub, *model, traj->poses[f]);
    // Per cluster: u = A (p0 - centre) + t by least squares (normal equations; a tiny ridge keeps
    // clusters of fewer than 4 Gaussians solvable), and the mean u (the best translation).
    std::vector<Eigen::Matrix4d> ata(clusters, Eigen::Matrix4d::Zero());
    std::vector<Eigen::Matrix<double, 4, 3>> atb(clusters, Eigen::Matrix<double, 4, 3>::Zero());
    std::vector<Eigen::Vector3d> mean_u(clusters, Eigen::Vector3d::Zero());
    for (size_t i = 0; i < n; ++i) {
      const int c = label[i];
      Eigen::Vector4d a;
      a << at(rest, i) - centre[c], 1.0;
      const Eigen::Vector3d u = at(pr, i) - at(rest, i);
      ata[c] += a * a.transpose();
      atb[c] += a * u.transpose();
      mean_u[c] += u / count[c];
    }
    std::vector<Eigen::Matrix<double, 4, 3>> fit(clusters);
    for (int c = 0; c < clusters; ++c) {
      Eigen::Matrix4d m = ata[c];
      m.topLeftCorner<3, 3>() += 1e-12 * Eigen::Matrix3d::Identity();
      fit[c] = m.ldlt().solve(atb[c]);
    }
    for (size_t i = 0; i < n; ++i) {
      const int c = label[i];
      Eigen::Vector4d a;
      a << at(rest, i) - centre[c], 1.0;
      const Eigen::Vector3d u = at(pr, i) - at(rest, i);
      motion2 += u.squaredNorm();
      displacement2[i] += u.squaredNorm();
      error2 += (at(pm, i) - at(pr, i)).squaredNorm();
      floor_translation2 += (u - mean_u[c]).squaredNorm();
      floor_affine2 += (u - fit[c].transpose() * a).squaredNorm();
    }
  }
  auto pct = [&](double e2) { return 100 * std::sqrt(e2 / motion2); };
  nlohmann::json out = {{"coefficients", reading_name}, {"clusters", clusters}, {"gaussians", n},
                        {"default_error_pct", pct(error2)}, {"floor_translation_pct", pct(floor_translation2)},
                        {"floor_affine_pct", pct(floor_affine2)}};
  // The reference's motion of the moving Gaussians by mass quintile, lightest first.
  std::vector<size_t> moving;
  for (size_t i = 0; i < n; ++i)
    if (!ref_model->anchored[i]) moving.push_back(i);
  std::sort(moving.begin(), moving.end(), [&](size_t a, size_t b) { return mass[a] < mass[b]; });
  out["quintiles"] = nlohmann::json::array();
  for (size_t q = 0; q < 5; ++q) {
    const size_t lo = q * moving.size() / 5, hi = (q + 1) * moving.size() / 5;
    double s = 0;
    for (size_t j = lo; j < hi; ++j) s += displacement2[moving[j]];
    out["quintiles"].push_back({{"mass_min", mass[moving[lo]]}, {"mass_max", mass[moving[hi - 1]]},
                                {"rms_displacement", std::sqrt(s / double(std::max<size_t>(1, hi - lo)) / double(frames))}});
  }
  std::printf("%-9s %4d clusters of %zu: default %.2f%%; floors: translation %.2f%%, affine %.2f%% (of the reference's "
              "RMS motion)\n  reference RMS displacement by mass quintile, lightest first:",
              reading_name, clusters, n, pct(error2), pct(floor_translation2), pct(floor_affine2));
  for (const auto& q : out["quintiles"]) std::printf(" %.3g", q["rms_displacement"].get<double>());
  std::printf("\n");
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string json_path;
  for (int i = 1; i < argc; ++i)
    if (!std::strcmp(argv[i], "--json") && i + 1 < argc) json_path = argv[++i];
  const auto project_path = cine::test::source_path("assets/plant.cine.json");
  auto project = read_project(project_path);
  if (!project) return std::fprintf(stderr, "%s\n", project.message().c_str()), 1;
  auto full = read_splat_file(project_relative(project_path, project->scene));
  if (!full) return std::fprintf(stderr, "%s\n", full.message().c_str()), 1;
  const size_t stride = std::max<size_t>(1, full->size() / kLabFullGaussians);
  std::vector<uint32_t> keep;
  for (size_t g = 0; g < full->size(); g += stride) keep.push_back(uint32_t(g));
  const SplatScene sub = gathered(*full, keep);
  std::printf("bench_cluster_floor: the plant, every Gaussian at stride %zu of %zu (the lab's full subsample)\n", stride, full->size());
  nlohmann::json out = {{"scene", "plant"}, {"stride", stride}, {"runs", nlohmann::json::array()}};
  const CoefficientReading own = project->model.physics.coefficients;
  for (CoefficientReading r : {own, own == CoefficientReading::per_mass ? CoefficientReading::absolute : CoefficientReading::per_mass}) {
    ModelInputs inputs = project->model;
    inputs.physics.coefficients = r;
    out["runs"].push_back(measure(sub, inputs, r == CoefficientReading::per_mass ? "per_mass" : "absolute"));
  }
  if (!json_path.empty()) std::ofstream(json_path) << out.dump(1) << "\n";
  return 0;
}
