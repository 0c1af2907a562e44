#pragma once
// u = D p + t: the displacement a cluster pose gives the rest point p (ClusterPose's convention,
// cine/physics/pose_update.h), in double; what the affine and relaxed posings fit against.
#include "cine/physics/fields.h"
#include "cine/physics/pose_update.h"

namespace cine {

inline Vec3d pose_displacement(const ClusterPose& P, const double* p) {
  Vec3d u;
  for (int r = 0; r < 3; ++r)
    u[r] = double(P.d[3 * r]) * p[0] + double(P.d[3 * r + 1]) * p[1] + double(P.d[3 * r + 2]) * p[2] + double(P.t[r]);
  return u;
}

}  // namespace cine
