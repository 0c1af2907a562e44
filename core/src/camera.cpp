#include "cine/camera.h"

#include <Eigen/Geometry>
#include <cmath>

namespace cine {

Eigen::Matrix4f Camera::world_to_camera() const {
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m.topLeftCorner<3, 3>() = R;
  m.topRightCorner<3, 1>() = t;
  return m;
}

Camera Camera::look_at(const Eigen::Vector3f& eye, const Eigen::Vector3f& target,
                       const Eigen::Vector3f& up, float fov_y_deg, int width, int height) {
  const Eigen::Vector3f forward = (target - eye).normalized();
  Eigen::Vector3f right = forward.cross(up);
  if (right.squaredNorm() < 1e-12f) right = forward.unitOrthogonal();  // up parallel to the view
  right.normalize();
  const Eigen::Vector3f down = forward.cross(right);
  Camera c;
  c.width = width;
  c.height = height;
  c.fy = 0.5f * float(height) / std::tan(0.5f * fov_y_deg * float(M_PI) / 180.f);
  c.fx = c.fy;
  c.cx = 0.5f * float(width);
  c.cy = 0.5f * float(height);
  c.R.row(0) = right;
  c.R.row(1) = down;
  c.R.row(2) = forward;
  c.t = -c.R * eye;
  return c;
}

Camera Camera::from_opengl_c2w(const Eigen::Matrix4f& c2w, float fx, float fy, float cx, float cy,
                               int width, int height) {
  // OpenGL camera axes -> OpenCV: flip y and z.
  Eigen::Matrix3f r_c2w = c2w.topLeftCorner<3, 3>();
  r_c2w.col(1) *= -1.f;
  r_c2w.col(2) *= -1.f;
  Camera c;
  c.width = width;
  c.height = height;
  c.fx = fx;
  c.fy = fy;
  c.cx = cx;
  c.cy = cy;
  c.R = r_c2w.transpose();
  c.t = -c.R * c2w.topRightCorner<3, 1>();
  return c;
}

Camera Camera::downscaled(int factor) const {
  Camera c = *this;
  if (factor <= 1) return c;
  c.width = width / factor;
  c.height = height / factor;
  const float sx = float(c.width) / float(width), sy = float(c.height) / float(height);
  c.fx *= sx;
  c.fy *= sy;
  c.cx *= sx;
  c.cy *= sy;
  return c;
}

Camera Camera::resized(int new_width, int new_height) const {
  Camera c = *this;
  const float sx = float(new_width) / float(width), sy = float(new_height) / float(height);
  c.width = new_width;
  c.height = new_height;
  c.fx *= sx;
  c.fy *= sy;
  c.cx *= sx;
  c.cy *= sy;
  return c;
}

}  // namespace cine
