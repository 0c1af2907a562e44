#pragma once
// Gaussians regrouped cluster by cluster for playback. The pose update re-lays a cluster's pose
// whenever the cluster changes from one Gaussian to the next; in a file's order that is every few
// Gaussians (a trained PLY's order follows densification, not space), in cluster order once per
// cluster. Playback works on the regrouped copy; anything written for the user (trajectories,
// PLY sequences) goes back to the file's order.
#include <cstdint>
#include <vector>

#include "cine/scene.h"

namespace cine {

struct ClusterOrder {
  std::vector<uint32_t> source;  // (n) playback index -> index in the scene (file order)
  std::vector<int> cluster_of;   // (n) cluster of each playback Gaussian, non-decreasing
};

// Stable counting sort of the Gaussians by cluster label (labels in [0, cluster_count)).
ClusterOrder order_by_cluster(const std::vector<int>& label, size_t cluster_count);

// The scene's Gaussians in the given order: out Gaussian j = scene Gaussian source[j].
SplatScene gathered(const SplatScene& scene, const std::vector<uint32_t>& source);

// Back to the file's order: positions and rotations of playback Gaussian j go to index source[j]
// of `scene_order` (which must already have the scene's size).
void scatter_pose(const std::vector<uint32_t>& source, const SplatScene& playback, SplatScene& scene_order);

}  // namespace cine
