#pragma once
// Mouse controls of the viewer's orbit camera as a pure function of the input, so they can be
// tested without a window: drag to rotate around the target, pan (middle or shift drag) to move
// the target in the view plane, wheel to zoom toward the point under the cursor (as Blender's
// "zoom to mouse position" and SuperSplat do): the eye and the target scale about that point, so
// it stays under the cursor and the orbit's pivot follows the zoom.
#include <optional>

#include "cine/orbit_camera.h"
#include "cine/ui/view_projection.h"

namespace cine::ui {

struct OrbitInput {
  float drag_dx = 0, drag_dy = 0;  // pixels the mouse moved with the left button held
  float wheel = 0;                 // wheel steps (positive = towards the screen = zoom in)
  float pan_dx = 0, pan_dy = 0;    // pixels the mouse moved while panning
  float view_height = 0;           // viewport height in pixels (pan speed: the target follows the mouse)
  // The world point the wheel zooms toward (zoom_point_under); none: toward the target.
  std::optional<Eigen::Vector3f> zoom_point;
};

struct OrbitSensitivity {
  float degrees_per_pixel = 0.3f;
  float zoom_per_step = 0.9f;  // distance factor per wheel step
  float min_distance = 1e-3f, max_distance = 1e5f;
};

// Applies one frame of input; returns true if the camera changed. Elevation stays in (-89, 89).
bool apply_orbit_input(OrbitCamera& orbit, const OrbitInput& input, const OrbitSensitivity& s = {});

// The world point under window position `mouse` that a wheel step zooms toward: the surface there
// (`surface_depth`, the rendered frame's view depth under the cursor) or, off the splats, the point
// of the cursor's ray at the orbit target's depth.
Eigen::Vector3f zoom_point_under(const ViewProjection& view, const Eigen::Vector2f& mouse, std::optional<float> surface_depth,
                                 const Eigen::Vector3f& target);

}  // namespace cine::ui
