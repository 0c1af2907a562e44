#pragma once
// The freeze brush: with the tool on, a left drag over the scene paints Gaussians into the
// project's anchor mask (cine/physics/anchor_mask.h: the physics anchors them like those inside an
// anchor region), or erases them from it while Alt is held (or the erase switch is on; Alt then
// paints). The brush is a disc of a screen radius in window pixels and selects what brush_select
// (cine/render/pick.h) selects: the Gaussians that visibly make up the disc's pixels in the frame
// shown. The frame is projected once when the stroke starts; every frame of the drag adds dabs
// along the mouse's path; the release applies the stroke as one undo step. A stroke over nothing,
// or one that changes nothing, leaves a message and no step. While the tool is on the frozen
// Gaussians are drawn as dots over the viewport (those not hidden behind the surface), the
// stroke's own in the paint colour.
#include <Eigen/Core>
#include <functional>
#include <vector>

#include "cine/render/pick.h"
#include "cine/ui/arrow_paint.h"
#include "cine/ui/editor_state.h"
#include "cine/ui/view_projection.h"

struct ImDrawList;

namespace cine::ui {

inline constexpr float kBrushRadiusMin = 2.f, kBrushRadiusMax = 300.f;  // window pixels

struct BrushTool {
  bool on = false;
  float radius = 24.f;  // window pixels
  bool erase = false;   // strokes erase (Alt does the other)
};
// The radius after `steps` presses of ] (negative: [): x 1.25 each, within the limits.
float brush_radius_step(float radius, int steps);

struct BrushStroke {
  bool active = false;
  bool erase = false;
  BrushCanvas canvas;                // the frame the stroke paints on, projected at its start
  std::vector<uint32_t> file_index;  // canvas Gaussian -> index in the scene file (empty: the same)
  std::vector<uint8_t> chosen;       // (canvas Gaussians) under some dab of the stroke
  Eigen::Vector2f last = Eigen::Vector2f::Zero();  // the last dab, render pixel coordinates
};

// The scene as the viewport shows it (posed at the frame shown) and, when its order is not the
// file's, each Gaussian's index in the file. Asked for once, when a stroke starts.
struct ShownScene {
  const SplatScene* scene = nullptr;
  const std::vector<uint32_t>* file_index = nullptr;
};
using ShownSceneFn = std::function<ShownScene()>;

// The edit a stroke makes: `indices` (scene file order) added to the anchor mask, or removed when
// `erase`; one undo step. No indices, or none that changes, gives a message and no step.
Action freeze_gaussians(std::vector<uint32_t> indices, bool erase);
// Empties the anchor mask (one undo step).
Action clear_frozen();

// Draws the brush and the frozen Gaussians, and with the tool on turns left drags in the viewport
// (without Shift, which pans) into strokes. Returns true while the brush holds the mouse.
bool freeze_brush(const EditorState& s, const BrushTool& tool, BrushStroke& stroke, const ShownSceneFn& shown,
                  const ViewProjection& view, const DepthAt& depth_at, bool mouse_in_view, ImDrawList* draw,
                  std::vector<Action>& out);

}  // namespace cine::ui
