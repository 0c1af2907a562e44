#include "cine/physics/loop.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>

#include "cine/parallel.h"
#include "cine/physics/loop_draft.h"
#include "cine/physics/loop_seam.h"

namespace cine {
namespace {

ClusterPose make_pose(const Eigen::Matrix3d& A, const Vec3d& c, const Vec3d& com, const Eigen::Quaterniond& q) {
  // p = A (p0 - com) + c = p0 + (A - I) p0 + (c - A com)
  ClusterPose P;
  const Eigen::Matrix3d D = A - Eigen::Matrix3d::Identity();
  const Vec3d t = (c - com) - D * com;
  for (int r = 0; r < 3; ++r)
    for (int cc = 0; cc < 3; ++cc) P.d[3 * r + cc] = float(D(r, cc));
  for (int a = 0; a < 3; ++a) P.t[a] = float(t[a]);
  P.q[0] = float(q.w()), P.q[1] = float(q.x()), P.q[2] = float(q.y()), P.q[3] = float(q.z());
  return P;
}

}  // namespace

const char* loop_mode_name(LoopMode m) {
  switch (m) {
    case LoopMode::blend: return "blend";
    case LoopMode::pingpong: return "pingpong";
    case LoopMode::forward: return "forward";
    case LoopMode::periodic: return "periodic";
  }
  return "?";
}

std::vector<ClusterPose> poses_of_state(const PhysicsModel& m, const SimState& s) {
  const size_t K = m.cluster_count();
  std::vector<ClusterPose> out(K);
  for (size_t k = 0; k < K; ++k)
    out[k] = make_pose(s.rotation[k].toRotationMatrix(), s.position[k], m.bodies.com[k], s.rotation[k]);
  return out;
}

std::vector<ClusterPose> blend_poses(const PhysicsModel& m, const SimState& f, const SimState& b, double beta) {
  const size_t K = m.cluster_count();
  std::vector<ClusterPose> out(K);
  for (size_t k = 0; k < K; ++k) {
    const Eigen::Matrix3d A = beta * f.rotation[k].toRotationMatrix() + (1.0 - beta) * b.rotation[k].toRotationMatrix();
    const Vec3d c = beta * f.position[k] + (1.0 - beta) * b.position[k];
    // Quaternions: align hemispheres by flipping the one with the smaller weight, so that a weight
    // of exactly 1 reproduces its quaternion bit for bit.
    Eigen::Vector4d qf = f.rotation[k].coeffs(), qb = b.rotation[k].coeffs();  // x y z w
    if (qf.dot(qb) < 0) (beta >= 0.5 ? qb : qf) = -(beta >= 0.5 ? qb : qf);
    Eigen::Vector4d qv = beta * qf + (1.0 - beta) * qb;
    const double nq = qv.norm();
    if (nq > 0) qv /= nq;
    const Eigen::Quaterniond q(qv[3], qv[0], qv[1], qv[2]);
    out[k] = make_pose(A, c, m.bodies.com[k], q);
  }
  return out;
}

namespace {

// The first cycle from rest, in two halves when a draft is wanted (the state carries time, step and
// the solver's warm start, so the halves give the one run's bits): after the first, the draft is
// the ping-pong of its frames (as LoopMode::pingpong).
RunResult first_cycle(const PhysicsModel& m, const SimState& rest, const LoopParams& loop, const Progress& prog,
                      const std::atomic<bool>* cancel, const LoopDraft& draft) {
  const int T = loop.frames;
  if (!draft) return run_frames(m, rest, T, {}, prog, cancel);
  const int half = T / 2;
  RunResult first = run_frames(m, rest, half, {}, prog, cancel);
  if (!first.ok) return first;
  LoopTrajectory d;
  d.frames = T;
  d.fps = loop.fps;
  d.poses.resize(size_t(T) + 1);
  for (int f = 0; f <= T; ++f) d.poses[size_t(f)] = poses_of_state(m, first.states[size_t(std::min(f, T - f))]);
  d.notices.push_back("draft: the ping-pong of the first half cycle, before the periodic warm-up");
  Progress rest_prog;
  if (prog) rest_prog = [&](int done, int total) { prog(half + done, half + total); };
  draft(std::move(d));
  RunResult second = run_frames(m, first.states.back(), T - half, {}, rest_prog, cancel);
  if (!second.ok) return second;
  first.states.insert(first.states.end(), std::make_move_iterator(second.states.begin() + 1),
                      std::make_move_iterator(second.states.end()));
  first.last_good = std::move(second.last_good);
  return first;
}

// The periodic mode (loop.h). Cycles run one after another (each is sequential inside), so the
// bits do not depend on the thread count.
Result<LoopTrajectory> simulate_periodic(const PhysicsModel& model, const LoopParams& loop, const Progress& progress,
                                         const std::atomic<bool>* cancel, const LoopDraft& draft) {
  const int T = loop.frames;
  LoopTrajectory out;
  out.frames = T;
  out.fps = loop.fps;
  const double period = T * model.params.dt;  // simulated seconds in one loop
  // Fields that do not yet repeat with the loop get a periodic copy of the model (a copy of a few
  // MB for the plant, ~1% of the loop's time).
  PhysicsModel periodic_copy;
  const PhysicsModel* mp = &model;
  if (!fields_periodic(model.fields, period)) {
    periodic_copy = model;
    out.notices = make_fields_periodic(periodic_copy.fields, period);
    mp = &periodic_copy;
  }
  const PhysicsModel& m = *mp;
  const int max_cycles = loop.max_cycles;
  RunResult prev, cur;
  SimState start = rest_state(m);
  for (int c = 0; c < max_cycles; ++c) {
    if (c > 0) {
      start = cur.states.back();
      prev = std::move(cur);
    }
    Progress prog;
    if (progress) prog = [&](int done, int) { progress(c * T + done, max_cycles * T); };
    // (checks `cancel` once a frame)
    cur = c == 0 ? first_cycle(m, start, loop, prog, cancel, draft) : run_frames(m, start, T, {}, prog, cancel);
    if (!cur.ok) return fail("periodic loop, cycle ", c + 1, ": ", cur.message);
    out.cycles = c + 1;
    if (c > 0) {
      // How far the cycle's start moved since the last cycle, against this cycle's median step.
      const auto a = poses_of_state(m, cur.states.back()), b = poses_of_state(m, cur.states.front());
      const double moved = pose_combination_rms(m, {&a, &b}, {1.0, -1.0});
      std::vector<double> steps(static_cast<size_t>(T));
      std::vector<ClusterPose> p0 = poses_of_state(m, cur.states[0]), p1;
      for (int f = 0; f < T; ++f) {
        p1 = poses_of_state(m, cur.states[size_t(f) + 1]);
        steps[size_t(f)] = pose_combination_rms(m, {&p1, &p0}, {1.0, -1.0});
        std::swap(p0, p1);
      }
      std::nth_element(steps.begin(), steps.begin() + T / 2, steps.end());
      const double med = steps[size_t(T / 2)];
      out.residual = med > 0 ? moved / med : (moved > 0 ? INFINITY : 0.0);
      if (out.residual <= loop.tolerance) break;
    }
  }
  if (out.residual > loop.tolerance)
    out.notices.push_back("periodic loop: the cycle start still moved " + std::to_string(out.residual) +
                          " x the median step after " + std::to_string(max_cycles) +
                          " cycles (more damping or max_cycles settles it); the residual is blended away");
  // The last cycle L starts where the one before it, Q, ends (L_0 = Q_T): F(f) = (1 - f/T) L_f +
  // (f/T) Q_f is L_0 at f = 0 and Q_T = L_0 at f = T, and differs from either cycle by at most the
  // residual.
  const std::vector<SimState>& L = cur.states;
  const std::vector<SimState>& Q = prev.states;
  out.poses.resize(size_t(T) + 1);
  parallel_for(size_t(T), 1, [&](size_t b, size_t e) {
    for (size_t f = b; f < e; ++f) out.poses[f] = blend_poses(m, L[f], Q[f], 1.0 - double(f) / double(T));
  });
  out.poses[size_t(T)] = out.poses[0];
  return out;
}

}  // namespace

Result<LoopTrajectory> simulate_loop(const PhysicsModel& m, const LoopParams& loop, const Progress& progress,
                                     const std::atomic<bool>* cancel) {
  return simulate_loop(m, loop, progress, cancel, LoopDraft{});
}

Result<LoopTrajectory> simulate_loop(const PhysicsModel& m, const LoopParams& loop, const Progress& progress,
                                     const std::atomic<bool>* cancel, const LoopDraft& draft) {
  if (auto st = check_loop_params(loop); !st) return st.error();
  if (loop.mode == LoopMode::periodic) return simulate_periodic(m, loop, progress, cancel, draft);
  const int T = loop.frames;
  LoopTrajectory out;
  out.frames = T;
  out.fps = loop.fps;
  const SimState rest = rest_state(m);
  const int runs = loop.mode == LoopMode::blend ? 2 : 1;
  const int sim_frames = loop.mode == LoopMode::pingpong ? T / 2 : T;
  // Progress comes from the forward run only (the backward one runs beside it, in step).
  Progress prog;
  if (progress) prog = [&](int done, int) { progress(runs * done, runs * sim_frames); };
  const double duration = T * m.params.dt;
  StepOptions reversed;
  reversed.field_time_offset = duration;
  reversed.field_time_scale = -1.0;
  // The forward and backward runs are independent: side by side on two workers (each run is
  // sequential inside, so the bits do not depend on the thread count).
  RunResult fwd, bwd;
  parallel_for(size_t(runs), 1, [&](size_t b, size_t e) {
    for (size_t r = b; r < e; ++r) {
      if (r == 0) fwd = run_frames(m, rest, sim_frames, {}, prog, cancel);
      else bwd = run_frames(m, rest, T, reversed, {}, cancel);
    }
  });
  if (!fwd.ok) return fail("forward run: ", fwd.message);
  out.poses.resize(size_t(T) + 1);
  if (loop.mode == LoopMode::forward) {
    for (int f = 0; f <= T; ++f) out.poses[f] = poses_of_state(m, fwd.states[f]);
    return out;
  }
  if (loop.mode == LoopMode::pingpong) {
    // Frames 0..T/2 forward, then back down: frame j and T - j show the same state.
    for (int f = 0; f <= T; ++f) out.poses[f] = poses_of_state(m, fwd.states[std::min(f, T - f)]);
    return out;
  }
  if (!bwd.ok) return fail("backward run: ", bwd.message);
  parallel_for(size_t(T) + 1, 1, [&](size_t b, size_t e) {
    for (size_t f = b; f < e; ++f) {
      const double beta = 1.0 - double(f) / double(T);
      out.poses[f] = blend_poses(m, fwd.states[f], bwd.states[size_t(T) - f], beta);
    }
  });
  return out;
}

uint64_t trajectory_hash(const LoopTrajectory& t) {
  uint64_t h = 1469598103934665603ull;
  for (const auto& frame : t.poses)
    for (const ClusterPose& p : frame) {
      unsigned char bytes[sizeof(float) * 16];
      std::memcpy(bytes, p.d, 36);
      std::memcpy(bytes + 36, p.t, 12);
      std::memcpy(bytes + 48, p.q, 16);
      for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
    }
  return h;
}

}  // namespace cine
