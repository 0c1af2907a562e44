#pragma once
// A camera on a sphere around a target: what the editor's drag-to-rotate / wheel-to-zoom controls
// move, and what a turntable loop (cinesplat-cli orbit) steps around. Azimuth and elevation are
// measured in the same horizontal basis as three_quarter_view (default_view.h), so the default
// orbit (azimuth 45, elevation 25) starts at the default 3/4 view.
#include <Eigen/Core>

#include "cine/camera.h"
#include "cine/scene.h"

namespace cine {

struct OrbitCamera {
  Eigen::Vector3f target = Eigen::Vector3f::Zero();  // world, scene units
  Eigen::Vector3f up = Eigen::Vector3f::UnitZ();     // unit, world
  float distance = 1.f;                              // eye to target, scene units (> 0)
  float azimuth_deg = 45.f;                          // around up
  float elevation_deg = 25.f;                        // above the plane normal to up, clamped to +-89
  float fov_y_deg = 40.f;

  Eigen::Vector3f eye() const;
  Camera camera(int width, int height) const;

  // The orbit whose start is three_quarter_view(box, width, height, fov_y_deg, up).
  static OrbitCamera framing(const Aabb& box, int width, int height, float fov_y_deg = 40.f,
                             const Eigen::Vector3f& up = Eigen::Vector3f::UnitZ());
};

// Frame `frame` of a turntable loop of `frames` frames: the orbit turned by 360 * frame / frames
// degrees, so frame `frames` would be frame 0 again (a loop renders frames 0 .. frames-1 only).
Camera turntable_camera(const OrbitCamera& start, int frame, int frames, int width, int height);

}  // namespace cine
