#pragma once
// Painted force arrows: with the arrow tool on, a left drag on the scene places an arrow whose tail
// is the surface point under the press (from the depth of the rendered frame) and whose head is
// where the mouse lets go, in the view plane at the tail's depth. Existing arrows (tool on or off)
// are picked by their ends: a press near an arrow selects it; dragging its tail (or shaft) moves
// it, dragging its head re-aims and scales it, in the view plane at the grabbed end's depth;
// Delete (or the arrow panel's button, or the right-click menu) removes it. Each stroke, drag or removal is one undo step.
// The arrows form the project's painted field (fitted by radial basis functions,
// cine/physics/fields.h); its region is re-fitted around its arrows after every edit. A stroke
// that starts off the scene changes nothing and says so. Arrows are drawn as 3D arrows over the
// splats: the parts behind the frame's surface (its depth map) dimmed, the head a world-sized
// cone that shrinks with distance.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>
#include <utility>
#include <vector>

#include "cine/ui/editor_state.h"
#include "cine/ui/view_projection.h"

struct ImDrawList;

namespace cine::ui {

// Adds an arrow from `tail` to `head` (world) to the painted field, creating it if there is none;
// the field's region is re-fitted around its arrows. `extent`: the scene's size. Edits with the
// same non-zero `gesture` are one undo step.
Action add_painted_arrow(const Eigen::Vector3f& tail, const Eigen::Vector3f& head, double extent, uint64_t gesture = 0);
// A stroke's arrows, (tail, head) pairs, added as one undo step (`gesture`: an unused id, not 0).
using ArrowSpan = std::pair<Eigen::Vector3f, Eigen::Vector3f>;
Action add_painted_arrows(const std::vector<ArrowSpan>& arrows, double extent, uint64_t gesture);
// Scales arrow `arrow` of painted field `field` by `factor` (> 0): its tail stays, its force is
// multiplied (direction kept).
Action scale_arrow(int field, int arrow, double factor, double extent);

// The axis a dragged arrow end is held to: the view plane at the end's depth (the default), or
// the world X, Y or Z axis through the arrow's other end (keys X, Y, Z while dragging, as in Blender).
enum class ArrowAxis { view, x, y, z };
const char* arrow_axis_name(ArrowAxis a);
// Where the mouse puts a dragged end: on the view plane at `depth`, or on the line through
// `origin` along the axis, at the point nearest the mouse's view ray.
Eigen::Vector3f constrained_point(const ViewProjection& view, const Eigen::Vector2f& mouse, const Eigen::Vector3f& origin,
                                  ArrowAxis axis, float depth);

// Arrows along a stroke: window points at every `spacing` pixels of its path, the arrow from each
// to the next (tails on the surface; heads on the surface too, stroke_arrow, or in the view plane
// at the tail's depth).
struct StrokePath {
  std::vector<Eigen::Vector2f> points;  // the mouse positions of the stroke, in order
  // Window point at arc length `s` pixels along the path (the last point beyond its end).
  Eigen::Vector2f at(float s) const;
  float length() const;
};

// View depth of the surface under a window point, or nullopt where there is none.
using DepthAt = std::function<std::optional<float>(const Eigen::Vector2f& window)>;

// The stroke's arrow from window point `a` (its tail on the surface, at view depth `tail_depth`)
// to window point `b`. With `on_surface` the head is the surface point under `b` (the depth
// pick), so a stroke along a leaf that turns away from the camera follows it, where that surface
// continues the tail's: its depth within twice the arrow's view-plane length of the tail's (a
// slope under 63 degrees, not a leaf far behind). Otherwise, or off the splats, the head is in the
// view plane at the tail's depth.
ArrowSpan stroke_arrow(const ViewProjection& view, const DepthAt& depth_at, const Eigen::Vector2f& a, float tail_depth,
                       const Eigen::Vector2f& b, bool on_surface);

// Which end of an arrow a press grabbed.
enum class ArrowEnd { tail, head };
struct ArrowGrab {
  int field = -1, arrow = -1;
  ArrowEnd end = ArrowEnd::tail;
};
// The arrow end within `max_px` window pixels of `mouse` (heads first, then tails and shafts: a
// press on the shaft moves the arrow), nearest first; nullopt if none.
std::optional<ArrowGrab> grab_arrow(const Project& p, const ViewProjection& view, const Eigen::Vector2f& mouse,
                                    float max_px = 9.f);
// Moves the grabbed end to `world`: the tail moves the whole arrow (its force unchanged), the head
// changes the force to world - tail. Edits with the same `gesture` are one undo step.
Action move_arrow(const ArrowGrab& g, const Eigen::Vector3f& world, double extent, uint64_t gesture);
// Removes arrow `arrow` of painted field `field`; the field goes with its last arrow.
Action delete_arrow(int field, int arrow, double extent);
// The world point of the grabbed end.
Eigen::Vector3f arrow_end(const Project& p, const ArrowGrab& g);

// The arrow tool's settings: one arrow per drag, or a stroke that places arrows at a spacing.
struct ArrowTool {
  bool stroke = false;
  float spacing = 40.f;     // window pixels between the arrows of a stroke
  // A stroke's arrows follow the splat surface (stroke_arrow). Off by default: on the plant's leaves
  // the surface heads of one straight stroke can turn across each other (ArrowStroke test).
  bool on_surface = false;
};
constexpr float kArrowSpacingMin = 8.f, kArrowSpacingMax = 400.f;

struct ArrowStroke {
  bool active = false;
  ArrowAxis axis = ArrowAxis::view;  // the dragged end's constraint (X / Y / Z toggle it)
  // Stroke mode: the path so far and the arrows it has placed (added on release, one step).
  StrokePath path;
  std::vector<ArrowSpan> placed;
  int samples = 0;  // spacings of the path handled so far
  Eigen::Vector3f origin = Eigen::Vector3f::Zero();  // an edited arrow's tail when grabbed: the axis runs through it
  bool refused = false;  // started off the scene: the drag is swallowed until release (no orbit)
  Eigen::Vector3f tail = Eigen::Vector3f::Zero();
  float depth = 0;
  // An existing arrow being dragged (editing), where the press was, and the drag's undo gesture.
  bool editing = false;
  ArrowGrab grab;
  Eigen::Vector2f press = Eigen::Vector2f::Zero();
  uint64_t gesture = 0;
  ArrowGrab context;  // the arrow a right click opened the context menu of
};

// True if world point `p` lies behind the surface the frame shows at its window position (by
// more than 3% of the depth: an arrow painted on the surface lies on it); false off the scene or
// without a depth map (`depth_at` empty).
bool behind_surface(const ViewProjection& view, const DepthAt& depth_at, const Eigen::Vector3f& p);

// An arrow from `tail` to `head` (world) as a 3D arrow: the shaft in segments, each dimmed where
// it lies behind the surface of the frame (`depth_at`, may be empty: no occlusion), and a head of
// world length `head_length` (its width half of that) that perspective shrinks with distance.
void draw_arrow_3d(ImDrawList* draw, const ViewProjection& view, const DepthAt& depth_at, const Eigen::Vector3f& tail,
                   const Eigen::Vector3f& head, float head_length, uint32_t colour, float thickness = 3.f);

// Draws the painted arrows, lets the mouse grab them (when `mouse_free`: no handle took it), opens
// an arrow's context menu (select, delete) on a right click that did not drag (a right drag flies),
// and with `tool_on` turns other left drags in the viewport into new arrows (`tool.stroke`: a
// stroke of arrows `tool.spacing` pixels apart). While an arrow end is dragged, X / Y / Z hold it
// to that world axis (again: back to the view plane). With an arrow selected, = and - scale it
// by 1.25 and 0.8. Returns true while the mouse is on an arrow end or a stroke / drag is in
// progress (the camera leaves the mouse alone).
bool paint_arrows(const EditorState& s, bool tool_on, const ArrowTool& tool, bool mouse_free, ArrowStroke& stroke,
                  uint64_t& next_gesture, const ViewProjection& view, const DepthAt& depth_at, bool mouse_in_view,
                  ImDrawList* draw, std::vector<Action>& out);

// The selected arrow's panel (in the Forces and anchors panel): its tail and force, scale, Delete.
std::vector<Action> arrow_panel(const EditorState& s);

}  // namespace cine::ui
