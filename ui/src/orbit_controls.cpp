#include "cine/ui/orbit_controls.h"

#include <algorithm>
#include <cmath>

namespace cine::ui {

bool apply_orbit_input(OrbitCamera& orbit, const OrbitInput& in, const OrbitSensitivity& s) {
  const OrbitCamera before = orbit;
  // Dragging right turns the scene right (the eye moves left around it); dragging down tilts it up.
  orbit.azimuth_deg = std::fmod(orbit.azimuth_deg - in.drag_dx * s.degrees_per_pixel, 360.f);
  orbit.elevation_deg = std::clamp(orbit.elevation_deg + in.drag_dy * s.degrees_per_pixel, -89.f, 89.f);
  if (in.wheel != 0) {
    const float distance = std::clamp(orbit.distance * std::pow(s.zoom_per_step, in.wheel), s.min_distance, s.max_distance);
    // Eye and target scale about the zoom point by the same factor: the view direction stays, and
    // the ray from the eye to the point is the same ray, so the point keeps its pixel.
    if (in.zoom_point) orbit.target = *in.zoom_point + (distance / orbit.distance) * (orbit.target - *in.zoom_point);
    orbit.distance = distance;
  }
  if ((in.pan_dx != 0 || in.pan_dy != 0) && in.view_height > 0) {
    // World units per pixel at the target's depth, so the point under the mouse stays under it.
    const float per_pixel = 2.f * orbit.distance * std::tan(orbit.fov_y_deg * 0.5f * 3.14159265f / 180.f) / in.view_height;
    const Camera cam = orbit.camera(16, 16);
    const Eigen::Vector3f right = cam.R.transpose() * Eigen::Vector3f::UnitX();
    const Eigen::Vector3f down = cam.R.transpose() * Eigen::Vector3f::UnitY();
    orbit.target -= per_pixel * (in.pan_dx * right + in.pan_dy * down);
  }
  return orbit.target != before.target || orbit.azimuth_deg != before.azimuth_deg || orbit.elevation_deg != before.elevation_deg ||
         orbit.distance != before.distance;
}

Eigen::Vector3f zoom_point_under(const ViewProjection& view, const Eigen::Vector2f& mouse, std::optional<float> surface_depth,
                                 const Eigen::Vector3f& target) {
  const float z = surface_depth && *surface_depth > 0 ? *surface_depth : view.depth(target);
  return view.to_world(mouse, z > 1e-6f ? z : 1e-6f);
}

}  // namespace cine::ui
