#pragma once
// Posed multi-view image collections: NeRF-synthetic transforms_{train,val,test}.json,
// instant-ngp transforms.json, and COLMAP sparse models (binary or text).
#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "cine/camera.h"
#include "cine/image.h"
#include "cine/result.h"

namespace cine {

struct DatasetView {
  std::string name;                  // file stem of the image, for messages and reports
  Camera camera;                     // already downscaled
  std::filesystem::path image_path;  // absolute
};

struct Dataset {
  std::string kind;                  // "nerf_synthetic", "instant_ngp", "colmap"
  std::filesystem::path root;
  std::vector<DatasetView> views;    // in file order
  Eigen::Vector3f background = Eigen::Vector3f::Ones();  // RGBA images are composited on this
  int downscale = 1;
  // Sparse points for initialisation (COLMAP points3D), empty when the format has none.
  std::vector<float> points;         // (m x 3), world units
  std::vector<float> point_colors;   // (m x 3), [0,1]
};

struct DatasetOptions {
  std::string split = "train";       // NeRF-synthetic: train | val | test
  int downscale = 1;                 // integer factor >= 1
  Eigen::Vector3f background = Eigen::Vector3f::Ones();
};

// Detects the format from what is in `path` (a folder, or a transforms*.json file) and loads it.
Result<Dataset> load_dataset(const std::filesystem::path& path, const DatasetOptions& options = {});

// The view's image as RGB float, downscaled as the dataset says, alpha composited on the background.
Result<Image> load_view_image(const Dataset& dataset, const DatasetView& view);

}  // namespace cine
