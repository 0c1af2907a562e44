// Physics error against cost on one lab scene. The reference is the per-Gaussian simulation (every
// Gaussian its own body, Gaussian-level graph, 10 sub-steps, per-Gaussian force sums); each point
// changes one setting of the project's model (cluster resolution, sub-steps, integrator, force
// sampling, posing, graph mode, graph k) and is measured on the same 48-frame forward run: build and
// simulation time (medians), RMS position and local error against the reference, and the seam of
// the project's loop mode run with the point's model.
#include <cmath>
#include <cstdio>

#include "cine/physics/loop_seam.h"
#include "cine/physics/model_estimate.h"
#include "cine/physics/pose_update.h"
#include "lab.h"

namespace cine::lab {
namespace {

struct SweepPoint {
  std::string group, label;
  ModelInputs inputs;
  bool skinned = false;
  bool affine = false;  // cluster poses replaced by their affine fits before posing
  int relax = -1;       // >= 0: relaxed posing with this many Jacobi sweeps
  int secondary = -1;   // >= 1: rigid poses plus secondary motion with this many Jacobi sweeps a step
  int secondary_steps = 1;  // secondary motion: its implicit steps a frame
  double sigma_voxels = 0.25;
  bool is_default = false;
};

double diagonal(const SplatScene& s) {
  const Aabb b = s.bounds();
  return double((b.max - b.min).norm());
}

std::vector<SweepPoint> sweep_points(const LabScene& scene, bool quick) {
  const ModelInputs base = scene.project.model;
  const bool base_skinned = scene.project.posing.blended();
  const bool base_affine = scene.project.posing.mode == PosingMode::affine;
  const int base_relax = scene.project.posing.mode == PosingMode::relaxed ? scene.project.posing.relax.iterations : -1;
  const int base_secondary =
      scene.project.posing.mode == PosingMode::secondary ? scene.project.posing.secondary.sweeps : -1;
  std::vector<SweepPoint> points;
  auto add = [&](std::string group, std::string label, auto change) {
    SweepPoint p{std::move(group), std::move(label), base, base_skinned, base_affine, base_relax, base_secondary};
    p.sigma_voxels = scene.project.posing.skinning.sigma_voxels;
    change(p);
    points.push_back(std::move(p));
  };
  add("default", "project default", [](SweepPoint& p) { p.is_default = true; });
  const double diag = diagonal(scene.scene);
  const std::vector<double> divisors = quick ? std::vector<double>{4, 10, 25, 60} : std::vector<double>{3, 5, 8, 13, 20, 32, 50, 80, 120};
  for (double d : divisors) {
    char label[64];
    std::snprintf(label, sizeof label, "voxel diag/%g", d);
    add("resolution", label, [&](SweepPoint& p) { p.inputs.clustering.voxel_size = diag / d; });
  }
  add("resolution", "per-Gaussian, dt 0.1", [](SweepPoint& p) {
    p.inputs.per_gaussian = true;
    p.inputs.physics.sampling = ForceSampling::per_gaussian;
  });
  for (int s : quick ? std::vector<int>{4} : std::vector<int>{2, 4, 10})
    add("substeps", std::to_string(s) + " sub-steps", [&](SweepPoint& p) { p.inputs.physics.steps_per_frame = s; });
  for (Integrator i : {Integrator::explicit_euler, Integrator::semi_implicit_euler})
    for (int s : {1, 10})
      add("integrator", std::string(integrator_name(i)) + ", " + std::to_string(s) + " sub-steps", [&](SweepPoint& p) {
        p.inputs.physics.integrator = i;
        p.inputs.physics.steps_per_frame = s;
      });
  add("force_sampling", "per-Gaussian force sums", [](SweepPoint& p) { p.inputs.physics.sampling = ForceSampling::per_gaussian; });
  for (double sigma : quick ? std::vector<double>{0.25} : std::vector<double>{0.15, 0.25, 0.5})
    add("posing", "skinned, sigma " + std::to_string(sigma).substr(0, 4) + " voxel", [&](SweepPoint& p) {
      p.skinned = true;
      p.affine = false;
      p.relax = p.secondary = -1;
      p.sigma_voxels = sigma;
    });
  if (base_skinned || base_secondary >= 1) add("posing", "rigid", [](SweepPoint& p) {
    p.skinned = p.affine = false;
    p.relax = p.secondary = -1;
  });
  add("posing", "affine, unblended", [](SweepPoint& p) {
    p.skinned = false;
    p.affine = true;
    p.relax = p.secondary = -1;
  });
  for (double sigma : quick ? std::vector<double>{0.5, 1.0} : std::vector<double>{0.25, 0.5, 1.0, 2.0})
    add("posing", "affine, skinned sigma " + std::to_string(sigma).substr(0, 4) + " voxel", [&](SweepPoint& p) {
      p.skinned = true;
      p.affine = true;
      p.relax = p.secondary = -1;
      p.sigma_voxels = sigma;
    });
  // Relaxed posing (cine/physics/relaxed_posing.h): block-Jacobi sweeps of the per-Gaussian network
  // from the rigid poses, and from the skinned blend (what `posing.mode: relaxed` does).
  add("posing", "relaxed from rigid, 2 sweeps", [](SweepPoint& p) {
    p.skinned = p.affine = false;
    p.relax = 2;
    p.secondary = -1;
  });
  for (double sigma : quick ? std::vector<double>{0.5, 1.0} : std::vector<double>{0.5, 1.0})
    for (int it : quick ? std::vector<int>{2} : std::vector<int>{1, 2, 4, 8})
      add("posing", "relaxed, sigma " + std::to_string(sigma).substr(0, 4) + " voxel, " + std::to_string(it) + " sweeps",
          [&](SweepPoint& p) {
            p.skinned = true;
            p.affine = false;
            p.sigma_voxels = sigma;
            p.relax = it;
            p.secondary = -1;
          });
  // Secondary motion (cine/physics/secondary_motion.h): the rigid poses plus per-Gaussian offsets
  // simulated from each Gaussian's own field force and mass, with this many Jacobi sweeps a step.
  for (int sw : quick ? std::vector<int>{1, 2, 8} : std::vector<int>{1, 2, 4, 8})
    add("posing", "secondary, " + std::to_string(sw) + (sw == 1 ? " sweep" : " sweeps"), [&](SweepPoint& p) {
      p.skinned = p.affine = false;
      p.relax = -1;
      p.secondary = sw;
    });
  // ... and with sub-steps (the reference's are 10): what is left at 2 sweeps is the step's.
  add("posing", "secondary, 2 sweeps, 4 sub-steps", [&](SweepPoint& p) {
    p.skinned = p.affine = false;
    p.relax = -1;
    p.secondary = 2;
    p.secondary_steps = 4;
  });
  // Resolution x sub-steps (the grid "auto" is compared with) and adaptive resolution at each
  // resolution point's count; the "auto" point last.
  for (double d : divisors)
    for (int st : quick ? std::vector<int>{2, 4, 8} : std::vector<int>{2, 4, 8, 16}) {
      char label[64];
      std::snprintf(label, sizeof label, "voxel diag/%g, %d sub-steps", d, st);
      add("grid", label, [&](SweepPoint& p) {
        p.inputs.clustering.voxel_size = diag / d;
        p.inputs.physics.steps_per_frame = st;
      });
    }
  for (int st : quick ? std::vector<int>{2, 4, 8} : std::vector<int>{2, 4, 8, 16})
    add("grid", "per-Gaussian, " + std::to_string(st) + " sub-steps", [&](SweepPoint& p) {
      p.inputs.per_gaussian = true;
      p.inputs.physics.sampling = ForceSampling::per_gaussian;
      p.inputs.physics.steps_per_frame = st;
    });
  for (double d : divisors) {
    char label[64];
    std::snprintf(label, sizeof label, "adaptive, voxel diag/%g", d);
    add("adaptive", label, [&](SweepPoint& p) {
      p.inputs.clustering.voxel_size = diag / d;
      p.inputs.clustering.adaptive = true;
    });
  }
  add("auto", "voxel_size auto", [](SweepPoint& p) { p.inputs.clustering.voxel_size = -1; });
  add("graph", "global (all pairs)", [](SweepPoint& p) { p.inputs.graph.mode = GraphMode::global; });
  for (int k : quick ? std::vector<int>{4} : std::vector<int>{4, 12, 16})
    add("graph", "kNN k = " + std::to_string(k), [&](SweepPoint& p) { p.inputs.graph.k = k; });
  return points;
}

// The reading of eq. 24's k and zeta (docs/physics.md, Coefficient reading): under per_mass a field's
// force per Gaussian moves light Gaussians further than heavy ones, which no rigid cluster follows.
const char* coefficient_reading_name(CoefficientReading c) { return c == CoefficientReading::per_mass ? "per_mass" : "absolute"; }

const char* sampling_name(ForceSampling s) { return s == ForceSampling::per_gaussian ? "per_gaussian" : "sigma_points"; }

nlohmann::json null_if_not_finite(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

}  // namespace

nlohmann::json physics_error_sweep(const LabScene& scene, const LabOptions& options) {
  const SplatScene& sub = scene.scene;
  const int repeats = options.repeats();
  const LoopParams forward{48, 24.0, LoopMode::forward};

  // The reference: every Gaussian its own body, 10 sub-steps, every member's force summed.
  ModelInputs ref_inputs = scene.project.model;
  ref_inputs.per_gaussian = true;
  ref_inputs.physics.steps_per_frame = 10;
  ref_inputs.physics.sampling = ForceSampling::per_gaussian;
  ref_inputs.physics.integrator = Integrator::implicit_euler;
  auto t0 = Clock::now();
  double c0 = process_cpu_seconds();
  auto ref_model = build_physics_model(sub, ref_inputs);
  const double ref_build = seconds_since(t0);
  nlohmann::json out = {{"scene", scene.name}, {"project", scene.project_path.filename().string()},
                        {"field_setup", scene.field_setup}, {"gaussians_in_file", scene.full_count},
                        {"stride", scene.stride}, {"gaussians", sub.size()}, {"frames", forward.frames},
                        {"coefficients", coefficient_reading_name(scene.project.model.physics.coefficients)},
                        {"repeats", repeats}, {"points", nlohmann::json::array()}};
  if (!ref_model) {
    out["error"] = ref_model.message();
    return out;
  }
  t0 = Clock::now();
  c0 = process_cpu_seconds();
  auto ref = simulate_loop(*ref_model, forward);
  const double ref_sim = seconds_since(t0), ref_sim_cpu = process_cpu_seconds() - c0;
  if (!ref) {
    out["error"] = "reference: " + ref.message();
    return out;
  }
  // Neighbour pairs for the local error: the Gaussian-level kNN graph of positions.
  const Graph pairs = gaussian_graph(sub, 8, 0.0, 1.0);
  out["reference"] = {{"bodies", ref_model->cluster_count()}, {"steps_per_frame", 10}, {"build_seconds", ref_build},
                      {"simulate_seconds", ref_sim}, {"simulate_cpu_seconds", ref_sim_cpu}, {"neighbour_pairs", pairs.edges.size()}};
  const Posing ref_posing{&*ref_model, nullptr};
  {
    const TrajectoryErrors self = trajectory_errors(sub, pairs, ref_posing, *ref, ref_posing, *ref);
    out["reference"]["rms_displacement"] = self.displacement;
    out["reference"]["local_rms_motion"] = self.local_motion;
  }

  // The estimate's pilot (cine/physics/model_estimate.h) on this subsample, as "auto" builds it.
  t0 = Clock::now();
  auto pilot = make_model_pilot(sub, scene.project.model);
  if (!pilot) {
    out["error"] = "estimate pilot: " + pilot.message();
    return out;
  }
  const EstimateParams estimate_params;
  out["estimate"] = {{"pilot_gaussians", pilot->scene.size()}, {"pilot_seconds", seconds_since(t0)},
                     {"base_steps", pilot->base_steps}, {"time_error_pct", 100 * pilot->time_error},
                     {"time_factor", estimate_params.time_factor}, {"resolution_factor", estimate_params.resolution_factor},
                     {"margin", estimate_params.margin}, {"tolerance", scene.project.model.clustering.auto_tolerance}};
  const size_t n = sub.size();
  std::vector<float> pos(3 * n), rot(4 * n);
  for (const SweepPoint& p : sweep_points(scene, options.quick)) {
    if (!options.wants_point(p.label, p.is_default)) continue;
    nlohmann::json j = {{"group", p.group}, {"label", p.label}, {"default", p.is_default},
                        {"voxel_size", p.inputs.clustering.voxel_size}, {"per_gaussian", p.inputs.per_gaussian},
                        {"steps_per_frame", p.inputs.physics.steps_per_frame},
                        {"integrator", integrator_name(p.inputs.physics.integrator)},
                        {"force_sampling", sampling_name(p.inputs.physics.sampling)},
                        {"posing", p.secondary >= 1 ? "secondary" : p.relax >= 0 ? "relaxed" : p.affine ? "affine" : p.skinned ? "skinned" : "rigid"},
                        {"relax_iterations", p.relax}, {"secondary_sweeps", p.secondary},
                        {"secondary_steps_per_frame", p.secondary_steps}, {"sigma_voxels", p.sigma_voxels},
                        {"graph_mode", p.inputs.graph.mode == GraphMode::global ? "global" : "knn"},
                        {"graph_k", p.inputs.graph.k}, {"adaptive", p.inputs.clustering.adaptive}};
    const bool estimated = p.group == "default" || p.group == "resolution" || p.group == "substeps" ||
                           p.group == "grid" || p.group == "adaptive";
    if (estimated) {
      auto e = estimate_error(*pilot, p.inputs, p.inputs.physics.steps_per_frame, estimate_params);
      if (!e) {
        out["error"] = p.label + ": estimate: " + e.message();
        return out;
      }
      j["estimate_pct"] = 100 * e->total();
      j["estimate_resolution_pct"] = 100 * e->resolution;
      j["estimate_time_pct"] = 100 * e->time;
      j["estimate_extrapolated"] = e->extrapolated;
    }
    std::vector<double> build_s, sim_s, pose_s, sim_cpu, pose_cpu;
    Result<PhysicsModel> model = fail("not built");
    SkinningWeights skin;
    AffineFit affine;
    RelaxFit relax;
    SecondaryFit secondary;
    for (int r = 0; r < repeats; ++r) {
      t0 = Clock::now();
      model = build_physics_model(sub, p.inputs);
      if (model && p.skinned) {
        SkinningParams sp;
        sp.sigma_voxels = p.sigma_voxels;
        auto w = skinning_weights(sub, *model, sp);
        if (!w) model = fail(w.message());
        else skin = std::move(*w);
      }
      if (model && p.affine) {
        auto f = affine_fit(*model);
        if (!f) model = fail(f.message());
        else affine = std::move(*f);
      }
      if (model && p.relax >= 0) {
        RelaxParams rp;
        rp.iterations = p.relax;
        rp.neighbours = p.inputs.graph.k;
        auto f = relax_fit(sub, *model, rp);
        if (!f) model = fail(f.message());
        else relax = std::move(*f);
      }
      if (model && p.secondary >= 1) {
        SecondaryParams sp;
        sp.sweeps = p.secondary;
        sp.steps_per_frame = p.secondary_steps;
        sp.neighbours = p.inputs.graph.k;
        auto f = secondary_fit(sub, *model, sp);
        if (!f) model = fail(f.message());
        else secondary = std::move(*f);
      }
      build_s.push_back(seconds_since(t0));
      if (!model) break;
    }
    if (!model) {
      j["error"] = model.message();
      out["points"].push_back(j);
      continue;
    }
    j["clusters"] = model->cluster_count();
    j["edges"] = model->graph.edges.size();
    j["voxel_size_used"] = model->clustering.voxel_size;
    if (model->sizing.automatic) {
      j["per_gaussian"] = model->sizing.voxel_size == 0;
      j["steps_per_frame"] = model->sizing.steps_per_frame;
      j["estimate_pct"] = 100 * model->sizing.estimated_error;
      j["tolerance"] = model->sizing.tolerance;
      j["pilot_seconds"] = model->sizing.pilot_seconds;
    }
    j["build_seconds"] = median(build_s);
    Result<LoopTrajectory> traj = fail("not run");
    SecondaryMotion motion;  // secondary: the layer is part of the simulation's cost
    for (int r = 0; r < repeats; ++r) {
      t0 = Clock::now();
      c0 = process_cpu_seconds();
      traj = simulate_loop(*model, forward);
      if (traj && p.secondary >= 1) {
        auto sm = simulate_secondary(secondary, *model, forward, *traj);
        if (!sm) traj = fail(sm.message());
        else motion = std::move(*sm);
      }
      sim_s.push_back(seconds_since(t0));
      sim_cpu.push_back(process_cpu_seconds() - c0);
      if (!traj) break;
    }
    j["diverged"] = !traj.ok();
    if (!traj) {
      j["message"] = traj.message();
      for (const char* key : {"simulate_seconds", "pose_seconds", "cost_seconds", "simulate_cpu_seconds",
                              "pose_cpu_seconds", "cost_cpu_seconds", "loop_seconds", "rms_error_pct",
                              "local_error_pct", "seam_step_ratio", "seam_accel_ratio", "speedup_vs_reference"})
        j[key] = nullptr;
      out["points"].push_back(j);
      continue;
    }
    const Posing posing{&*model, p.skinned ? &skin : nullptr, p.affine ? &affine : nullptr, p.relax >= 0 ? &relax : nullptr,
                        p.secondary >= 1 ? &motion : nullptr};
    for (int r = 0; r < repeats; ++r) {
      t0 = Clock::now();
      c0 = process_cpu_seconds();
      for (size_t f = 0; f < traj->poses.size(); ++f) pose_scene(sub, posing, *traj, f, pos.data(), rot.data());
      pose_s.push_back(seconds_since(t0));
      pose_cpu.push_back(process_cpu_seconds() - c0);
    }
    const TrajectoryErrors e = trajectory_errors(sub, pairs, posing, *traj, ref_posing, *ref);
    const double cost = median(sim_s) + median(pose_s), cost_cpu = median(sim_cpu) + median(pose_cpu);
    j["simulate_seconds"] = median(sim_s);
    j["pose_seconds"] = median(pose_s);
    j["cost_seconds"] = cost;
    j["simulate_cpu_seconds"] = median(sim_cpu);
    j["pose_cpu_seconds"] = median(pose_cpu);
    j["cost_cpu_seconds"] = cost_cpu;
    j["speedup_vs_reference"] = cost_cpu > 0 ? ref_sim_cpu / cost_cpu : 0.0;
    j["rms_error_pct"] = null_if_not_finite(100 * e.position / e.displacement);
    j["local_error_pct"] = null_if_not_finite(100 * e.local / e.local_motion);
    // The seam of the project's loop mode with this model (rigid closed form, cine/physics/loop_seam.h;
    // with secondary motion on the posed positions, offsets included).
    t0 = Clock::now();
    auto loop = simulate_loop(*model, scene.project.loop);
    if (loop && p.secondary >= 1) {
      auto sm = simulate_secondary(secondary, *model, scene.project.loop, *loop);
      if (!sm) loop = fail(sm.message());
      else motion = std::move(*sm);
    }
    j["loop_seconds"] = seconds_since(t0);
    if (loop) {
      LoopSeam seam;
      if (p.secondary >= 1) {
        std::vector<std::vector<float>> frames(size_t(loop->frames), std::vector<float>(3 * n));
        for (size_t f = 0; f < frames.size(); ++f) pose_scene(sub, posing, *loop, f, frames[f].data(), rot.data());
        seam = measure_loop_seam(loop->frames, frames);
        j["secondary_cycles"] = motion.cycles;
      } else {
        seam = measure_loop_seam(*model, *loop);
      }
      j["seam_step_ratio"] = null_if_not_finite(seam.step_ratio);
      j["seam_accel_ratio"] = null_if_not_finite(seam.accel_ratio);
    } else {
      j["seam_step_ratio"] = j["seam_accel_ratio"] = nullptr;
      j["loop_message"] = loop.message();
    }
    std::fprintf(stderr, "lab: %s %-34s %5zu clusters  %.4f CPU s  position %.2f%%  local %.1f%%\n", scene.name.c_str(), p.label.c_str(),
              model->cluster_count(), cost_cpu, 100 * e.position / e.displacement, 100 * e.local / e.local_motion);
    out["points"].push_back(j);
  }
  // "auto" against the fixed settings (resolution x sub-steps, uniform) that meet its tolerance.
  const double tol_pct = 100 * scene.project.model.clustering.auto_tolerance;
  const nlohmann::json* best = nullptr;
  const nlohmann::json* chosen = nullptr;
  for (const nlohmann::json& q : out["points"]) {
    if (q["group"] == "auto") chosen = &q;
    const bool fixed = q["group"] == "default" || q["group"] == "resolution" || q["group"] == "substeps" || q["group"] == "grid";
    if (!fixed || !q.contains("rms_error_pct") || !q["rms_error_pct"].is_number()) continue;
    if (q["rms_error_pct"].get<double>() <= tol_pct && (!best || q["cost_cpu_seconds"].get<double>() < (*best)["cost_cpu_seconds"].get<double>()))
      best = &q;
  }
  nlohmann::json summary = {{"tolerance_pct", tol_pct}};
  if (chosen && chosen->contains("rms_error_pct") && (*chosen)["rms_error_pct"].is_number()) {
    summary["label"] = (*chosen)["label"];
    summary["clusters"] = (*chosen)["clusters"];
    summary["steps_per_frame"] = (*chosen)["steps_per_frame"];
    summary["estimate_pct"] = (*chosen)["estimate_pct"];
    summary["measured_pct"] = (*chosen)["rms_error_pct"];
    summary["cost_cpu_seconds"] = (*chosen)["cost_cpu_seconds"];
    summary["meets_tolerance"] = (*chosen)["rms_error_pct"].get<double>() <= tol_pct;
  }
  if (best) {
    summary["best_fixed"] = {{"label", (*best)["label"]}, {"clusters", (*best)["clusters"]},
                             {"cost_cpu_seconds", (*best)["cost_cpu_seconds"]}, {"measured_pct", (*best)["rms_error_pct"]}};
    if (summary.contains("cost_cpu_seconds"))
      summary["cost_ratio"] = summary["cost_cpu_seconds"].get<double>() / std::max(1e-12, (*best)["cost_cpu_seconds"].get<double>());
  }
  out["auto"] = summary;
  return out;
}

}  // namespace cine::lab
