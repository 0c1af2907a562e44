#pragma once
// A pinhole camera. Internally OpenCV axes (x right, y down, z forward, as COLMAP uses);
// constructors convert from other conventions.
// Pixel convention: the intrinsics are in continuous image coordinates where pixel (px, py)
// covers [px, px+1) x [py, py+1), so its centre is (px + 0.5, py + 0.5) and cx = W/2, cy = H/2 is
// the image centre (COLMAP / OpenCV). The renderers sample pixel (px, py) at the point (px, py) of
// "pixel-index" coordinates, as the 3DGS reference does (pixf), so they project a camera point to
//   u = fx x/z + cx - 0.5,  v = fy y/z + cy - 0.5   (pixel-index coordinates)
// which for cx = W/2 is the reference's ndc2Pix: ((ndc + 1) W - 1) / 2. See raster_cpu.h.
#include <Eigen/Core>

namespace cine {

struct Camera {
  int width = 0, height = 0;             // pixels
  float fx = 0, fy = 0, cx = 0, cy = 0;  // pixels; principal point in pixel coordinates
  Eigen::Matrix3f R = Eigen::Matrix3f::Identity();  // world -> camera rotation
  Eigen::Vector3f t = Eigen::Vector3f::Zero();      // world -> camera translation: x_c = R x_w + t

  Eigen::Vector3f center() const { return -R.transpose() * t; }  // camera position, world units
  Eigen::Vector3f to_camera(const Eigen::Vector3f& x_world) const { return R * x_world + t; }
  Eigen::Matrix4f world_to_camera() const;

  // Looking from eye at target; fov_y_deg is the vertical field of view; principal point = centre.
  static Camera look_at(const Eigen::Vector3f& eye, const Eigen::Vector3f& target,
                        const Eigen::Vector3f& up, float fov_y_deg, int width, int height);
  // From a camera-to-world matrix in OpenGL axes (x right, y up, looking down -z), as NeRF and
  // instant-ngp transforms.json store it.
  static Camera from_opengl_c2w(const Eigen::Matrix4f& c2w, float fx, float fy, float cx, float cy,
                                int width, int height);
  // The same camera with the image downscaled by an integer factor (intrinsics scaled with it).
  Camera downscaled(int factor) const;
  // The same camera rendering at another size, keeping the field of view.
  Camera resized(int new_width, int new_height) const;
};

}  // namespace cine
