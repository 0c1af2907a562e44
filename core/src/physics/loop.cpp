#include "cine/physics/loop.h"

#include <cmath>
#include <cstring>

#include "cine/parallel.h"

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

Result<LoopTrajectory> simulate_loop(const PhysicsModel& m, const LoopParams& loop, const Progress& progress,
                                     const std::atomic<bool>* cancel) {
  if (auto st = check_loop_params(loop); !st) return st.error();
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
