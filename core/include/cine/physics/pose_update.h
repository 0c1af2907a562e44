#pragma once
// The per-Gaussian update: every Gaussian follows its cluster's transform, positions AND
// orientations (so covariances rotate). This is the bandwidth-bound hot loop of playback.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "cine/scene.h"

namespace cine {

// One cluster's transform for one frame, applied as
//   p = p0 + (D p0 + t)          (D = A - I; an identity pose is exactly D = 0, t = 0, so p == p0 bitwise)
//   q = qc * q0                  (Hamilton product, w x y z)
// A is a rotation for a plain simulated frame, or the blend of eq. 16 (then not quite a rotation).
struct alignas(64) ClusterPose {
  float d[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};  // row-major D = A - I
  float t[3] = {0, 0, 0};                    // scene units
  float q[4] = {1, 0, 0, 0};                 // cluster rotation, w x y z
};

// Fast path: SoA float arrays, parallel over Gaussians. rest_positions (n x 3), rest_rotations
// (n x 4), cluster_of (n), poses (K); writes out_positions (n x 3), out_rotations (n x 4).
void apply_cluster_poses(size_t n, const float* rest_positions, const float* rest_rotations, const int* cluster_of,
                         const ClusterPose* poses, float* out_positions, float* out_rotations);

// The same without the AVX2 path (what a CPU without AVX2 runs); gives the same bits as the above.
void apply_cluster_poses_portable(size_t n, const float* rest_positions, const float* rest_rotations,
                                  const int* cluster_of, const ClusterPose* poses, float* out_positions,
                                  float* out_rotations);

// Trusted reference (double, one Gaussian at a time, no threads) for tests.
void apply_cluster_poses_reference(size_t n, const float* rest_positions, const float* rest_rotations,
                                   const int* cluster_of, const ClusterPose* poses, float* out_positions,
                                   float* out_rotations);

// Bytes the fast path moves per Gaussian: reads 12 + 16 + 4, writes 12 + 16.
constexpr size_t apply_bytes_per_gaussian() { return 12 + 16 + 4 + 12 + 16; }

}  // namespace cine
