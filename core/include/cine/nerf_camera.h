#pragma once
// One camera from a NeRF-synthetic transforms_*.json (camera_angle_x + per-frame camera-to-world
// transform_matrix in OpenGL axes), for rendering a single view. The full dataset loader is
// dataset.h; this reads only what one view needs.
#include <filesystem>

#include "cine/camera.h"
#include "cine/result.h"

namespace cine {

// The camera of frames[frame]. Size: width x height if both > 0; else the size in the PNG header
// of the frame's image (file_path + ".png" if it has no extension) when that file exists; else
// 800 x 800. focal = 0.5 W / tan(0.5 camera_angle_x) for both axes (square pixels), principal
// point at the image centre. Errors name the file and the JSON path.
Result<Camera> nerf_camera(const std::filesystem::path& transforms, int frame, int width = 0, int height = 0);

}  // namespace cine
