#include "cine/ui/preview_resolution.h"

#include <algorithm>

namespace cine::ui {

RenderSize preview_render_size(float viewport_w, float viewport_h, float preview_scale, const PreviewMotion& motion) {
  const float scale = motion.camera_moved || motion.editing_drag ? 0.5f * preview_scale : preview_scale;
  return {std::max(16, int(viewport_w * scale)), std::max(16, int(viewport_h * scale))};
}

}  // namespace cine::ui
