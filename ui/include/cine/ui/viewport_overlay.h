#pragma once
// What the viewport adds over its picture and its camera for the view (ImGui side of the pure
// functions in fly_controls.h and view_mode_colours.h): fly input read from the mouse and keys,
// the view mode's legend in a corner, the force-arrow glyphs as 3D arrows.
#include <vector>

#include "cine/render/view_modes.h"
#include "cine/ui/arrow_paint.h"
#include "cine/ui/fly_controls.h"
#include "cine/ui/view_mode_colours.h"

struct ImDrawList;
struct ImGuiIO;

namespace cine::ui {

// This frame's fly input: the right button's drag and W/A/S/D/Q/E (shift: fast). Zero unless the
// right button is down.
FlyInput fly_input(const ImGuiIO& io, float scene_extent);

// The legend of `mode` in the top-left corner of the rectangle at (x, y); `note` on a line of its
// own under it when not empty (e.g. "waiting for the loop").
void draw_legend(ImDrawList* draw, float x, float y, ViewMode mode, const std::vector<LegendLine>& lines,
                 const char* note = "");

// Glyphs as 3D arrows coloured by magnitude (heat ramp), dimmed where the splats hide them.
void draw_glyphs(ImDrawList* draw, const ViewProjection& view, const DepthAt& depth_at,
                 const std::vector<FieldGlyph>& glyphs, float head_length);

}  // namespace cine::ui
