#include "cine/physics/pose_update.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cstddef>
#include <cstring>
#include <vector>

#include "cine/parallel.h"
#include "cine/physics/secondary_motion.h"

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


// Gaussian i through the 4-wide path; `last` stores only its 3 position floats (bounded write).
inline void apply_one(size_t i, bool last, const float* rp, const float* rq, const PoseVec& Q, float* op, float* oq) {
  if (!last) {
    store4(op + 3 * i, move_point(Q, load4(rp + 3 * i)));
  } else {
    const float in[4] = {rp[3 * i], rp[3 * i + 1], rp[3 * i + 2], 0.0f};
    float outp[4];
    store4(outp, move_point(Q, load4(in)));
    std::memcpy(op + 3 * i, outp, 3 * sizeof(float));
  }
  store4(oq + 4 * i, rotate_quat(Q, load4(rq + 4 * i)));
}

// Gaussians [b, e) of one parallel chunk, 4 floats at a time. Gaussians of one cluster mostly come
// in runs (the clustering follows the scene's spatial order), so the pose is re-laid only when the
// cluster changes (a per-call table of all K poses was slower: it does not stay in L2 for K ~ 10^4).
// Positions are 3 floats: a 4-float store reaches one float into the next Gaussian, which the next
// iteration overwrites; the chunk's last Gaussian is stored bounded so that no thread writes outside
// its chunk and nothing reads past the arrays.
void apply_range(size_t b, size_t e, const float* __restrict rp, const float* __restrict rq, const int* __restrict cl,
                 const ClusterPose* __restrict poses, float* __restrict op, float* __restrict oq) {
  int cur = cl[b];
  PoseVec Q = pose_vec(poses[cur]);
  for (size_t i = b; i < e; ++i) {
    if (cl[i] != cur) cur = cl[i], Q = pose_vec(poses[cur]);
    apply_one(i, i + 1 == e, rp, rq, Q, op, oq);
  }
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
// The same arithmetic two Gaussians at a time in 8-float AVX2 registers: each 128-bit half holds one
// Gaussian and computes exactly what the 4-wide path computes, so both paths give the same bits
// (tests check this). Halves the instructions per Gaussian, which made the loop CPU-bound.
#define CINE_AVX2 __attribute__((target("avx2")))
typedef float v8 __attribute__((vector_size(32)));
typedef int i8 __attribute__((vector_size(32)));
#if defined(__clang__)
#define CINE_SHUF8(v, ...) __builtin_shufflevector(v, v, __VA_ARGS__)
#else
#define CINE_SHUF8(v, ...) __builtin_shuffle(v, i8{__VA_ARGS__})
#endif

struct PoseVec8 {
  v8 c0, c1, c2, t, a0, s1, s2, s3;
};
CINE_AVX2 inline v8 twice(v4 a) {
  float f[8];
  std::memcpy(f, &a, 16), std::memcpy(f + 4, &a, 16);
  v8 v;
  std::memcpy(&v, f, 32);
  return v;
}
CINE_AVX2 inline PoseVec8 widen(const PoseVec& P) {
  return {twice(P.c0), twice(P.c1), twice(P.c2), twice(P.t), twice(P.a0), twice(P.s1), twice(P.s2), twice(P.s3)};
}
CINE_AVX2 inline v8 load8(const float* p) {
  v8 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
CINE_AVX2 inline void store8(float* p, v8 v) { std::memcpy(p, &v, sizeof v); }

CINE_AVX2 void apply_range_avx2(size_t b, size_t e, const float* __restrict rp, const float* __restrict rq,
                                const int* __restrict cl, const ClusterPose* __restrict poses, float* __restrict op,
                                float* __restrict oq) {
  int cur = cl[b];
  PoseVec Q = pose_vec(poses[cur]);
  PoseVec8 W = widen(Q);
  size_t i = b;
  // A pair reads 8 position floats from 3i and writes 8 (two beyond the pair, into Gaussian i+2,
  // which a later step overwrites), so pairs stop while a third Gaussian remains in the chunk.
  while (i + 2 < e) {
    if (cl[i] == cur && cl[i + 1] == cur) {
      // [x0 y0 z0 x1 y1 z1 x2 y2] -> halves [x0 y0 z0 .] [x1 y1 z1 .]
      const v8 p = CINE_SHUF8(load8(rp + 3 * i), 0, 1, 2, 3, 3, 4, 5, 6);
      const v8 m = p + (((W.c0 * CINE_SHUF8(p, 0, 0, 0, 0, 4, 4, 4, 4) + W.c1 * CINE_SHUF8(p, 1, 1, 1, 1, 5, 5, 5, 5)) +
                         W.c2 * CINE_SHUF8(p, 2, 2, 2, 2, 6, 6, 6, 6)) + W.t);
      store8(op + 3 * i, CINE_SHUF8(m, 0, 1, 2, 4, 5, 6, 7, 7));
      const v8 q = load8(rq + 4 * i);
      store8(oq + 4 * i, ((W.a0 * q + W.s1 * CINE_SHUF8(q, 1, 0, 3, 2, 5, 4, 7, 6)) + W.s2 * CINE_SHUF8(q, 2, 3, 0, 1, 6, 7, 4, 5)) +
                             W.s3 * CINE_SHUF8(q, 3, 2, 1, 0, 7, 6, 5, 4));
      i += 2;
    } else {  // a cluster boundary: one Gaussian through the 4-wide path, then re-lay the pose
      if (cl[i] != cur) cur = cl[i], Q = pose_vec(poses[cur]), W = widen(Q);
      apply_one(i, false, rp, rq, Q, op, oq);
      ++i;
    }
  }
  for (; i < e; ++i) {
    if (cl[i] != cur) cur = cl[i], Q = pose_vec(poses[cur]);
    apply_one(i, i + 1 == e, rp, rq, Q, op, oq);
  }
}

bool has_avx2() {
  static const bool yes = __builtin_cpu_supports("avx2");
  return yes;
}
#else
bool has_avx2() { return false; }
void apply_range_avx2(size_t b, size_t e, const float* rp, const float* rq, const int* cl, const ClusterPose* poses,
                      float* op, float* oq) {
  apply_range(b, e, rp, rq, cl, poses, op, oq);
}
#endif

void apply_parallel(bool wide, size_t n, const float* rp, const float* rq, const int* cl, const ClusterPose* poses,
                    float* op, float* oq, const float* offsets = nullptr) {
  if (n == 0) return;
  // 2^16 Gaussians (3.8 MB moved) per chunk: few chunks, evenly shared by the threads.
  parallel_for(n, 65536, [=](size_t b, size_t e) {
    // With offsets, blocks of 2048 Gaussians: each block's positions (24 KB) are still in L1/L2
    // when its offsets are added. Every Gaussian's pose arithmetic is the same in any block split.
    const size_t block = offsets ? 2048 : e - b;
    for (size_t s = b; s < e; s += block) {
      const size_t t = std::min(e, s + block);
      if (wide) apply_range_avx2(s, t, rp, rq, cl, poses, op, oq);
      else apply_range(s, t, rp, rq, cl, poses, op, oq);
      if (offsets)
        for (size_t i = 3 * s; i < 3 * t; ++i) op[i] += offsets[i];
    }
  });
}
}  // namespace

// Vector code, bitwise equal to the scalar formula of apply.h; AVX2 where the CPU has it.
void apply_cluster_poses(size_t n, const float* rest_positions, const float* rest_rotations, const int* cluster_of,
                         const ClusterPose* poses, float* out_positions, float* out_rotations) {
  apply_parallel(has_avx2(), n, rest_positions, rest_rotations, cluster_of, poses, out_positions, out_rotations);
}

void apply_cluster_poses_offset(size_t n, const float* rest_positions, const float* rest_rotations, const int* cluster_of,
                                const ClusterPose* poses, const float* offsets, float* out_positions,
                                float* out_rotations) {
  apply_parallel(has_avx2(), n, rest_positions, rest_rotations, cluster_of, poses, out_positions, out_rotations, offsets);
}

void apply_cluster_poses_portable(size_t n, const float* rest_positions, const float* rest_rotations,
                                  const int* cluster_of, const ClusterPose* poses, float* out_positions,
                                  float* out_rotations) {
  apply_parallel(false, n, rest_positions, rest_rotations, cluster_of, poses, out_positions, out_rotations);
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
