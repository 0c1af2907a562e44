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

}  // namespace cine::dataset_formats
