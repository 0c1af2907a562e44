#include "cine/apply.h"

#include <Eigen/Geometry>

#include "cine/parallel.h"

namespace cine {

namespace {
inline void apply_one(size_t i, const float* __restrict rp, const float* __restrict rq, const int* __restrict cl,
                      const ClusterPose* __restrict poses, float* __restrict op, float* __restrict oq) {
  const ClusterPose& P = poses[cl[i]];
  const float x = rp[3 * i], y = rp[3 * i + 1], z = rp[3 * i + 2];
  op[3 * i + 0] = x + (P.d[0] * x + P.d[1] * y + P.d[2] * z + P.t[0]);
  op[3 * i + 1] = y + (P.d[3] * x + P.d[4] * y + P.d[5] * z + P.t[1]);
  op[3 * i + 2] = z + (P.d[6] * x + P.d[7] * y + P.d[8] * z + P.t[2]);
  const float aw = P.q[0], ax = P.q[1], ay = P.q[2], az = P.q[3];
  const float bw = rq[4 * i], bx = rq[4 * i + 1], by = rq[4 * i + 2], bz = rq[4 * i + 3];
  oq[4 * i + 0] = aw * bw - ax * bx - ay * by - az * bz;
  oq[4 * i + 1] = aw * bx + ax * bw + ay * bz - az * by;
  oq[4 * i + 2] = aw * by - ax * bz + ay * bw + az * bx;
  oq[4 * i + 3] = aw * bz + ax * by - ay * bx + az * bw;
}
}  // namespace

void apply_cluster_poses(size_t n, const float* rest_positions, const float* rest_rotations, const int* cluster_of,
                         const ClusterPose* poses, float* out_positions, float* out_rotations) {
  parallel_for(n, 32768, [&](size_t b, size_t e) {
    for (size_t i = b; i < e; ++i) apply_one(i, rest_positions, rest_rotations, cluster_of, poses, out_positions, out_rotations);
  });
}

void apply_cluster_poses_reference(size_t n, const float* rest_positions, const float* rest_rotations,
                                   const int* cluster_of, const ClusterPose* poses, float* out_positions,
                                   float* out_rotations) {
  for (size_t i = 0; i < n; ++i) {
    const ClusterPose& P = poses[cluster_of[i]];
    Eigen::Matrix3d D;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) D(r, c) = P.d[3 * r + c];
    const Eigen::Vector3d p0(rest_positions[3 * i], rest_positions[3 * i + 1], rest_positions[3 * i + 2]);
    const Eigen::Vector3d p = p0 + D * p0 + Eigen::Vector3d(P.t[0], P.t[1], P.t[2]);
    const Eigen::Quaterniond qc(P.q[0], P.q[1], P.q[2], P.q[3]);
    const Eigen::Quaterniond q0(rest_rotations[4 * i], rest_rotations[4 * i + 1], rest_rotations[4 * i + 2],
                                rest_rotations[4 * i + 3]);
    const Eigen::Quaterniond q = qc * q0;
    for (int a = 0; a < 3; ++a) out_positions[3 * i + a] = float(p[a]);
    out_rotations[4 * i] = float(q.w());
    out_rotations[4 * i + 1] = float(q.x());
    out_rotations[4 * i + 2] = float(q.y());
    out_rotations[4 * i + 3] = float(q.z());
  }
}

}  // namespace cine
