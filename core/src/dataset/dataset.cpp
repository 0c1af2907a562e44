#include "cine/dataset/dataset.h"

#include "cine/log.h"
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

namespace {

// 1 where a mask keeps the pixel (its grey level, or the mean of its colours, at least one half).
Image binary_mask(const Image& m) {
  Image out(m.width, m.height, 1);
  const int colours = m.channels >= 3 ? 3 : 1;
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x) {
      float v = 0.f;
      for (int c = 0; c < colours; ++c) v += m.at(x, y, c);
      out.at(x, y, 0) = v / float(colours) >= 0.5f ? 1.f : 0.f;
    }
  return out;
}

}  // namespace

Result<ViewImage> load_view(const Dataset& dataset, const DatasetView& view) {
  auto image = read_image(view.image_path);
  if (!image) return image.error();
  Image& im = *image;
  const std::string file = view.image_path.string();
  if (view.undistortion) {
    const Intrinsics& src = view.undistortion->source.intrinsics;
    if (im.width != src.width || im.height != src.height)
      return fail(file, ": image is ", im.width, "x", im.height, " but its (distorted) camera is ", src.width, "x", src.height);
  } else if (im.width / dataset.downscale != view.camera.width || im.height / dataset.downscale != view.camera.height) {
    return fail(file, ": image is ", im.width, "x", im.height, " but the camera expects ",
                view.camera.width * dataset.downscale, "x", view.camera.height * dataset.downscale,
                dataset.downscale > 1 ? " (before downscaling)" : "");
  }
  Image mask;
  if (!view.mask_path.empty()) {
    auto m = read_image(view.mask_path);
    if (!m) return m.error();
    if (m->width != im.width || m->height != im.height)
      return fail(view.mask_path.string(), ": mask is ", m->width, "x", m->height, " but its image ", file, " is ",
                  im.width, "x", im.height);
    mask = binary_mask(*m);
  }
  const bool has_alpha = im.channels == 2 || im.channels == 4;
  const bool alpha_weights = has_alpha && dataset.alpha == MaskUse::ignore;
  const bool mask_weights = !mask.empty() && dataset.masks == MaskUse::ignore;
  ViewImage out;
  out.image = Image(im.width, im.height, 3);
  if (alpha_weights || mask_weights || view.undistortion) out.weight = Image(im.width, im.height, 1, 1.f);
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const float a = has_alpha ? im.at(x, y, im.channels - 1) : 1.f;
      const float m = mask.empty() ? 1.f : mask.at(x, y, 0);
      // Composited on the background by alpha, and by the mask when masked pixels train to it.
      const float keep = a * (mask_weights ? 1.f : m);
      for (int c = 0; c < 3; ++c) {
        const float colour = im.at(x, y, im.channels >= 3 ? c : 0);
        out.image.at(x, y, c) = colour * keep + dataset.background[c] * (1.f - keep);
      }
      if (!out.weight.empty()) out.weight.at(x, y, 0) = (alpha_weights ? a : 1.f) * (mask_weights ? m : 1.f);
    }
  if (view.undistortion) {
    // Colour and weight resampled together (one pass through the lens model), as RGBW.
    const Undistortion& u = *view.undistortion;
    Image rgbw(im.width, im.height, 4);
    for (size_t p = 0; p < size_t(im.width) * im.height; ++p) {
      for (int c = 0; c < 3; ++c) rgbw.pixels[4 * p + size_t(c)] = out.image.pixels[3 * p + size_t(c)];
      rgbw.pixels[4 * p + 3] = out.weight.pixels[p];
    }
    Image valid;
    rgbw = undistort_image(rgbw, u.source, u.pinhole, &valid);
    out.image = Image(rgbw.width, rgbw.height, 3);
    out.weight = Image(rgbw.width, rgbw.height, 1);
    for (size_t p = 0; p < size_t(rgbw.width) * rgbw.height; ++p) {
      for (int c = 0; c < 3; ++c) out.image.pixels[3 * p + size_t(c)] = rgbw.pixels[4 * p + size_t(c)];
      out.weight.pixels[p] = rgbw.pixels[4 * p + 3] * valid.pixels[p];
    }
  }
  out.image = downscale(out.image, dataset.downscale);
  if (!out.weight.empty()) out.weight = downscale(out.weight, dataset.downscale);
  return out;
}

Result<Image> load_view_image(const Dataset& dataset, const DatasetView& view) {
  auto v = load_view(dataset, view);
  if (!v) return v.error();
  return std::move(v->image);
}

namespace dataset_formats {

std::filesystem::path find_mask(const fs::path& root, const fs::path& relative) {
  const fs::path dir = root / "masks";
  if (!is_dir(dir)) return {};
  fs::path colmap_style = dir / relative;
  colmap_style += ".png";
  fs::path same_stem = dir / relative;
  same_stem.replace_extension(".png");
  for (const fs::path& p : {colmap_style, same_stem})
    if (is_file(p)) return fs::absolute(p).lexically_normal();
  return {};
}

Result<std::optional<Undistortion>> plan_undistortion(const DistortedCamera& lens) {
  if (lens.lens.is_identity()) return std::optional<Undistortion>();
  auto pinhole = undistorted_intrinsics(lens);
  if (!pinhole)
    return fail("the lens distortion does not invert at the borders of the ", lens.intrinsics.width, "x",
                lens.intrinsics.height, " image (implausible distortion parameters for this image size?)");
  return std::optional<Undistortion>(Undistortion{lens, *pinhole});
}

Camera view_camera(const DistortedCamera& lens, const std::optional<Undistortion>& undistortion,
                   const Eigen::Matrix3f& R, const Eigen::Vector3f& t, int factor) {
  const Intrinsics& in = undistortion ? undistortion->pinhole : lens.intrinsics;
  Camera cam;
  cam.width = in.width, cam.height = in.height;
  cam.fx = float(in.fx), cam.fy = float(in.fy), cam.cx = float(in.cx), cam.cy = float(in.cy);
  cam.R = R, cam.t = t;
  return cam.downscaled(factor);
}

Status report_missing(const std::string& file, const std::vector<std::string>& missing, size_t listed,
                      const DatasetOptions& options) {
  if (missing.empty()) return ok_status();
  std::string names;
  for (size_t i = 0; i < missing.size() && i < 20; ++i) names += (i ? ", " : "") + missing[i];
  if (missing.size() > 20) names += ", and " + std::to_string(missing.size() - 20) + " more";
  const std::string counted = std::to_string(missing.size()) + " of " + std::to_string(listed) + " listed images are missing";
  if (options.skip_missing_images) {
    log::warning(file + ": skipped " + counted + ": " + names);
    return ok_status();
  }
  return fail(file, ": ", counted, ": ", names, " (to train without them: reconstruct --skip-missing, or the editor's \"Skip missing images\")");
}

}  // namespace dataset_formats

}  // namespace cine
