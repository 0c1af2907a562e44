#pragma once
// Painted force arrows: with the arrow tool on, a left drag on the scene places an arrow whose tail
// is the surface point under the press (from the depth of the rendered frame) and whose head is
// where the mouse lets go, in the view plane at the tail's depth. The arrows form the project's
// painted field (fitted by radial basis functions, cine/physics/fields.h), one stroke one undo
// step. A stroke that starts off the scene changes nothing and says so.
#include <Eigen/Core>
#include <functional>
#include <optional>
#include <vector>

#include "cine/ui/editor_state.h"
#include "cine/ui/view_projection.h"

struct ImDrawList;

namespace cine::ui {

// Adds an arrow from `tail` to `head` (world) to the painted field, creating it if there is none;
// the field's region is re-fitted around its arrows. `extent`: the scene's size.
Action add_painted_arrow(const Eigen::Vector3f& tail, const Eigen::Vector3f& head, double extent);

struct ArrowStroke {
  bool active = false;
  bool refused = false;  // started off the scene: the drag is swallowed until release (no orbit)
  Eigen::Vector3f tail = Eigen::Vector3f::Zero();
  float depth = 0;
};

// View depth of the surface under a window point, or nullopt where there is none.
using DepthAt = std::function<std::optional<float>(const Eigen::Vector2f& window)>;

// Draws the painted arrows, and with `tool_on` turns left drags in the viewport into arrows.
// Returns true while a stroke is in progress (the camera leaves the mouse alone).
bool paint_arrows(const EditorState& s, bool tool_on, ArrowStroke& stroke, const ViewProjection& view,
                  const DepthAt& depth_at, bool mouse_in_view, ImDrawList* draw, std::vector<Action>& out);

}  // namespace cine::ui
