#pragma once
// Fly navigation and framing for the viewport's orbit camera, as pure functions of the input so
// they are tested without a window. While the right button is held, a drag looks around from the
// eye (the eye stays, the target swings around it) and W/A/S/D/Q/E move the eye and the target
// together at a speed scaled to the scene (shift: faster). Framing keeps the view direction and
// fits a box's bounding sphere (frame all, frame selection).
#include <optional>

#include "cine/orbit_camera.h"
#include "cine/project/project.h"
#include "cine/scene.h"
#include "cine/ui/editor_state.h"

namespace cine::ui {

struct FlyInput {
  float look_dx = 0, look_dy = 0;       // pixels the mouse moved with the right button held
  float forward = 0, right = 0, up = 0;  // -1, 0, +1 each: S/W, A/D, Q/E
  bool fast = false;                      // shift held
  float dt = 0;                           // seconds since the last frame
  float scene_extent = 1;                 // the scene's size (its bounding box diagonal), scene units
};

struct FlySensitivity {
  float degrees_per_pixel = 0.2f;
  float extents_per_second = 0.4f;  // speed: fraction of the scene crossed per second
  float fast_factor = 4.f;
  float max_dt = 0.1f;              // a stalled frame does not jump the camera
};

// Applies one frame of fly input; returns true if the camera changed. The eye stays put while
// looking around; elevation stays in (-89, 89) as the orbit's does.
bool apply_fly_input(OrbitCamera& orbit, const FlyInput& input, const FlySensitivity& s = {});

// The orbit looking along the same direction at the centre of `box`, at the distance where the
// box's bounding sphere fills the smaller field of view of a width x height view (as framing).
OrbitCamera frame_box(const OrbitCamera& current, const Aabb& box, int width, int height);

// The region the selection occupies: a field's region sphere (radius + falloff; a global field:
// its spiral centre or the scene), an anchor's box or sphere, a painted arrow's tail and head (the
// painted field: all its arrows). nullopt when nothing is selected.
std::optional<Aabb> selection_bounds(const Project& p, const Selection& sel, const Aabb& scene);

// Frames the selection's region from the current view direction (nothing selected: no change).
Action frame_selection();
// Switches the viewport's view mode.
Action set_view_mode(ViewMode m);

}  // namespace cine::ui
