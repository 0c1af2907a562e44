#pragma once
// World <-> window mapping of the viewport, for handles drawn over the splats and for dragging
// them: the render camera plus where its image sits in the window (origin, pixels per render
// pixel). Plain math, tested without a window.
#include <Eigen/Core>
#include <optional>

#include "cine/camera.h"

namespace cine::ui {

struct ViewProjection {
  Camera camera;                               // the render camera (its width x height)
  Eigen::Vector2f origin = Eigen::Vector2f::Zero();  // window position of the image's top-left corner
  float scale = 1.f;                           // window pixels per render pixel

  // Window position of a world point; nullopt behind the camera.
  std::optional<Eigen::Vector2f> to_window(const Eigen::Vector3f& world) const;
  // View depth (camera z) of a world point.
  float depth(const Eigen::Vector3f& world) const;
  // The world point at window position `w` and view depth `z` (the inverse of to_window).
  Eigen::Vector3f to_world(const Eigen::Vector2f& w, float z) const;
  // Window pixels that a world length `r` at `world` spans (for region circles).
  float window_length(const Eigen::Vector3f& world, float r) const;
};

}  // namespace cine::ui
