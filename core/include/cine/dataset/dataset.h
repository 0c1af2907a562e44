#pragma once
// Posed multi-view image collections: NeRF-synthetic transforms_{train,val,test}.json,
// instant-ngp transforms.json, and COLMAP sparse models (binary or text).
#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cine/camera.h"
#include "cine/dataset/lens_distortion.h"
#include "cine/image.h"
#include "cine/result.h"

namespace cine {

// A capture whose lens is distorted: its camera at full resolution, and the pinhole camera of the
// same size its image is undistorted into at load (undistorted_intrinsics).
struct Undistortion {
  DistortedCamera source;
  Intrinsics pinhole;
};

// What a mask (or an image's alpha) does to the pixels it masks out: they take no loss, or they are
// trained to the background colour (as NeRF-synthetic's transparent pixels are).
enum class MaskUse { ignore, background };

struct DatasetView {
  std::string name;                  // file stem of the image, for messages and reports
  Camera camera;                     // a pinhole camera (undistorted when the capture is), already downscaled
  std::filesystem::path image_path;  // absolute
  std::filesystem::path mask_path;   // absolute; empty when the view has no mask (non-zero = keep)
  std::optional<Undistortion> undistortion;  // set when the image must be undistorted at load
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
  size_t missing_images = 0;         // views listed whose image file is absent (skipped, one warning)
  MaskUse masks = MaskUse::ignore;       // as DatasetOptions
  MaskUse alpha = MaskUse::background;
};

struct DatasetOptions {
  std::string split = "train";       // NeRF-synthetic: train | val | test
  int downscale = 1;                 // integer factor >= 1
  Eigen::Vector3f background = Eigen::Vector3f::Ones();
  // A listed image that is missing from the folder is an error listing them all, unless this is set:
  // then the views are skipped with a warning listing them.
  bool skip_missing_images = false;
  MaskUse masks = MaskUse::ignore;        // mask files (masks/ folder, or a frame's mask_path)
  MaskUse alpha = MaskUse::background;    // transparent pixels of RGBA images
};

// Detects the format from what is in `path` and loads it:
//   a transforms*.json file, or a folder holding transforms_<split>.json (NeRF-synthetic) or
//   transforms.json (instant-ngp); a COLMAP dataset folder (<root>/sparse/0, <root>/sparse or <root>
//   holding cameras/images/points3D .bin or .txt, images under <root>/images) or the model folder.
// Distorted cameras (lens_distortion.h) become the pinhole cameras their images are undistorted into.
// Masks: a frame's mask_path (nerfstudio), else <root>/masks/<image name>.png (COLMAP's
// convention, the name relative to the images folder) or <root>/masks/<image stem>.png.
// Cameras are OpenCV-axes world-to-camera (see camera.h), already downscaled by options.downscale.
Result<Dataset> load_dataset(const std::filesystem::path& path, const DatasetOptions& options = {});

// A view's pixels as training uses them.
struct ViewImage {
  Image image;   // RGB, composited on the background where alpha (or a mask, MaskUse::background) says
  Image weight;  // 1 channel: how much each pixel counts in the loss, in [0, 1]; empty = every pixel fully
};
// The view's image: read, composited, masked, undistorted (bilinear, pixels outside the photo get
// weight 0) and downscaled as the dataset says. Errors name the image (and the mask) file.
Result<ViewImage> load_view(const Dataset& dataset, const DatasetView& view);
// load_view's image alone.
Result<Image> load_view_image(const Dataset& dataset, const DatasetView& view);

// The camera of frames[frame] of a transforms file (NeRF-synthetic or instant-ngp), read as
// load_dataset reads it, for rendering one view: the frame's image need not exist. Size: width x
// height if both > 0; else the frame's w/h in the file; else the size in the header of its image
// (file_path, + ".png" without an image extension) when that file exists; else 800 x 800.
// camera_angle_x gives fx = 0.5 W / tan(0.5 camera_angle_x) at that size (fy = fx unless
// camera_angle_y), the principal point at the image centre; pixel intrinsics (fl_x, cx, ...) are
// scaled from the frame's own size. Errors name the file and the JSON path.
Result<Camera> transforms_frame_camera(const std::filesystem::path& json_path, int frame, int width = 0, int height = 0);

}  // namespace cine
