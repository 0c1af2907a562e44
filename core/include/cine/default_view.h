#pragma once
// The camera used when the user gives none: a 3/4 view (azimuth 45 degrees, elevation about 25
// degrees above the horizon) that frames the scene. Scenes are taken as z-up (as NeRF-synthetic
// and cinesplat's demo plant are) unless another up vector is given.
#include <Eigen/Core>

#include "cine/camera.h"
#include "cine/scene.h"

namespace cine {

// Bounds of the centres ignoring the `trim` fraction of outliers at each end of each axis
// (trained 3DGS scenes have far floaters that would shrink the subject to a dot).
Aabb robust_bounds(const SplatScene& scene, float trim = 0.02f);

// Looks at the centre of `box` from the 3/4 direction so that its bounding sphere fills the
// vertical field of view `fov_y_deg`.
Camera three_quarter_view(const Aabb& box, int width, int height, float fov_y_deg = 40.f,
                          const Eigen::Vector3f& up = Eigen::Vector3f::UnitZ());

}  // namespace cine
