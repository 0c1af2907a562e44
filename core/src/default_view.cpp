#include "cine/default_view.h"

#include <algorithm>
#include <cmath>
#include <Eigen/Geometry>

namespace cine {

Aabb robust_bounds(const SplatScene& scene, float trim) {
  Aabb box;
  const size_t n = scene.size();
  if (n == 0) return box;
  std::vector<float> v(n);
  const size_t lo = std::min(n - 1, size_t(double(trim) * double(n)));
  const size_t hi = n - 1 - lo;
  for (int axis = 0; axis < 3; ++axis) {
    for (size_t i = 0; i < n; ++i) v[i] = scene.positions[3 * i + axis];
    std::nth_element(v.begin(), v.begin() + lo, v.end());
    box.min[axis] = v[lo];
    std::nth_element(v.begin(), v.begin() + hi, v.end());
    box.max[axis] = v[hi];
  }
  return box;
}

Camera three_quarter_view(const Aabb& box, int width, int height, float fov_y_deg, const Eigen::Vector3f& up_in) {
  const Eigen::Vector3f up = up_in.normalized();
  // Two horizontal axes perpendicular to up, then 45 degrees between them and 25 degrees up.
  const Eigen::Vector3f h1 = up.unitOrthogonal();
  const Eigen::Vector3f h2 = up.cross(h1);
  const float elevation = 25.f * float(M_PI) / 180.f;
  const Eigen::Vector3f dir =
      (std::cos(elevation) * (h1 + h2).normalized() + std::sin(elevation) * up).normalized();
  const float radius = std::max(1e-3f, 0.5f * box.size().norm());
  const float half_fov = 0.5f * std::min(fov_y_deg, fov_y_deg * float(width) / float(std::max(1, height))) * float(M_PI) / 180.f;
  const float distance = 1.05f * radius / std::sin(half_fov);
  const Eigen::Vector3f target = box.center();
  return Camera::look_at(target + distance * dir, target, up, fov_y_deg, width, height);
}

}  // namespace cine
