#include "cine/ui/orbit_controls.h"

#include <algorithm>
#include <cmath>

namespace cine::ui {

bool apply_orbit_input(OrbitCamera& orbit, const OrbitInput& in, const OrbitSensitivity& s) {
  const OrbitCamera before = orbit;
  // Dragging right turns the scene right (the eye moves left around it); dragging down tilts it up.
  orbit.azimuth_deg = std::fmod(orbit.azimuth_deg - in.drag_dx * s.degrees_per_pixel, 360.f);
  orbit.elevation_deg = std::clamp(orbit.elevation_deg + in.drag_dy * s.degrees_per_pixel, -89.f, 89.f);
  if (in.wheel != 0)
    orbit.distance = std::clamp(orbit.distance * std::pow(s.zoom_per_step, in.wheel), s.min_distance, s.max_distance);
  return orbit.azimuth_deg != before.azimuth_deg || orbit.elevation_deg != before.elevation_deg ||
         orbit.distance != before.distance;
}

}  // namespace cine::ui
