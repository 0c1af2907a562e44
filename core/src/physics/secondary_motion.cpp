#include "cine/physics/secondary_motion.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "cine/parallel.h"
#include "cine/physics/graph.h"
#include "cine/physics/mass.h"
#include "physics/pose_displacement.h"

namespace cine {

Status check_secondary_params(const SecondaryParams& p) {
  if (p.sweeps < 1 || p.sweeps > 100) return fail("secondary motion sweeps: expected 1 to 100, found ", p.sweeps);
  if (p.neighbours < 1 || p.neighbours > 64)
    return fail("secondary motion neighbours: expected 1 to 64, found ", p.neighbours);
  if (p.steps_per_frame < 1 || p.steps_per_frame > 100)
    return fail("secondary motion steps_per_frame: expected 1 to 100, found ", p.steps_per_frame);
  return ok_status();
}

Result<SecondaryFit> secondary_fit(const SplatScene& rest, const PhysicsModel& model, const SecondaryParams& params,
                                   const std::vector<uint32_t>* source) {
  if (auto st = check_secondary_params(params); !st) return st.error();
  const size_t n = rest.size();
  if (model.gaussian_count != n || model.clustering.label.size() != n || (source && source->size() != n))
    return fail("secondary motion: the physics model has ", model.gaussian_count, " Gaussians, the scene ", n);
  const auto original = [&](size_t j) { return source ? size_t((*source)[j]) : j; };
  const PhysicsParams& p = model.params;
  const bool per_mass = p.coefficients == CoefficientReading::per_mass;
  const std::vector<double> mass = gaussian_masses(rest, p.mass);
  const double k_rest = p.rest_elastic ? model.k : 0.0, zeta_rest = p.rest_damping ? model.zeta : 0.0;
  const double k_edge = p.graph_elastic ? p.graph_scale * model.k : 0.0;
  const double zeta_edge = p.graph_damping ? p.graph_scale * model.zeta : 0.0;
  const double h = p.dt;

  SecondaryFit f;
  f.gaussian_count = n;
  f.sweeps = params.sweeps;
  f.steps_per_frame = params.steps_per_frame;
  f.h = h;
  f.mass.resize(n);
  f.pull.resize(n);
  f.drag.resize(n);
  f.fixed.resize(n);
  f.cluster_of.resize(n);
  f.rest.resize(3 * n);
  std::vector<double> weight(n);
  for (size_t j = 0; j < n; ++j) {
    const size_t i = original(j);
    const int32_t c = model.clustering.label[i];
    f.cluster_of[j] = c;
    f.fixed[j] = (!model.anchored.empty() && model.anchored[i]) || (!model.pinned.empty() && model.pinned[size_t(c)]);
    weight[j] = per_mass ? mass[j] : 1.0;
    f.mass[j] = float(mass[j]);
    f.pull[j] = float(k_rest * weight[j]);
    f.drag[j] = float(zeta_rest * weight[j]);
    for (int a = 0; a < 3; ++a) f.rest[3 * j + size_t(a)] = rest.positions[3 * j + size_t(a)];
  }
  // The per-Gaussian model's spring network: kNN on rest positions, k_e = graph_scale k (w_a + w_b) / 2,
  // rest lengths from the double rest positions (cluster_graph's, for one-Gaussian clusters).
  const Graph g = knn_graph(rest.positions, n, 3, params.neighbours);
  f.start.assign(n + 1, 0);
  for (size_t j = 0; j < n; ++j) f.start[j + 1] = f.start[j] + (g.incident_start[j + 1] - g.incident_start[j]);
  f.neighbour.resize(f.start[n]);
  f.spring.resize(3 * size_t(f.start[n]));
  for (size_t j = 0; j < n; ++j) {
    uint32_t slot = f.start[j];
    for (uint32_t s = g.incident_start[j]; s < g.incident_start[j + 1]; ++s, ++slot) {
      const uint32_t o = other_end(g.edges[g.incident[s]], j);
      double len2 = 0;
      for (int a = 0; a < 3; ++a) len2 += (f.rest[3 * j + size_t(a)] - f.rest[3 * o + size_t(a)]) * (f.rest[3 * j + size_t(a)] - f.rest[3 * o + size_t(a)]);
      const double share = 0.5 * (weight[j] + weight[o]);
      f.neighbour[slot] = o;
      double* sp = &f.spring[3 * size_t(slot)];
      sp[0] = k_edge * share, sp[1] = zeta_edge * share, sp[2] = std::sqrt(len2);
    }
  }
  return f;
}

namespace {

struct LayerState {
  std::vector<double> u, w;  // (3 n) offset and its velocity
};

LayerState rest_layer(size_t n) { return {std::vector<double>(3 * n, 0.0), std::vector<double>(3 * n, 0.0)}; }

// r - x0 of every Gaussian under one frame's cluster poses.
std::vector<double> rigid_displacement(const SecondaryFit& f, const std::vector<ClusterPose>& poses) {
  std::vector<double> d(3 * f.gaussian_count);
  parallel_for(f.gaussian_count, 8192, [&](size_t b, size_t e) {
    for (size_t i = b; i < e; ++i) {
      const Vec3d u = pose_displacement(poses[size_t(f.cluster_of[i])], &f.rest[3 * i]);
      for (int a = 0; a < 3; ++a) d[3 * i + size_t(a)] = u[a];
    }
  });
  return d;
}

// One step of h from frame a (rigid displacement da, the step before it dprev) to frame b (db), the
// fields at time t_a: the per-Gaussian model's linearly implicit Euler step (sim.cpp) in total
// velocities V = r' + u', (M + h C_a + h^2 K_a) V_b = M V_a + h F(x_a), solved for u'_b = V_b - r'_b.
// Its springs are central with rest lengths, linearised at x_a = r_a + u_a: their current directions
// and the geometric stiffness of a stretched spring, as sim.cpp's. (Linearised once at rest instead,
// a spring whose ends turn with their clusters reads the turn as a stretch: the plant's and the
// guitar's local error stayed at 40-47% whatever the sweeps; docs/lab.md.)
void layer_step(const SecondaryFit& f, const FieldSet& fields, const std::vector<double>& dprev,
                const std::vector<double>& da, const std::vector<double>& db, double t_a, double h, LayerState& s) {
  const size_t n = f.gaussian_count;
  // x: positions at a; vb = r'_b, the rigid velocity into b; per spring slot its direction at a and
  // the coupling c1 d d^T + c2 I (h zeta_e d d^T + h^2 K_e), per Gaussian its diagonal block's inverse.
  std::vector<double> x(3 * n), vb(3 * n), rhs(3 * n), inverse(9 * n), coupling(5 * size_t(f.start[n]));
  parallel_for(n, 4096, [&](size_t b, size_t e) {
    for (size_t a = 3 * b; a < 3 * e; ++a) x[a] = f.rest[a] + da[a] + s.u[a], vb[a] = (db[a] - da[a]) / h;
  });
  parallel_for(n, 2048, [&](size_t b, size_t e) {
    for (size_t i = b; i < e; ++i) {
      if (f.fixed[i]) {
        for (int a = 0; a < 3; ++a) rhs[3 * i + size_t(a)] = 0.0;
        continue;
      }
      const Vec3d xi(x[3 * i], x[3 * i + 1], x[3 * i + 2]), vi(vb[3 * i], vb[3 * i + 1], vb[3 * i + 2]);
      Vec3d force = fields.empty() ? Vec3d::Zero() : fields.eval(xi, t_a);
      for (int a = 0; a < 3; ++a) force[a] -= double(f.pull[i]) * (x[3 * i + size_t(a)] - f.rest[3 * i + size_t(a)]);
      const double own = double(f.mass[i]) + h * double(f.drag[i]) + h * h * double(f.pull[i]);
      Eigen::Matrix3d A = own * Eigen::Matrix3d::Identity();
      Vec3d Av = own * vi;  // (A r'_b)_i
      for (uint32_t q = f.start[i]; q < f.start[i + 1]; ++q) {
        const double* sp = &f.spring[3 * size_t(q)];
        const size_t o = f.neighbour[q];
        const Vec3d d = xi - Vec3d(x[3 * o], x[3 * o + 1], x[3 * o + 2]);
        const double len = d.norm();
        double* cq = &coupling[5 * size_t(q)];
        if (!(len > 0)) {
          for (int a = 0; a < 5; ++a) cq[a] = 0.0;
          continue;
        }
        const Vec3d dir = d / len;
        const double geometric = std::max(0.0, 1.0 - sp[2] / len);
        const double c1 = h * sp[1] + h * h * sp[0] * (1.0 - geometric), c2 = h * h * sp[0] * geometric;
        force -= sp[0] * (len - sp[2]) * dir;
        A += c1 * dir * dir.transpose();
        A.diagonal().array() += c2;
        const Vec3d dv = vi - Vec3d(vb[3 * o], vb[3 * o + 1], vb[3 * o + 2]);
        Av += c1 * dir.dot(dv) * dir + c2 * dv;
        for (int a = 0; a < 3; ++a) cq[a] = dir[a];
        cq[3] = c1, cq[4] = c2;
      }
      const Eigen::Matrix3d Ai = A.inverse();
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) inverse[9 * i + size_t(3 * r + c)] = Ai(r, c);
      for (int a = 0; a < 3; ++a) {
        const size_t j = 3 * i + size_t(a);
        const double Va = (da[j] - dprev[j]) / h + s.w[j];
        rhs[j] = double(f.mass[i]) * Va + h * force[a] - Av[a];
      }
    }
  });
  // Block-Jacobi sweeps of A u'_b = rhs from u'_b = u'_a (the coupling to neighbour j: -(c1 d d^T + c2 I)).
  std::vector<double> cur = s.w, next(3 * n);
  for (size_t i = 0; i < n; ++i)
    if (f.fixed[i]) cur[3 * i] = cur[3 * i + 1] = cur[3 * i + 2] = 0.0;
  for (int it = 0; it < f.sweeps; ++it) {
    parallel_for(n, 2048, [&](size_t b, size_t e) {
      for (size_t i = b; i < e; ++i) {
        if (f.fixed[i]) {
          next[3 * i] = next[3 * i + 1] = next[3 * i + 2] = 0.0;
          continue;
        }
        double r[3] = {rhs[3 * i], rhs[3 * i + 1], rhs[3 * i + 2]};
        for (uint32_t q = f.start[i]; q < f.start[i + 1]; ++q) {
          const double* cq = &coupling[5 * size_t(q)];
          const double* wj = &cur[3 * size_t(f.neighbour[q])];
          const double c = cq[3] * (cq[0] * wj[0] + cq[1] * wj[1] + cq[2] * wj[2]);
          for (int a = 0; a < 3; ++a) r[a] += c * cq[a] + cq[4] * wj[a];
        }
        const double* M = &inverse[9 * i];
        for (int a = 0; a < 3; ++a) next[3 * i + size_t(a)] = M[3 * a] * r[0] + M[3 * a + 1] * r[1] + M[3 * a + 2] * r[2];
      }
    });
    cur.swap(next);
  }
  s.w = std::move(cur);
  for (size_t j = 0; j < 3 * n; ++j) s.u[j] += h * s.w[j];
}

// One frame from a to b in the fit's sub-steps: the rigid displacement linearly between the frames,
// the fields' time advancing by h a sub-step in the run's direction (`dir`: +1, or -1 for the blend
// mode's backward run), as the clusters' sub-steps see them.
void layer_frame(const SecondaryFit& f, const FieldSet& fields, const std::vector<double>& dprev,
                 const std::vector<double>& da, const std::vector<double>& db, double t_a, double dir, LayerState& s) {
  const int S = f.steps_per_frame;
  if (S == 1) return layer_step(f, fields, dprev, da, db, t_a, f.h, s);
  const double h = f.h / S;
  const size_t N = da.size();
  std::vector<double> p(N), a = da, b(N);
  for (size_t j = 0; j < N; ++j) p[j] = da[j] - (da[j] - dprev[j]) / S;  // the sub-step before a, on the last frame's line
  for (int k = 0; k < S; ++k) {
    const double to = double(k + 1) / S;
    for (size_t j = 0; j < N; ++j) b[j] = da[j] + to * (db[j] - da[j]);
    layer_step(f, fields, p, a, b, t_a + dir * k * h, h, s);
    p.swap(a);
    a.swap(b);
  }
}

// The layer over frames[0], frames[1], ... (pose indices into `loop`), starting from `s` at frames[0]
// with the rigid velocity into it from `before` (a pose index; = frames[0]: at rest); step j sees
// the fields at time times[j]. Returns the offsets at every frame of the run (frames.size()), as floats;
// fewer when `cancel` is set (checked before every step).
std::vector<std::vector<float>> run_layer(const SecondaryFit& f, const FieldSet& fields, const LoopTrajectory& loop,
                                           const std::vector<int>& frames, int before, const std::vector<double>& times,
                                           LayerState& s, const std::atomic<bool>* cancel) {
  std::vector<std::vector<float>> out;
  out.reserve(frames.size());
  std::vector<double> dprev = rigid_displacement(f, loop.poses[size_t(before)]);
  std::vector<double> da = rigid_displacement(f, loop.poses[size_t(frames[0])]);
  out.emplace_back(s.u.begin(), s.u.end());
  for (size_t j = 0; j + 1 < frames.size(); ++j) {
    if (cancel && cancel->load()) break;
    std::vector<double> db = rigid_displacement(f, loop.poses[size_t(frames[j + 1])]);
    layer_frame(f, fields, dprev, da, db, times[j], frames[j + 1] < frames[j] ? -1.0 : 1.0, s);
    out.emplace_back(s.u.begin(), s.u.end());
    dprev = std::move(da);
    da = std::move(db);
  }
  return out;
}

template <typename T>
double rms_difference(const std::vector<T>& a, const std::vector<T>& b) {
  double s = 0;
  for (size_t i = 0; i < a.size(); ++i) s += (double(a[i]) - b[i]) * (double(a[i]) - b[i]);
  return std::sqrt(s / double(std::max<size_t>(1, a.size() / 3)));
}

}  // namespace

Result<SecondaryMotion> simulate_secondary(const SecondaryFit& f, const PhysicsModel& model, const LoopParams& params,
                                           const LoopTrajectory& loop, const std::atomic<bool>* cancel) {
  const int T = loop.frames;
  if (T < 2 || loop.poses.size() != size_t(T) + 1)
    return fail("secondary motion: expected a loop of ", T, " + 1 frames, found ", loop.poses.size());
  if (f.gaussian_count != model.gaussian_count) return fail("secondary motion: the fit does not belong to the model");
  for (const auto& frame : loop.poses)
    if (frame.size() != model.cluster_count())
      return fail("secondary motion: the loop has ", frame.size(), " cluster poses a frame, the model ", model.cluster_count());
  const size_t n = f.gaussian_count;
  const double dt = model.params.dt, duration = T * dt;
  const auto cancelled = [] { return Result<SecondaryMotion>(fail("secondary motion: cancelled")); };
  SecondaryMotion out;
  out.offset.resize(size_t(T) + 1);
  auto sequence = [](int from, int count, int step) {
    std::vector<int> v(size_t(count) + 1);
    for (int j = 0; j <= count; ++j) v[size_t(j)] = from + step * j;
    return v;
  };
  if (params.mode == LoopMode::forward || params.mode == LoopMode::pingpong) {
    const int frames = params.mode == LoopMode::forward ? T : T / 2;
    std::vector<double> times(static_cast<size_t>(frames));
    for (int j = 0; j < frames; ++j) times[size_t(j)] = j * dt;
    LayerState s = rest_layer(n);
    const auto run = run_layer(f, model.fields, loop, sequence(0, frames, 1), 0, times, s, cancel);
    if (run.size() != size_t(frames) + 1) return cancelled();
    for (int fr = 0; fr <= T; ++fr) out.offset[size_t(fr)] = run[size_t(frames == T ? fr : std::min(fr, T - fr))];
    return out;
  }
  if (params.mode == LoopMode::blend) {
    // As eq. 16: a forward run over the frames and a backward one (fields at T - t) over them in
    // reverse, each from rest, blended with beta = 1 - f / T (frames 0 and T: rest).
    std::vector<double> fwd_t(static_cast<size_t>(T)), bwd_t(static_cast<size_t>(T));
    for (int j = 0; j < T; ++j) fwd_t[size_t(j)] = j * dt, bwd_t[size_t(j)] = duration - j * dt;
    LayerState a = rest_layer(n), b = rest_layer(n);
    const auto fwd = run_layer(f, model.fields, loop, sequence(0, T, 1), 0, fwd_t, a, cancel);
    const auto bwd = run_layer(f, model.fields, loop, sequence(T, T, -1), T, bwd_t, b, cancel);
    if (fwd.size() != size_t(T) + 1 || bwd.size() != size_t(T) + 1) return cancelled();
    for (int fr = 0; fr <= T; ++fr) {
      const double beta = 1.0 - double(fr) / double(T);
      std::vector<float> u(3 * n);
      for (size_t j = 0; j < 3 * n; ++j) u[j] = float(beta * double(fwd[size_t(fr)][j]) + (1.0 - beta) * double(bwd[size_t(T - fr)][j]));
      out.offset[size_t(fr)] = std::move(u);
    }
    out.offset[size_t(T)] = out.offset[0];
    return out;
  }
  // Periodic: the loop's frames are T-periodic (poses[T] = poses[0]) and so are its fields (the
  // same periodic copy simulate_loop makes); cycles from rest until a cycle's start moves by at most
  // the loop's tolerance x the median step of the posed positions, then the last cycle L is
  // cross-faded into the one before, Q (L_0 = Q_T), as the clusters are: seamless.
  FieldSet periodic = model.fields;
  if (!fields_periodic(periodic, duration)) make_fields_periodic(periodic, duration);
  std::vector<double> times(static_cast<size_t>(T));
  for (int j = 0; j < T; ++j) times[size_t(j)] = j * dt;
  // The median step of the rigid motion (RMS over Gaussians): the scale the residual is read against.
  std::vector<double> steps(static_cast<size_t>(T));
  {
    std::vector<double> d0 = rigid_displacement(f, loop.poses[0]);
    for (int fr = 0; fr < T; ++fr) {
      std::vector<double> d1 = rigid_displacement(f, loop.poses[size_t(fr) + 1]);
      steps[size_t(fr)] = rms_difference(d1, d0);
      d0 = std::move(d1);
    }
    std::nth_element(steps.begin(), steps.begin() + T / 2, steps.end());
  }
  const double median_step = steps[size_t(T / 2)];
  LayerState s = rest_layer(n);
  std::vector<std::vector<float>> prev, cur;
  for (int c = 0; c < params.max_cycles; ++c) {
    prev = std::move(cur);
    cur = run_layer(f, periodic, loop, sequence(0, T, 1), T - 1, times, s, cancel);
    if (cur.size() != size_t(T) + 1) return cancelled();
    out.cycles = c + 1;
    if (c > 0) {
      const double moved = rms_difference(cur.back(), cur.front());
      if (moved <= params.tolerance * median_step) break;
    }
  }
  for (int fr = 0; fr < T; ++fr) {
    const double beta = 1.0 - double(fr) / double(T);
    std::vector<float> u(3 * n);
    for (size_t j = 0; j < 3 * n; ++j) u[j] = float(beta * double(cur[size_t(fr)][j]) + (1.0 - beta) * double(prev[size_t(fr)][j]));
    out.offset[size_t(fr)] = std::move(u);
  }
  out.offset[size_t(T)] = out.offset[0];
  return out;
}

}  // namespace cine
