#pragma once
// COLMAP sparse reconstructions, binary (cameras.bin, images.bin, points3D.bin) or text (.txt).
// COLMAP stores world-to-camera poses in OpenCV axes: x_cam = R(q) x_world + t, q = (qw, qx, qy, qz).
// Pixel coordinates are continuous with the image centre at (W/2, H/2) (the upper-left pixel's
// centre is (0.5, 0.5)), the same convention Camera's cx, cy use.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "cine/dataset/lens_distortion.h"
#include "cine/result.h"

namespace cine {

struct ColmapCamera {
  uint32_t id = 0;
  std::string model;           // "PINHOLE", "SIMPLE_PINHOLE", "OPENCV", ...
  int width = 0, height = 0;   // pixels
  std::vector<double> params;  // as COLMAP orders them for the model (PINHOLE: fx fy cx cy)
};

struct ColmapImage {
  uint32_t id = 0;
  Eigen::Vector4d qvec = {1, 0, 0, 0};  // world -> camera rotation, w x y z
  Eigen::Vector3d tvec = Eigen::Vector3d::Zero();  // world -> camera translation
  uint32_t camera_id = 0;
  std::string name;                      // image file name relative to the images folder
  std::vector<Eigen::Vector2d> points2d;  // observations, pixels
  std::vector<int64_t> point3d_ids;       // per observation, -1 if not triangulated
};

struct ColmapPoint {
  uint64_t id = 0;
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();  // world units
  std::array<uint8_t, 3> rgb = {0, 0, 0};
  double error = 0;                                // mean reprojection error, pixels
  std::vector<std::pair<uint32_t, uint32_t>> track;  // (image id, index into its points2d)
};

struct ColmapModel {
  std::vector<ColmapCamera> cameras;  // in file order
  std::vector<ColmapImage> images;
  std::vector<ColmapPoint> points;
  std::string format;                 // "binary" or "text"
};

// Reads the model in `dir` (the .bin files if cameras.bin exists, else the .txt files). Every
// count is checked against the file size before anything is allocated; errors name the file and
// the byte offset (binary) or line (text).
Result<ColmapModel> read_colmap_model(const std::filesystem::path& dir);

// A camera's intrinsics and lens as its model defines them (COLMAP src/colmap/sensor/models.h):
// SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL, RADIAL, OPENCV, FULL_OPENCV (radial-tangential, see
// lens_distortion.h), OPENCV_FISHEYE, SIMPLE_RADIAL_FISHEYE, RADIAL_FISHEYE (fisheye). The other
// models (FOV, THIN_PRISM_FISHEYE, RAD_TAN_THIN_PRISM_FISHEYE) are an error that names the model
// and what is supported; the caller adds the file.
Result<DistortedCamera> colmap_lens(const ColmapCamera& camera);

}  // namespace cine
