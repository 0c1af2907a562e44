#include "cine/dataset/dataset.h"

#include "dataset/dataset_formats.h"

namespace cine {
namespace {

namespace fs = std::filesystem;

bool is_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

// A folder holding a COLMAP model (cameras.bin or cameras.txt).
bool is_colmap_model(const fs::path& dir) { return is_file(dir / "cameras.bin") || is_file(dir / "cameras.txt"); }

bool is_dir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

}  // namespace

Result<Dataset> load_dataset(const fs::path& path, const DatasetOptions& options) {
  const std::string where = path.string();
  if (options.downscale < 1) return fail(where, ": downscale factor must be an integer >= 1, got ", options.downscale);
  if (options.split != "train" && options.split != "val" && options.split != "test")
    return fail(where, ": split must be train, val or test, got '", options.split, "'");
  std::error_code ec;
  if (!fs::exists(path, ec)) return fail(where, ": dataset path does not exist");
  if (is_file(path)) {
    if (path.extension() != ".json") return fail(where, ": not a dataset: expected a folder or a transforms*.json file");
    const std::string name = path.filename().string();
    return dataset_formats::load_transforms(path, name == "transforms.json" ? "instant_ngp" : "nerf_synthetic", options);
  }
  const fs::path split_file = path / ("transforms_" + options.split + ".json");
  if (is_file(split_file)) return dataset_formats::load_transforms(split_file, "nerf_synthetic", options);
  if (is_file(path / "transforms.json")) return dataset_formats::load_transforms(path / "transforms.json", "instant_ngp", options);
  for (const fs::path& model : {path / "sparse" / "0", path / "sparse"})
    if (is_colmap_model(model)) return dataset_formats::load_colmap(path, model, path / "images", options);
  if (is_colmap_model(path)) {
    // The model folder itself: the dataset root is the folder above sparse/0 (or sparse/).
    fs::path abs = fs::absolute(path).lexically_normal();
    if (abs.filename().empty()) abs = abs.parent_path();  // "model/" -> "model"
    fs::path root = abs.parent_path();
    if (!is_dir(root / "images") && is_dir(root.parent_path() / "images")) root = root.parent_path();
    return dataset_formats::load_colmap(root, path, root / "images", options);
  }
  if (is_file(path / "transforms_train.json"))
    return fail(where, ": NeRF-synthetic dataset has no transforms_", options.split, ".json (split '", options.split, "')");
  return fail(where, ": no dataset found: expected transforms_", options.split,
              ".json, transforms.json, or a COLMAP model (sparse/0/cameras.bin)");
}

Result<Image> load_view_image(const Dataset& dataset, const DatasetView& view) {
  auto image = read_image(view.image_path);
  if (!image) return image.error();
  Image& im = *image;
  const std::string file = view.image_path.string();
  if (im.width / dataset.downscale != view.camera.width || im.height / dataset.downscale != view.camera.height)
    return fail(file, ": image is ", im.width, "x", im.height, " but the camera expects ",
                view.camera.width * dataset.downscale, "x", view.camera.height * dataset.downscale,
                dataset.downscale > 1 ? " (before downscaling)" : "");
  Image rgb(im.width, im.height, 3);
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      if (im.channels >= 3) {
        const float a = im.channels == 4 ? im.at(x, y, 3) : 1.f;
        for (int c = 0; c < 3; ++c) rgb.at(x, y, c) = im.at(x, y, c) * a + dataset.background[c] * (1.f - a);
      } else {  // grey (+ alpha)
        const float a = im.channels == 2 ? im.at(x, y, 1) : 1.f;
        for (int c = 0; c < 3; ++c) rgb.at(x, y, c) = im.at(x, y, 0) * a + dataset.background[c] * (1.f - a);
      }
    }
  return downscale(rgb, dataset.downscale);
}

}  // namespace cine
