#include "cine/apply.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cstddef>
#include <cstring>
#include <vector>

#include "cine/parallel.h"

namespace cine {

namespace {
// Four floats in one SSE/NEON register (GCC/Clang vector extension: portable, no intrinsics).
typedef float v4 __attribute__((vector_size(16)));
typedef int i4 __attribute__((vector_size(16)));

inline v4 load4(const float* p) {
  v4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void store4(float* p, v4 v) { std::memcpy(p, &v, sizeof v); }
#if defined(__clang__)
#define CINE_SHUF(v, a, b, c, d) __builtin_shufflevector(v, v, a, b, c, d)
#define CINE_SHUF2(u, v, a, b, c, d) __builtin_shufflevector(u, v, a, b, c, d)
#else
#define CINE_SHUF(v, a, b, c, d) __builtin_shuffle(v, i4{a, b, c, d})
#define CINE_SHUF2(u, v, a, b, c, d) __builtin_shuffle(u, v, i4{a, b, c, d})
#endif

// One cluster's pose re-laid for the vector loop: the columns of D and t (lane 3 unused), and the
// quaternion product's four coefficient vectors with the Hamilton signs baked in, so that
//   q = A0 b + S1 b[1,0,3,2] + S2 b[2,3,0,1] + S3 b[3,2,1,0]
// evaluates, lane by lane, the same products summed in the same order as the scalar formula
// (adding a negated product is bitwise the same as subtracting it; -ffp-contract=off).
struct alignas(64) PoseVec {
  v4 c0, c1, c2, t;
  v4 a0, s1, s2, s3;
};

// From the 64-byte ClusterPose with four 16-byte loads and shuffles (it runs once per run of one
// cluster's Gaussians). Lane 3 of the columns is don't-care: it only reaches the float that the
// next Gaussian overwrites. Multiplying by +-1 is exact, so the signs are those of v4{-ax, ...}.
PoseVec pose_vec(const ClusterPose& P) {
  const v4 r0 = load4(P.d), r1 = load4(P.d + 4), r2 = load4(P.d + 8);  // d0-3, d4-7, d8 t0 t1 t2
  static_assert(offsetof(ClusterPose, t) == offsetof(ClusterPose, d) + 9 * sizeof(float), "t follows d");
  const v4 q = load4(P.q);
  PoseVec v;
  v.c0 = CINE_SHUF2(r0, r1, 0, 3, 6, 7);
  v.c1 = CINE_SHUF2(r0, r1, 1, 4, 7, 7);
  v.c2 = CINE_SHUF2(CINE_SHUF2(r0, r1, 2, 5, 2, 5), r2, 0, 1, 4, 4);
  v.t = CINE_SHUF(r2, 1, 2, 3, 3);
  v.a0 = CINE_SHUF(q, 0, 0, 0, 0);
  v.s1 = CINE_SHUF(q, 1, 1, 1, 1) * v4{-1.0f, 1.0f, -1.0f, 1.0f};
  v.s2 = CINE_SHUF(q, 2, 2, 2, 2) * v4{-1.0f, 1.0f, 1.0f, -1.0f};
  v.s3 = CINE_SHUF(q, 3, 3, 3, 3) * v4{-1.0f, -1.0f, 1.0f, 1.0f};
  return v;
}

inline v4 rotate_quat(const PoseVec& P, v4 b) {
  return ((P.a0 * b + P.s1 * CINE_SHUF(b, 1, 0, 3, 2)) + P.s2 * CINE_SHUF(b, 2, 3, 0, 1)) + P.s3 * CINE_SHUF(b, 3, 2, 1, 0);
}
inline v4 move_point(const PoseVec& P, v4 p) {
  return p + (((P.c0 * CINE_SHUF(p, 0, 0, 0, 0) + P.c1 * CINE_SHUF(p, 1, 1, 1, 1)) + P.c2 * CINE_SHUF(p, 2, 2, 2, 2)) + P.t);
}


// Gaussians [b, e) of one parallel chunk. Gaussians of one cluster mostly come in runs (the
// clustering follows the scene's spatial order), so the pose is re-laid only when the cluster
// changes (a per-call table of all K poses was slower: it does not stay in L2 for K ~ 10^4).
void apply_range(size_t b, size_t e, const float* __restrict rp, const float* __restrict rq, const int* __restrict cl,
                 const ClusterPose* __restrict poses, float* __restrict op, float* __restrict oq) {
  int cur = cl[b];
  PoseVec Q = pose_vec(poses[cur]);
  // Positions are 3 floats: a 4-float load/store reaches one float into the next Gaussian, which
  // the next iteration overwrites; the chunk's last Gaussian goes through a bounded copy so that
  // no thread writes outside its chunk and nothing reads past the arrays.
  for (size_t i = b; i + 1 < e; ++i) {
    if (cl[i] != cur) cur = cl[i], Q = pose_vec(poses[cur]);
    store4(op + 3 * i, move_point(Q, load4(rp + 3 * i)));
    store4(oq + 4 * i, rotate_quat(Q, load4(rq + 4 * i)));
  }
  const size_t i = e - 1;
  if (cl[i] != cur) cur = cl[i], Q = pose_vec(poses[cur]);
  const float in[4] = {rp[3 * i], rp[3 * i + 1], rp[3 * i + 2], 0.0f};
  float outp[4];
  store4(outp, move_point(Q, load4(in)));
  std::memcpy(op + 3 * i, outp, 3 * sizeof(float));
  store4(oq + 4 * i, rotate_quat(Q, load4(rq + 4 * i)));
}
}  // namespace

// 4-wide float vectors, bitwise equal to the scalar formula of apply.h.
void apply_cluster_poses(size_t n, const float* rest_positions, const float* rest_rotations, const int* cluster_of,
                         const ClusterPose* poses, float* out_positions, float* out_rotations) {
  if (n == 0) return;
  // 2^16 Gaussians (3.8 MB moved) per chunk: few chunks, evenly shared by the threads.
  parallel_for(n, 65536, [=](size_t b, size_t e) {
    apply_range(b, e, rest_positions, rest_rotations, cluster_of, poses, out_positions, out_rotations);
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
