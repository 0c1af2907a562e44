#include "cine/ui/parameter_specs.h"

#include <algorithm>
#include <cstring>
#include <string>

#include "cine/project/project_keys.h"

namespace cine::ui {

namespace {
using K = ParameterSpec::Kind;
// Reader ranges (core/src/project/project.cpp) in comments where the slider shows less.
constexpr ParameterSpec kSpecs[] = {
    {"/physics/dt", "dt (s)", K::real, 0.01, 1.0, true, nullptr, "simulated s per frame: the loop lasts frames x dt, and k, zeta = C / dt (eq. 24): larger = longer, softer; keep the material with coefficient_dt; reader: (0, 10]", "Physics"},
    {"/physics/steps_per_frame", "sub-steps", K::integer, 1, 32, false, nullptr, "steps per frame; reader: 1..10000", "Physics"},
    // Up to 10: per unit mass (the default reading) the demo plant's C_k is 0.5 (0.45 Hz); 10 is ~2 Hz.
    {"/physics/C_k", "C_k", K::real, 1e-4, 10.0, true, nullptr, "stiffness k = C_k min(1/dt^2, 1/dt) (eq. 24)", "Physics"},
    {"/physics/C_zeta", "C_zeta", K::real, 1e-4, 10.0, true, nullptr, "damping zeta = C_zeta min(1/dt^2, 1/dt)", "Physics"},
    {"/physics/density", "density rho", K::real, 1.0, 1e5, true, nullptr, "mass per unit volume (eq. 12)", "Physics"},
    {"/physics/confidence", "confidence lambda", K::real, 0.5, 0.999, false, nullptr, "ellipsoid confidence (eq. 12); reader: (0, 1)", "Physics"},
    {"/physics/integrator", "integrator", K::choice, 0, 0, false, "explicit_euler|semi_implicit_euler|implicit_euler", "", "Physics"},
    {"/physics/graph_scale", "graph spring scale", K::real, 0.0, 10.0, false, nullptr, "edge k = scale k (n_a + n_b) / 2", "Physics"},
    {"/physics/rest_elastic", "pull to rest", K::boolean, 0, 1, false, nullptr, "eq. 9", "Ablations"},
    {"/physics/rest_damping", "rest damping", K::boolean, 0, 1, false, nullptr, "eq. 10", "Ablations"},
    {"/physics/graph_elastic", "graph springs", K::boolean, 0, 1, false, nullptr, "", "Ablations"},
    {"/physics/graph_damping", "graph damping", K::boolean, 0, 1, false, nullptr, "", "Ablations"},
    {"/physics/restore_orientation", "restore orientation", K::boolean, 0, 1, false, nullptr, "", "Ablations"},
    {"/physics/own_inertia", "own inertia", K::boolean, 0, 1, false, nullptr, "each Gaussian's ellipsoid inertia", "Ablations"},
    {"/physics/active_set", "active set", K::boolean, 0, 1, false, nullptr, "freeze clusters no field reaches", "Ablations"},
    {"/physics/force_sampling", "force sampling", K::choice, 0, 0, false, "sigma_points|per_gaussian", "", "Ablations"},
    {"/clustering/voxel_size", "cluster voxel size", K::real, 0.005, 0.5, true, nullptr, "SuperGaussian resolution, scene units", "Clusters"},
    {"/clustering/auto_tolerance", "auto tolerance", K::real, 0.005, 0.2, true, nullptr, "voxel size auto: RMS error allowed, fraction of the motion", "Clusters"},
    {"/clustering/adaptive", "adaptive resolution", K::boolean, 0, 1, false, nullptr, "finer clusters where the motion strains", "Clusters"},
    {"/clustering/color_weight", "colour weight", K::real, 0.0, 10.0, false, nullptr, "", "Clusters"},
    {"/clustering/iterations", "cluster iterations", K::integer, 0, 20, false, nullptr, "reader: 0..100", "Clusters"},
    {"/graph/k", "graph k", K::integer, 0, 64, false, nullptr, "neighbours per cluster", "Clusters"},
    {"/graph/mode", "graph mode", K::choice, 0, 0, false, "knn|global", "", "Clusters"},
    {"/loop/frames", "loop frames", K::integer, 2, 480, false, nullptr, "reader: 2..100000", "Loop"},
    {"/loop/fps", "fps", K::real, 1, 60, false, nullptr, "reader: (0, 1000]", "Loop"},
    {"/loop/mode", "loop mode", K::choice, 0, 0, false, "blend|pingpong|forward", "", "Loop"},
    {"/posing/mode", "posing", K::choice, 0, 0, false, "rigid|skinned|affine|relaxed|secondary", "", "Loop"},
    {"/posing/sigma_voxels", "skinning width", K::real, 0.05, 4.0, false, nullptr, "voxels; reader: (0, 100]", "Loop"},
    {"/posing/iterations", "relax sweeps", K::integer, 0, 16, false, nullptr, "relaxed posing; reader: 0..100", "Loop"},
    // Up to 32: the lab's quick run saw nothing change past 8 (the solve has converged).
    {"/posing/sweeps", "secondary sweeps", K::integer, 1, 32, false, nullptr,
     "secondary motion: more sweeps, less local error, more simulation time (not playback); reader: 1..100", "Loop",
     "/posing/mode", "secondary"},
};
}  // namespace

std::span<const ParameterSpec> parameter_specs() { return kSpecs; }

const ParameterSpec* find_parameter(const char* pointer) {
  for (const auto& s : kSpecs)
    if (std::strcmp(s.pointer, pointer) == 0) return &s;
  return nullptr;
}

const ParamInfo* core_parameter(const char* pointer) {
  const std::string p(pointer);
  const size_t slash = p.find('/', 1);
  if (p.empty() || p[0] != '/' || slash == std::string::npos) return nullptr;
  const std::string section = p.substr(1, slash - 1), key = p.substr(slash + 1);
  const ParamInfo* found = nullptr;
  auto look = [&](const auto& table) {
    for (const auto& row : table)
      if (key == row.info.key) found = &row.info;
  };
  if (section == "physics") look(physics_keys());
  else if (section == "clustering") look(clustering_keys());
  else if (section == "graph") look(graph_keys());
  else if (section == "loop") look(loop_keys());
  else if (section == "posing") look(posing_keys());
  return found;
}

bool parameter_shown(const ParameterSpec& spec, const nlohmann::json& project) {
  if (!spec.shown_when) return true;
  const nlohmann::json::json_pointer ptr(spec.shown_when);
  return project.contains(ptr) && project.at(ptr) == spec.shown_value;
}

void slider_range(const ParameterSpec& spec, double& lo, double& hi) {
  lo = spec.lo, hi = spec.hi;
  const ParamInfo* core = core_parameter(spec.pointer);
  if (!core) return;
  const ParamRange& r = core->range;
  const double eps = 1e-9 * std::max(1.0, std::abs(spec.hi - spec.lo));
  lo = std::max(lo, r.lo_open ? r.lo + eps : r.lo);
  hi = std::min(hi, r.hi_open ? r.hi - eps : r.hi);
}

}  // namespace cine::ui
