#include "cine/nerf_camera.h"

#include <stb_image.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace cine {

Result<Camera> nerf_camera(const std::filesystem::path& transforms, int frame, int width, int height) {
  const std::string file = transforms.string();
  std::ifstream in(transforms, std::ios::binary);
  if (!in) return fail(file, ": cannot open the transforms file");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    return fail(file, ": not valid JSON: ", e.what());
  }
  if (!j.is_object() || !j.contains("camera_angle_x") || !j["camera_angle_x"].is_number())
    return fail(file, ": camera_angle_x: expected a number (the horizontal field of view in radians)");
  const double angle_x = j["camera_angle_x"].get<double>();
  if (!(angle_x > 0.0 && angle_x < M_PI)) return fail(file, ": camera_angle_x: expected a value in (0, pi), found ", angle_x);
  if (!j.contains("frames") || !j["frames"].is_array()) return fail(file, ": frames: expected an array");
  const auto& frames = j["frames"];
  if (frame < 0 || size_t(frame) >= frames.size())
    return fail(file, ": frames[", frame, "]: no such frame (the file has ", frames.size(), ")");
  const std::string where = file + ": frames[" + std::to_string(frame) + "]";
  const auto& f = frames[size_t(frame)];
  if (!f.is_object() || !f.contains("transform_matrix")) return fail(where, ".transform_matrix: missing");
  const auto& m = f["transform_matrix"];
  Eigen::Matrix4f c2w;
  if (!m.is_array() || m.size() != 4) return fail(where, ".transform_matrix: expected 4 rows of 4 numbers");
  for (int r = 0; r < 4; ++r) {
    if (!m[r].is_array() || m[r].size() != 4) return fail(where, ".transform_matrix[", r, "]: expected 4 numbers");
    for (int c = 0; c < 4; ++c) {
      if (!m[r][c].is_number()) return fail(where, ".transform_matrix[", r, "][", c, "]: expected a number");
      c2w(r, c) = m[r][c].get<float>();
      if (!std::isfinite(c2w(r, c))) return fail(where, ".transform_matrix[", r, "][", c, "]: not finite");
    }
  }

  if (width <= 0 || height <= 0) {
    width = height = 800;
    if (f.contains("file_path") && f["file_path"].is_string()) {
      std::filesystem::path image = transforms.parent_path() / f["file_path"].get<std::string>();
      if (!image.has_extension()) image += ".png";
      int w = 0, h = 0, channels = 0;
      if (stbi_info(image.string().c_str(), &w, &h, &channels) && w > 0 && h > 0) {
        width = w;
        height = h;
      }
    }
  }
  const float focal = float(0.5 * double(width) / std::tan(0.5 * angle_x));
  return Camera::from_opengl_c2w(c2w, focal, focal, 0.5f * float(width), 0.5f * float(height), width, height);
}

}  // namespace cine
