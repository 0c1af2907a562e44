#include <imgui_internal.h>

#include <algorithm>
#include <cmath>

#include "cine/ui/field_handles.h"
#include "cine/ui/orbit_controls.h"
#include "cine/ui/preview_resolution.h"
#include "cine/ui/viewport_overlay.h"
#include "editor_session.h"

namespace cine::editor {
namespace {

// The viewport: the window between the side panels, below the menu and above the timeline.
struct ViewportRect {
  float x = 0, y = 0, w = 1, h = 1;
  bool contains(const ImVec2& p) const { return p.x >= x && p.x < x + w && p.y >= y && p.y < y + h; }
};
ViewportRect viewport_rect(int win_w, int win_h) {
  const float side = 340.f, top = ImGui::GetFrameHeight(), bottom = ui::bottom_strip_height();
  return {side, top, std::max(1.f, win_w - 2 * side), std::max(1.f, win_h - top - bottom)};
}

}  // namespace

void viewport_input(EditorSession& s, int window_w, int window_h, Actions& actions) {
  ui::EditorState& state = s.state;
  const ImGuiIO& io = ImGui::GetIO();
  const ViewportRect rect = viewport_rect(window_w, window_h);
  state.view.viewport_w = int(rect.w), state.view.viewport_h = int(rect.h);
  // While the camera moves, or a slider, handle or arrow end is held, the picture renders at half
  // the preview size; it refines when still.
  ui::UiState& ui = s.ui;
  s.editing_drag = ui.drag.active || ui.stroke.editing || (ImGui::IsAnyItemActive() && io.MouseDown[0]);
  const ui::RenderSize size = ui::preview_render_size(rect.w, rect.h, state.view.preview_scale, {s.camera_moving, s.editing_drag});
  const int rw = size.width, rh = size.height;
  ui::ViewProjection& vp = s.view;
  vp.camera = state.view.orbit.camera(rw, rh);
  vp.origin = Eigen::Vector2f(rect.x, rect.y);
  vp.scale = rect.w / float(rw);

  ImDrawList* bg = ImGui::GetBackgroundDrawList();
  if (s.frame_view->texture())
    bg->AddImage(ImTextureID(intptr_t(s.frame_view->texture())), ImVec2(rect.x, rect.y),
                 ImVec2(rect.x + rect.w, rect.y + rect.h));
  const ui::DepthAt depth_at = [&](const Eigen::Vector2f& w) {
    const Eigen::Vector2f px = (w - vp.origin) / vp.scale;  // continuous render coordinates
    return s.frame_view->depth_at(int(std::floor(px.x())), int(std::floor(px.y())));
  };
  viewport_overlay(s, rect.x, rect.y, depth_at, bg);
  const bool on_handle = ui::viewport_handles(state, ui.hidden_fields, ui.drag, ui.next_gesture, vp, depth_at, bg, actions);
  const bool in_view = rect.contains(io.MousePos);
  const bool painting = ui::paint_arrows(state, ui.arrow_tool, ui.arrows, !on_handle, ui.stroke, ui.next_gesture, vp, depth_at,
                                         in_view, bg, actions);
  // The freeze brush paints on the frame shown: the playing loop's, posed (playback order).
  const ui::ShownSceneFn shown = [&s]() -> ui::ShownScene {
    if (!s.playing || s.playing->cinemagraph->scene.size() != s.state.scene->size()) return {s.state.scene.get(), nullptr};
    pose_frame(*s.playing->cinemagraph, s.ui.frame, s.posed);
    return {&s.posed, &s.playing->cinemagraph->order.source};
  };
  const bool brushing =
      ui::freeze_brush(state, ui.brush, ui.brush_stroke, shown, vp, depth_at, in_view && !on_handle && !painting, bg, actions);

  // The camera takes the mouse no widget, handle or tool took.
  s.camera_moving = false;
  if (!io.WantCaptureMouse && !on_handle && !painting && !brushing && in_view) {
    ui::OrbitInput input;
    const bool pan = ImGui::IsMouseDown(ImGuiMouseButton_Middle) || (io.KeyShift && ImGui::IsMouseDown(ImGuiMouseButton_Left));
    if (pan) input.pan_dx = io.MouseDelta.x, input.pan_dy = io.MouseDelta.y, input.view_height = rect.h;
    else if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) input.drag_dx = io.MouseDelta.x, input.drag_dy = io.MouseDelta.y;
    input.wheel = io.MouseWheel;
    if (input.wheel != 0) {  // toward the surface under the cursor (off the splats: the ray at the target's depth)
      const Eigen::Vector2f mouse(io.MousePos.x, io.MousePos.y);
      input.zoom_point = ui::zoom_point_under(vp, mouse, depth_at(mouse), state.view.orbit.target);
    }
    s.camera_moving = ui::apply_orbit_input(state.view.orbit, input);
  }
  // Right drag looks around, W/A/S/D/Q/E fly while it is held (handles and arrows take only the left button).
  if (!io.WantCaptureMouse && in_view && !ui.drag.active && !ui.stroke.active && !ui.stroke.editing &&
      !ui.brush_stroke.active) {
    const float extent = state.has_document() ? state.scene->bounds().size().norm() : 1.f;
    s.camera_moving |= ui::apply_fly_input(state.view.orbit, ui::fly_input(io, extent));
  }
}

void end_finished_gesture(const EditorSession& s, Actions& actions) {
  if (!ImGui::IsAnyItemActive() && !s.ui.drag.active && !s.ui.stroke.active && !s.ui.stroke.editing &&
      s.state.open_gesture != 0)
    actions.push_back(ui::end_gesture());
}

}  // namespace cine::editor
