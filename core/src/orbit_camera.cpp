#include "cine/orbit_camera.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace cine {
namespace {
constexpr float kDeg = float(M_PI) / 180.f;
}

Eigen::Vector3f OrbitCamera::eye() const {
  const Eigen::Vector3f u = up.normalized();
  // The horizontal basis of three_quarter_view.
  const Eigen::Vector3f h1 = u.unitOrthogonal();
  const Eigen::Vector3f h2 = u.cross(h1);
  const float el = std::clamp(elevation_deg, -89.f, 89.f) * kDeg, az = azimuth_deg * kDeg;
  const Eigen::Vector3f dir =
      std::cos(el) * (std::cos(az) * h1 + std::sin(az) * h2) + std::sin(el) * u;
  return target + std::max(distance, 1e-6f) * dir.normalized();
}

Camera OrbitCamera::camera(int width, int height) const {
  return Camera::look_at(eye(), target, up.normalized(), fov_y_deg, width, height);
}

OrbitCamera OrbitCamera::framing(const Aabb& box, int width, int height, float fov_y_deg, const Eigen::Vector3f& up) {
  OrbitCamera o;
  o.target = box.center();
  o.up = up.normalized();
  o.fov_y_deg = fov_y_deg;
  // As three_quarter_view: the bounding sphere fills the smaller field of view.
  const float radius = std::max(1e-3f, 0.5f * box.size().norm());
  const float half_fov =
      0.5f * std::min(fov_y_deg, fov_y_deg * float(width) / float(std::max(1, height))) * kDeg;
  o.distance = 1.05f * radius / std::sin(half_fov);
  return o;
}

Camera turntable_camera(const OrbitCamera& start, int frame, int frames, int width, int height) {
  OrbitCamera o = start;
  // Whole turns computed in double from the integer frame index: frame k and k + frames coincide.
  o.azimuth_deg = float(double(start.azimuth_deg) + 360.0 * double(frame % std::max(1, frames)) / double(std::max(1, frames)));
  return o.camera(width, height);
}

}  // namespace cine
