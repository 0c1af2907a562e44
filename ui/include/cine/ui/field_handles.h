#pragma once
// Handles of fields and anchors in the viewport, drawn on ImGui's draw lists (no gizmo package):
// a region sphere's centre and radius, a wind / oscillation direction, a spiral's centre and axis,
// an anchor's centre and size. Where the handles are and what dragging one does are plain
// functions (handles_of, drag_handle), tested without a window; viewport_handles draws them and
// turns mouse drags into edits, one drag = one undo step.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "cine/ui/arrow_paint.h"
#include "cine/ui/editor_state.h"
#include "cine/ui/view_projection.h"

struct ImDrawList;

namespace cine::ui {

struct Handle {
  enum class Kind { region_center, region_radius, direction_tip, spiral_center, axis_tip, anchor_center, anchor_size };
  Kind kind = Kind::region_center;
  Selection owner;                                  // the field or anchor it edits
  Eigen::Vector3f world = Eigen::Vector3f::Zero();  // where it is
  Eigen::Vector3f base = Eigen::Vector3f::Zero();   // tips and radii: the point they are measured from
};

// Handles of the fields not hidden and of the anchors (a painted field's region has none: it
// follows the arrows). `right`: the camera's right axis in world
// (radius handles sit to the right of their centre); `arrow`: world length of direction arrows.
std::vector<Handle> handles_of(const Project& p, const std::vector<uint8_t>& hidden, const Aabb& bounds,
                               const Eigen::Vector3f& right, float arrow);
// The edit that moves handle `h` to `world`.
Action drag_handle(const Handle& h, const Eigen::Vector3f& world, uint64_t gesture);

struct HandleDrag {
  bool active = false;
  Handle handle;
  float depth = 0;       // view depth the handle moves at
  uint64_t gesture = 0;
};

// Draws the handles of the state's document into `draw` and handles the left mouse on them
// (mouse position and buttons from ImGui's IO). What lies behind the surface the frame shows
// (`depth_at`, may be empty: nothing is) is drawn dimmed and thinner, as painted arrows are:
// dots, direction arrows, region and anchor outlines, piece by piece. Returns true when the mouse
// is on a handle or dragging one, so that the camera leaves the mouse alone.
bool viewport_handles(const EditorState& s, const std::vector<uint8_t>& hidden, HandleDrag& drag, uint64_t& next_gesture,
                      const ViewProjection& view, const DepthAt& depth_at, ImDrawList* draw, std::vector<Action>& out);

}  // namespace cine::ui
