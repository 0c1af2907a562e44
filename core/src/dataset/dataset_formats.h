#pragma once
// The loaders behind load_dataset (internal): each fills a Dataset from one format.
#include "cine/dataset/dataset.h"

namespace cine::dataset_formats {

// transforms_{train,val,test}.json (kind "nerf_synthetic") or transforms.json (kind "instant_ngp").
Result<Dataset> load_transforms(const std::filesystem::path& json_path, const std::string& kind,
                                const DatasetOptions& options);

// A COLMAP sparse model folder (cameras/images/points3D, .bin or .txt) with images under images_dir.
Result<Dataset> load_colmap(const std::filesystem::path& root, const std::filesystem::path& model_dir,
                            const std::filesystem::path& images_dir, const DatasetOptions& options);

// The mask of an image named `relative` under `images_dir` (COLMAP: masks/<relative>.png, else
// masks/<relative with .png for its extension>); empty when there is none.
std::filesystem::path find_mask(const std::filesystem::path& root, const std::filesystem::path& relative);

// How a capture's images are undistorted: nullopt for a pinhole lens; an error (to which the
// caller adds the file) when the lens does not invert at the image's borders.
Result<std::optional<Undistortion>> plan_undistortion(const DistortedCamera& lens);

// The pinhole camera a view renders with (the undistorted one when there is one), downscaled.
Camera view_camera(const DistortedCamera& lens, const std::optional<Undistortion>& undistortion,
                   const Eigen::Matrix3f& R, const Eigen::Vector3f& t, int downscale);

// The warning (skip) or error (no skip) for listed images that are missing; ok when none is.
Status report_missing(const std::string& file, const std::vector<std::string>& missing, size_t listed,
                      const DatasetOptions& options);

}  // namespace cine::dataset_formats
