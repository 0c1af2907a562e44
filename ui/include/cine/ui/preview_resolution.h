#pragma once
// The viewport's render size. The picture renders at the preview scale of the viewport (View
// menu), and at half that while it is in motion: the camera moved last frame, or the mouse holds
// a slider, a field handle or an arrow end, whose every step re-simulates and re-renders the loop.
// When the mouse lets go it refines to the full preview size.
namespace cine::ui {

struct RenderSize {
  int width = 16, height = 16;
};

// What keeps the picture in motion this frame.
struct PreviewMotion {
  bool camera_moved = false;  // the orbit or fly input changed the camera last frame
  bool editing_drag = false;  // a widget (slider, drag field) or a viewport handle / arrow end held by the mouse
};

// The render size for a viewport of `viewport_w` x `viewport_h` window pixels (at least 16 x 16).
RenderSize preview_render_size(float viewport_w, float viewport_h, float preview_scale, const PreviewMotion& motion);

}  // namespace cine::ui
