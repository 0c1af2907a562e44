#include "cine/ui/view_projection.h"

namespace cine::ui {

// Continuous image coordinates (pixel centres at +0.5): u = fx x/z + cx.
std::optional<Eigen::Vector2f> ViewProjection::to_window(const Eigen::Vector3f& world) const {
  const Eigen::Vector3f c = camera.to_camera(world);
  if (c.z() <= 1e-6f) return std::nullopt;
  const Eigen::Vector2f px(camera.fx * c.x() / c.z() + camera.cx, camera.fy * c.y() / c.z() + camera.cy);
  return origin + scale * px;
}

float ViewProjection::depth(const Eigen::Vector3f& world) const { return camera.to_camera(world).z(); }

Eigen::Vector3f ViewProjection::to_world(const Eigen::Vector2f& w, float z) const {
  const Eigen::Vector2f px = (w - origin) / scale;
  const Eigen::Vector3f c((px.x() - camera.cx) * z / camera.fx, (px.y() - camera.cy) * z / camera.fy, z);
  return camera.R.transpose() * (c - camera.t);
}

float ViewProjection::window_length(const Eigen::Vector3f& world, float r) const {
  const float z = depth(world);
  return z > 1e-6f ? scale * camera.fx * r / z : 0.f;
}

}  // namespace cine::ui
