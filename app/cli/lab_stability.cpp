// Stability maps: where each integrator fails. The step is h = k h0 (the i-PhysGaussian-style
// multiplier k on a base step h0 = 0.01 s) and the per-Gaussian stiffness (or damping) is the
// project's eq. 24 value times a multiplier; the other coefficient stays the project's. Each cell
// runs 4.8 simulated seconds from rest and is `diverged` when the energy guard (or a non-finite
// state) stops it, `inaccurate` when its cluster centres are further than `kInaccurateBound` of the
// motion from the implicit run at h0 / 4 with the same coefficients, else `stable`. Beside it the
// analytic prediction: the spectral radius of the integrator's amplification matrix for the worst
// cluster's stiffest mode (stability_report, docs/physics.md), stable when <= 1.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cine/physics/sim.h"
#include "lab.h"

namespace cine::lab {
namespace {

constexpr double kBaseStep = 0.01;        // h0, seconds
constexpr double kSimulatedTime = 4.8;    // one default loop (48 frames of dt 0.1)
constexpr double kInaccurateBound = 0.10; // RMS centre error over the reference's RMS motion
constexpr int kReferenceDivisions = 4;    // the reference steps h0 / 4

ModelInputs cell_inputs(const ModelInputs& base, Integrator integrator, double h, double k, double zeta) {
  ModelInputs in = base;
  in.physics.integrator = integrator;
  in.physics.dt = h;
  in.physics.steps_per_frame = 1;
  in.physics.stiffness = k;
  in.physics.damping = zeta;
  return in;
}

// RMS distance of the run's cluster centres from the reference's (linear in time between its
// steps), over the reference's RMS distance from rest; both over every state of the run.
// `ref` holds the reference's centres every `ref_h` seconds.
double relative_error(const PhysicsModel& model, const std::vector<SimState>& run,
                      const std::vector<std::vector<Vec3d>>& ref, double ref_h) {
  const auto& rest = model.bodies.com;
  double err = 0, motion = 0;
  for (const SimState& s : run) {
    const double u = s.time / ref_h;
    const size_t j = std::min(size_t(std::floor(u)), ref.size() - 2);
    const double w = std::clamp(u - double(j), 0.0, 1.0);
    for (size_t c = 0; c < s.position.size(); ++c) {
      const Vec3d x_ref = (1 - w) * ref[j][c] + w * ref[j + 1][c];
      err += (s.position[c] - x_ref).squaredNorm();
      motion += (x_ref - rest[c]).squaredNorm();
    }
  }
  return motion > 0 ? std::sqrt(err / motion) : 0.0;
}

double predicted_radius(const StabilityReport& r, Integrator i) {
  switch (i) {
    case Integrator::explicit_euler: return r.explicit_radius;
    case Integrator::semi_implicit_euler: return r.semi_implicit_radius;
    case Integrator::implicit_euler: return r.implicit_radius;
  }
  return 0;
}

}  // namespace

nlohmann::json stability_maps(const LabScene& scene, const LabOptions& options) {
  const ModelInputs& base = scene.project.model;
  const double k0 = base.physics.k(), zeta0 = base.physics.zeta();
  std::vector<int> ks;
  if (options.quick) ks = {1, 2, 4, 8, 12, 20};
  else for (int k = 1; k <= 20; ++k) ks.push_back(k);
  // Wide, logarithmic: at the project's coefficients the light leaf Gaussians are so overdamped
  // (gamma h ~ 150 at h0) that both explicit integrators fail at every k; the boundaries lie 2 to 4
  // decades lower.
  const std::vector<double> multipliers =
      options.quick ? std::vector<double>{1e-4, 1e-2, 1}
                    : std::vector<double>{1e-4, 3e-4, 1e-3, 3e-3, 1e-2, 3e-2, 0.1, 0.3, 1, 3, 10};
  nlohmann::json out = {{"scene", scene.name}, {"gaussians", scene.scene.size()}, {"base_step", kBaseStep},
                        {"simulated_seconds", kSimulatedTime}, {"inaccurate_bound_pct", 100 * kInaccurateBound},
                        {"reference_step", kBaseStep / kReferenceDivisions}, {"stiffness", k0}, {"damping", zeta0},
                        {"k", ks}, {"multipliers", multipliers}, {"maps", nlohmann::json::array()}};
  for (const char* axis : {"stiffness", "damping"}) {
    // One reference per row (its coefficients), shared by the three integrators.
    std::vector<std::vector<std::vector<Vec3d>>> refs;  // per row, the centres every h0
    for (double m : multipliers) {
      const double k = axis[0] == 's' ? m * k0 : k0, zeta = axis[0] == 'd' ? m * zeta0 : zeta0;
      const double h = kBaseStep / kReferenceDivisions;
      auto model = build_physics_model(scene.scene, cell_inputs(base, Integrator::implicit_euler, h, k, zeta));
      if (!model) return {{"error", model.message()}};
      auto run = run_frames(*model, rest_state(*model), int(std::lround(kSimulatedTime / h)));
      if (!run.ok) return {{"error", "stability reference: " + run.message}};
      refs.emplace_back();
      for (size_t f = 0; f < run.states.size(); f += kReferenceDivisions) refs.back().push_back(run.states[f].position);
    }
    for (Integrator integrator : {Integrator::explicit_euler, Integrator::semi_implicit_euler, Integrator::implicit_euler}) {
      nlohmann::json map = {{"integrator", integrator_name(integrator)}, {"axis", axis}};
      for (size_t row = 0; row < multipliers.size(); ++row) {
        const double m = multipliers[row];
        const double k = axis[0] == 's' ? m * k0 : k0, zeta = axis[0] == 'd' ? m * zeta0 : zeta0;
        nlohmann::json states = nlohmann::json::array(), errors = nlohmann::json::array(),
                       predicted = nlohmann::json::array(), radii = nlohmann::json::array(),
                       omega_h = nlohmann::json::array(), gamma_h = nlohmann::json::array();
        for (int mult : ks) {
          const double h = mult * kBaseStep;
          auto model = build_physics_model(scene.scene, cell_inputs(base, integrator, h, k, zeta));
          if (!model) return {{"error", model.message()}};
          const StabilityReport report = stability_report(*model);
          const double radius = predicted_radius(report, integrator);
          auto run = run_frames(*model, rest_state(*model), int(std::lround(kSimulatedTime / h)));
          if (!run.ok) {
            states.push_back("diverged");
            errors.push_back(nullptr);
          } else {
            const double e = relative_error(*model, run.states, refs[row], kBaseStep);
            states.push_back(e > kInaccurateBound ? "inaccurate" : "stable");
            errors.push_back(std::isfinite(e) ? nlohmann::json(100 * e) : nlohmann::json());
          }
          predicted.push_back(radius <= 1 + 1e-9);
          radii.push_back(radius);
          omega_h.push_back(report.omega_h);
          gamma_h.push_back(report.gamma * h);
        }
        map["state"].push_back(states);
        map["error_pct"].push_back(errors);
        map["predicted_stable"].push_back(predicted);
        map["radius"].push_back(radii);
        map["omega_h"].push_back(omega_h);
        map["gamma_h"].push_back(gamma_h);
      }
      // Per row, the largest multiplier up to which every cell is stable (resp. also accurate,
      // resp. predicted stable); the x1 row's are the headline numbers.
      nlohmann::json stable_by_row = nlohmann::json::array(), accurate_by_row = nlohmann::json::array(),
                     predicted_by_row = nlohmann::json::array();
      for (size_t row = 0; row < multipliers.size(); ++row) {
        int largest_stable = 0, largest_accurate = 0, largest_predicted = 0;
        bool stable_run = true, accurate_run = true, predicted_run = true;
        for (size_t c = 0; c < ks.size(); ++c) {
          const std::string st = map["state"][row][c];
          stable_run = stable_run && st != "diverged";
          accurate_run = accurate_run && st == "stable";
          predicted_run = predicted_run && map["predicted_stable"][row][c].get<bool>();
          if (stable_run) largest_stable = ks[c];
          if (accurate_run) largest_accurate = ks[c];
          if (predicted_run) largest_predicted = ks[c];
        }
        stable_by_row.push_back(largest_stable);
        accurate_by_row.push_back(largest_accurate);
        predicted_by_row.push_back(largest_predicted);
      }
      const size_t unit_row = size_t(std::find(multipliers.begin(), multipliers.end(), 1.0) - multipliers.begin());
      map["largest_stable_k_by_row"] = stable_by_row;
      map["largest_accurate_k_by_row"] = accurate_by_row;
      map["largest_predicted_k_by_row"] = predicted_by_row;
      map["largest_stable_k"] = stable_by_row[unit_row];
      map["largest_accurate_k"] = accurate_by_row[unit_row];
      map["largest_predicted_k"] = predicted_by_row[unit_row];
      const int largest_stable = stable_by_row[unit_row], largest_accurate = accurate_by_row[unit_row],
                largest_predicted = predicted_by_row[unit_row];
      std::fprintf(stderr, "lab: stability %-19s x %-9s largest stable k %d (accurate %d, predicted %d)\n",
                   integrator_name(integrator), axis, largest_stable, largest_accurate, largest_predicted);
      out["maps"].push_back(map);
    }
  }
  return out;
}

}  // namespace cine::lab
