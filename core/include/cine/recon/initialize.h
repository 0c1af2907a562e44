#pragma once
// Starting scenes for training, as 3DGS makes them: isotropic Gaussians whose scale is the RMS
// distance to the 3 nearest neighbours, identity rotation, opacity 0.1, SH DC from the colour.
#include <cstdint>
#include <vector>

#include "cine/scene.h"

namespace cine::recon {

// From points (m x 3) and colours (m x 3, [0,1]); sh_degree sets the storage size (rest = 0).
SplatScene scene_from_points(const std::vector<float>& points, const std::vector<float>& colors, int sh_degree);

// `count` random points uniform in the box, random colours (3DGS's synthetic-scene initialisation).
SplatScene random_scene_in_box(const Aabb& box, size_t count, int sh_degree, uint64_t seed);

}  // namespace cine::recon
