#pragma once
// Skinning: the alternative to rigid clusters for delta_i of the paper's eq. 15 (local deformation).
// Instead of following only its own cluster, each Gaussian follows a blend of its own cluster's
// transform and those of its cluster's neighbours in the cluster constraint graph, weighted by a
// smooth kernel of its rest distance to each cluster's rest centre of mass (linear blend skinning).
// Gaussians near a cluster boundary then move with both sides instead of jumping between them.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "cine/physics/pose_update.h"
#include "cine/result.h"
#include "cine/scene.h"
#include "cine/physics/sim.h"

namespace cine {

struct SkinningParams {
  double sigma_voxels = 0.25;  // kernel width sigma = sigma_voxels x the clustering's voxel size (bench: 0.25 beats 0.5, 1)
};

// A fixed number of influences per Gaussian: the own cluster first, then the neighbours with the
// largest weights; unused slots hold the own cluster with weight 0. Weights are >= 0 and sum to 1.
constexpr int kSkinningInfluences = 4;

struct SkinningWeights {
  size_t gaussian_count = 0;
  size_t cluster_count = 0;      // poses that apply_skinned_poses reads
  std::vector<int32_t> cluster;  // (n x kSkinningInfluences) cluster ids
  std::vector<float> weight;     // (n x kSkinningInfluences)
};

// Weight of cluster j for Gaussian i: exp(-|p_i - c_j|^2 / (2 sigma^2)), c_j the rest centre of
// mass, over the own cluster and its graph neighbours; the own cluster and the kSkinningInfluences-1
// heaviest neighbours kept (those below 1e-6 of the heaviest dropped), normalised to sum 1.
// Anchored Gaussians and those of pinned clusters keep their own cluster only (they never move).
// Fails when sigma_voxels is not positive or the model does not belong to the scene.
Result<SkinningWeights> skinning_weights(const SplatScene& rest, const PhysicsModel& model,
                                         const SkinningParams& params = {});

// The rows of `w` in the given order: out row j = w's row source[j] (for a regrouped scene,
// cine/physics/cluster_order.h).
SkinningWeights gathered(const SkinningWeights& w, const std::vector<uint32_t>& source);

// Linear blend skinning, parallel over Gaussians, deterministic:
//   p = p0 + sum_k w_k (D_k p0 + t_k)              (= sum_k w_k (p0 + D_k p0 + t_k) as the weights sum to 1,
//                                                    written so that identity poses give p0 exactly)
//   q = normalise(sum_k w_k s_k q_k) * q0         (s_k = +-1 puts q_k in the own cluster's hemisphere)
// rest_positions (n x 3), rest_rotations (n x 4), poses (w.cluster_count); writes out_positions (n x 3), out_rotations (n x 4).
void apply_skinned_poses(size_t n, const float* rest_positions, const float* rest_rotations, const SkinningWeights& w,
                         const ClusterPose* poses, float* out_positions, float* out_rotations);

}  // namespace cine
