#pragma once
// Mouse controls of the viewer's orbit camera as a pure function of the input, so they can be
// tested without a window: drag to rotate around the target, pan (middle or shift drag) to move
// the target in the view plane, wheel to zoom.
#include "cine/orbit_camera.h"

namespace cine::ui {

struct OrbitInput {
  float drag_dx = 0, drag_dy = 0;  // pixels the mouse moved with the left button held
  float wheel = 0;                 // wheel steps (positive = towards the screen = zoom in)
  float pan_dx = 0, pan_dy = 0;    // pixels the mouse moved while panning
  float view_height = 0;           // viewport height in pixels (pan speed: the target follows the mouse)
};

struct OrbitSensitivity {
  float degrees_per_pixel = 0.3f;
  float zoom_per_step = 0.9f;  // distance factor per wheel step
  float min_distance = 1e-3f, max_distance = 1e5f;
};

// Applies one frame of input; returns true if the camera changed. Elevation stays in (-89, 89).
bool apply_orbit_input(OrbitCamera& orbit, const OrbitInput& input, const OrbitSensitivity& s = {});

}  // namespace cine::ui
