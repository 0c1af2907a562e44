#pragma once
// Adaptive resolution (clustering.adaptive): SuperGaussians finer where the motion strains and
// coarser where it is rigid or still, at the cluster count of the uniform grid. A rigid cluster's
// error grows with its size times the displacement gradient g across it; the count it costs falls
// with its size cubed, so the size that minimises the summed error at a fixed count goes as
// g^(-2/5). Each Gaussian takes the level (voxel factor 2, 2^(1/2), 1, 2^(-1/2), 1/2, 2^(-3/2))
// nearest to (g / g_median)^(-2/5) (g_median over the Gaussians that move), each level is clustered
// on its own (cine/physics/cluster.h) and the base voxel is adjusted (secant steps, then bisection
// once the target is bracketed) until the count is within 3% of the target, or as near as the
// count's steps allow.
#include <cstdint>
#include <vector>

#include "cine/physics/cluster.h"
#include "cine/result.h"
#include "cine/scene.h"

namespace cine {

// `strain` (n): the displacement gradient at each Gaussian (spread_pilot_strain); `target_count`:
// the clusters wanted. The result's voxel_size is the base voxel used.
Result<Clustering> adaptive_clustering(const SplatScene& scene, const ClusterParams& params,
                                       const std::vector<uint8_t>* anchored, const std::vector<float>& strain,
                                       size_t target_count);

}  // namespace cine
