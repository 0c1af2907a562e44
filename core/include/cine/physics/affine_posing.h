#pragma once
// Affine posing: each cluster's rigid pose replaced, frame by frame, by the affine map that best
// carries the rest centres of its cluster-graph neighbours onto their simulated centres (least
// squares about its own centre, pulled towards its own rotation). A cluster in a bending or
// stretching region then bends and stretches with it instead of moving as a rigid block, so its
// Gaussians follow the strain between the clusters' centres (the local deformation rigid clusters
// miss). The result is an ordinary ClusterPose (D is no longer a rotation), posed rigidly or skinned.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "cine/physics/pose_update.h"
#include "cine/physics/sim.h"
#include "cine/result.h"

namespace cine {

struct AffineFitParams {
  // Weight of the cluster's own rotation in the fit, relative to its neighbours' mean squared
  // distance: it keeps the fit well posed where the neighbours lie on a line or a plane.
  double rotation_weight = 0.1;
};

// Rest-only data of the fit, built once per model.
struct AffineFit {
  size_t cluster_count = 0;
  std::vector<uint32_t> start;     // (K + 1) neighbour range of cluster k
  std::vector<uint32_t> neighbour; // cluster ids
  std::vector<double> offset;      // (3 per neighbour) rest c_j - c_k
  std::vector<double> inverse;     // (K x 9) row-major (sum r r^T + lambda I)^-1
  std::vector<double> lambda;      // (K) weight of the own rotation
  std::vector<double> com;         // (K x 3) rest centres of mass
  std::vector<uint8_t> fixed;      // (K) pinned clusters keep their pose (identity)
};

// Fails when rotation_weight is not positive or the graph does not belong to the model.
Result<AffineFit> affine_fit(const PhysicsModel& model, const AffineFitParams& params = {});

// With u_k = D_k c_k + t_k the displacement of centre k, and r_j = c_j - c_k:
//   D'_k = (sum_j (u_j - u_k) r_j^T + lambda_k D_k) (sum_j r_j r_j^T + lambda_k I)^-1
//   t'_k = u_k - D'_k c_k                   (so c_k still goes to c_k + u_k)
// q is the rigid one. Identity poses give identity poses exactly (the rest scene is reproduced).
// Parallel over clusters, deterministic; `out` may not alias `rigid`.
void affine_cluster_poses(const AffineFit& fit, const ClusterPose* rigid, ClusterPose* out);

}  // namespace cine
