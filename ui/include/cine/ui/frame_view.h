#pragma once
// The viewport's picture: the posed splats rendered at preview resolution by the CPU rasterizer
// (on this machine's llvmpipe it is faster than GL: docs/editor.md) into a GL texture that the
// viewport draws scaled to its rectangle. Rendered loop frames are kept while the view stays the
// same (same loop, camera, size, background), so a loop renders once and then plays from memory.
// Needs a current GL context.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "cine/camera.h"
#include "cine/render/raster_cpu.h"
#include "cine/scene.h"

namespace cine::ui {

class FrameView {
 public:
  FrameView() = default;
  ~FrameView();
  FrameView(const FrameView&) = delete;
  FrameView& operator=(const FrameView&) = delete;

  // Renders `scene` through `camera` (whose size is the render size) and uploads it.
  void render(const SplatScene& scene, const Camera& camera, const Eigen::Vector3f& background);
  // Frames of one view: a different `view` key forgets the frames kept for the previous one.
  void use_view(uint64_t view, int frames);
  // Shows frame f if it was kept for the current view; false if it must be rendered.
  bool show_kept(int frame);
  // Keeps the last rendered picture as frame f of the current view.
  void keep(int frame);
  // View depth of the surface at render pixel (px, py) of the picture shown (where its opacity
  // reaches 1/2), or nullopt off the scene or outside the picture: what picking uses.
  std::optional<float> depth_at(int px, int py) const;
  unsigned texture() const { return texture_; }
  int width() const { return width_; }
  int height() const { return height_; }
  double last_render_ms() const { return last_ms_; }

 private:
  RenderWorkspace workspace_;
  std::vector<uint8_t> rgba_;
  std::vector<float> depth_;  // (H x W) normalised view depth, negative where the opacity is below 1/2
  void upload();
  uint64_t view_ = 0;
  std::vector<std::vector<uint8_t>> kept_;  // (frames) RGBA8 of width_ x height_, empty: not kept
  std::vector<std::vector<float>> kept_depth_;
  unsigned texture_ = 0;
  int width_ = 0, height_ = 0, tex_w_ = 0, tex_h_ = 0;
  double last_ms_ = 0;
};

}  // namespace cine::ui
