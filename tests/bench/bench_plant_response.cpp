// The demo plant's response under each reading of eq. 24's coefficients (physics.coefficients:
// absolute or per_mass, issue 11 §2): whether the paper's explicit Euler is stable at the paper's
// defaults, and how the motion changes as rho, C_k and C_zeta each sweep x0.1 ... x10.
// Per configuration:
//   - step response: the project's wind without gusts switched on at t = 0, `--seconds` of it
//     (implicit Euler); the signal is the mean displacement of all Gaussians along the wind:
//     its final value (mean of the last 10%), peak, dominant frequency (crossings of a 1% band around
//     the final value; "-" when it never crosses: overdamped), settling time (last time it is off
//     the final value by more than 5%; "> run" when that is in the last 10%);
//   - loop change: the project's gusty loop as an eq. 16 blend (from rest, 48 frames), RMS over
//     frames and Gaussians of its difference from the x1 loop, over the x1 loop's RMS displacement.
// Three settings: each reading at the paper's C_k = C_zeta = 0.01, and per_mass at C_k 0.5,
// C_zeta 0.3 (a tuning for the plant). The wind is scaled in each so that the static deflection F / (pull to
// rest on a mean Gaussian: k absolute, m k per_mass) is the project's (the scale is printed).
// Usage: bench_plant_response [--json out.json] [--seconds S]
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cine/io/splat_io.h"
#include "cine/physics/loop.h"
#include "cine/physics/loop_seam.h"
#include "cine/physics/sim.h"
#include "cine/project/project.h"
#include "test_support.h"

namespace {

struct Response {
  bool ok = true;
  std::string message;
  double final_value = 0, peak = 0, frequency = 0, settling = 0;
  bool settled = true;
  std::vector<std::vector<cine::ClusterPose>> loop;  // blend poses, frames 0..T
  double loop_rms = 0, loop_change = 0;
};

// Mean displacement of all Gaussians along `dir`: sum over clusters of n (x - com0) + (R - I) s.
double mean_displacement(const cine::PhysicsModel& m, const cine::SimState& s, const cine::Vec3d& dir) {
  double acc = 0;
  for (size_t k = 0; k < m.cluster_count(); ++k) {
    const cine::Vec3d d = m.bodies.count[k] * (s.position[k] - m.bodies.com[k]) +
                          (s.rotation[k].toRotationMatrix() - Eigen::Matrix3d::Identity()) * m.bodies.offset_sum[k];
    acc += d.dot(dir);
  }
  return acc / double(m.gaussian_count);
}

Response measure(const cine::PhysicsModel& model, const cine::Project& project, double seconds) {
  Response r;
  // Step response under the steady wind.
  cine::PhysicsModel steady = model;
  std::vector<cine::FieldSpec> specs = project.model.fields;
  cine::Vec3d dir = cine::Vec3d::UnitX();
  for (auto& f : specs) {
    f.gust = 0;
    if (f.type == cine::FieldType::wind) dir = f.direction.normalized();
  }
  steady.fields = *cine::compile_fields(specs);
  const int frames = int(std::lround(seconds / model.params.dt));
  const cine::RunResult run = cine::run_frames(steady, cine::rest_state(steady), frames);
  if (!run.ok) return r.ok = false, r.message = run.message, r;
  std::vector<double> x;
  for (const auto& s : run.states) x.push_back(mean_displacement(steady, s, dir));
  const size_t tail = std::max<size_t>(1, x.size() / 10);
  for (size_t i = x.size() - tail; i < x.size(); ++i) r.final_value += x[i] / double(tail);
  int crossings = 0, side = 0;
  double first = -1, last = -1;
  for (size_t i = 0; i < x.size(); ++i) {
    r.peak = std::max(r.peak, std::abs(x[i]));
    if (std::abs(x[i] - r.final_value) > 0.05 * std::abs(r.final_value)) r.settling = double(i) * model.params.dt;
    // A crossing: the signal passes from more than 1% of the final value on one side of it to
    // more than 1% on the other (so numerical wiggles about the final value do not count).
    const double dev = x[i] - r.final_value, band = 0.01 * std::abs(r.final_value);
    const int side_now = dev > band ? 1 : (dev < -band ? -1 : 0);
    if (side_now != 0 && side_now != side) {
      const bool crossed = side != 0;
      side = side_now;
      if (!crossed) continue;
      ++crossings;
      const double t = double(i) * model.params.dt;
      if (first < 0) first = t;
      last = t;
    }
  }
  r.settled = r.settling < double(x.size() - tail) * model.params.dt;
  r.frequency = crossings >= 2 && last > first ? 0.5 * (crossings - 1) / (last - first) : 0.0;
  // The gusty loop.
  cine::LoopParams lp = project.loop;
  lp.mode = cine::LoopMode::blend;
  auto loop = cine::simulate_loop(model, lp);
  if (!loop) return r.ok = false, r.message = loop.message(), r;
  r.loop = loop->poses;
  double sum = 0;
  for (const auto& p : r.loop) sum += std::pow(cine::pose_combination_rms(model, {&p}, {1.0}), 2);
  r.loop_rms = std::sqrt(sum / double(r.loop.size()));
  return r;
}

double loop_change(const cine::PhysicsModel& model, const Response& a, const Response& base) {
  double sum = 0;
  for (size_t f = 0; f < a.loop.size() && f < base.loop.size(); ++f)
    sum += std::pow(cine::pose_combination_rms(model, {&a.loop[f], &base.loop[f]}, {1.0, -1.0}), 2);
  return base.loop_rms > 0 ? std::sqrt(sum / double(a.loop.size())) / base.loop_rms : 0.0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string json_path;
  double seconds = 120.0;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--json") && i + 1 < argc) json_path = argv[++i];
    else if (!std::strcmp(argv[i], "--seconds") && i + 1 < argc) seconds = std::atof(argv[++i]);
  }
  const auto project_path = cine::test::source_path("assets/plant.cine.json");
  auto project = cine::read_project(project_path);
  if (!project) return std::printf("%s\n", project.message().c_str()), 1;
  auto scene = cine::read_splat_file(cine::project_relative(project_path, project->scene));
  if (!scene) return std::printf("%s\n", scene.message().c_str()), 1;
  nlohmann::json out;
  const double factors[] = {0.1, 0.3, 1.0, 3.0, 10.0};
  // Mean mass of the moving Gaussians (it does not depend on the reading).
  double mean_mass = 0;
  {
    auto probe = cine::build_physics_model(*scene, project->model);
    if (!probe) return std::printf("%s\n", probe.message().c_str()), 1;
    double mass = 0, count = 0;
    for (size_t k = 0; k < probe->cluster_count(); ++k)
      if (!probe->pinned[k]) mass += probe->bodies.mass[k], count += probe->bodies.count[k];
    mean_mass = mass / count;
  }
  // Stiffness of the pull to rest on a mean Gaussian: k (absolute) or m k (per_mass).
  auto gaussian_stiffness = [&](const cine::PhysicsParams& q) {
    return q.k() * (q.coefficients == cine::CoefficientReading::per_mass ? mean_mass : 1.0);
  };
  std::printf("mean moving Gaussian mass %.4g (rho %g)\n", mean_mass, project->model.physics.mass.density);
  struct Setting {
    const char* name;
    cine::CoefficientReading reading;
    double C_k, C_zeta;
  };
  // The paper's C_k = C_zeta = 0.01 (appendix C) in both readings, and a per_mass tuning that
  // gives the plant a ~0.45 Hz sway settling within the loop (docs/physics.md).
  for (const Setting& set : {Setting{"absolute, paper's C", cine::CoefficientReading::absolute, 0.01, 0.01},
                             Setting{"per_mass, paper's C", cine::CoefficientReading::per_mass, 0.01, 0.01},
                             Setting{"per_mass, C_k 0.5, C_zeta 0.3", cine::CoefficientReading::per_mass, 0.5, 0.3}}) {
    const char* name = set.name;
    cine::Project p = *project;
    p.model.physics.coefficients = set.reading;
    p.model.physics.integrator = cine::Integrator::implicit_euler;
    p.model.physics.C_k = set.C_k;
    p.model.physics.C_zeta = set.C_zeta;
    // The wind scaled to give the project's static deflection (F / Gaussian stiffness) at x1.
    const double wind_scale = gaussian_stiffness(p.model.physics) / gaussian_stiffness(project->model.physics);
    for (auto& f : p.model.fields) f.strength *= wind_scale;
    // Explicit Euler at these coefficients.
    {
      cine::ModelInputs in = p.model;
      in.physics.integrator = cine::Integrator::explicit_euler;
      auto m = cine::build_physics_model(*scene, in);
      if (!m) return std::printf("%s\n", m.message().c_str()), 1;
      const cine::StabilityReport rep = cine::stability_report(*m);
      const cine::RunResult run = cine::run_frames(*m, cine::rest_state(*m), project->loop.frames);
      std::printf("%s: explicit Euler at dt %.2g, C_k %.3g, C_zeta %.3g, rho %.4g: spectral radius %.4g (%s), 48 frames %s%s; wind x %.3g\n",
                  name, in.physics.dt, in.physics.C_k, in.physics.C_zeta, in.physics.mass.density, rep.explicit_radius,
                  rep.explicit_stable ? "stable" : "unstable", run.ok ? "ran" : "diverged at step ",
                  run.ok ? "" : std::to_string(run.states.size()).c_str(), wind_scale);
      out[name]["explicit"] = {{"radius", rep.explicit_radius}, {"stable", rep.explicit_stable}, {"ran", run.ok},
                               {"frames_before_failure", run.states.size() - 1}, {"wind_scale", wind_scale}};
    }
    for (const char* param : {"density", "C_k", "C_zeta"}) {
      std::vector<Response> rs;
      cine::Result<cine::PhysicsModel> base_model = cine::fail("not built");
      for (double f : factors) {
        cine::ModelInputs in = p.model;
        if (!std::strcmp(param, "density")) in.physics.mass.density *= f;
        if (!std::strcmp(param, "C_k")) in.physics.C_k *= f;
        if (!std::strcmp(param, "C_zeta")) in.physics.C_zeta *= f;
        auto m = cine::build_physics_model(*scene, in);
        if (!m) return std::printf("%s\n", m.message().c_str()), 1;
        rs.push_back(measure(*m, p, seconds));
        if (f == 1.0) base_model = std::move(m);
      }
      const Response& base = rs[2];
      for (size_t i = 0; i < rs.size(); ++i) {
        Response& r = rs[i];
        if (!r.ok) {
          std::printf("%s %-7s x%-4g: %s\n", name, param, factors[i], r.message.c_str());
          continue;
        }
        r.loop_change = loop_change(*base_model, r, base);
        char freq[32], settle[32];
        std::snprintf(freq, sizeof freq, r.frequency > 0 ? "%.3g Hz" : "-", r.frequency);
        std::snprintf(settle, sizeof settle, r.settled ? "%.3g s" : "> %.0f s", r.settled ? r.settling : seconds * 0.9);
        std::printf("%s %-7s x%-4g: final %.4g (%.3gx x1), peak %.4g, frequency %s, settling %s; loop RMS %.4g, change vs x1 %.1f%%\n",
                    name, param, factors[i], r.final_value, r.final_value / base.final_value, r.peak, freq, settle,
                    r.loop_rms, 100 * r.loop_change);
        out[name][param].push_back({{"factor", factors[i]}, {"final", r.final_value}, {"peak", r.peak},
                                    {"frequency_hz", r.frequency}, {"settling_s", r.settled ? r.settling : -1.0},
                                    {"loop_rms", r.loop_rms}, {"loop_change", r.loop_change}});
      }
    }
  }
  if (!json_path.empty()) std::ofstream(json_path) << out.dump(2) << "\n";
  return 0;
}
