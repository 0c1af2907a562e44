// COLMAP sparse models as a Dataset: PINHOLE / SIMPLE_PINHOLE cameras directly; distorted models are
// refused (the images would first need undistorting, which COLMAP's image_undistorter does).
#include <map>

#include "cine/dataset/colmap.h"
#include "cine/log.h"
#include "cine/scene.h"
#include "dataset/dataset_formats.h"

namespace cine::dataset_formats {

Result<Dataset> load_colmap(const std::filesystem::path& root, const std::filesystem::path& model_dir,
                            const std::filesystem::path& images_dir, const DatasetOptions& options) {
  auto model = read_colmap_model(model_dir);
  if (!model) return model.error();
  const std::string cameras_file = (model_dir / (model->format == "binary" ? "cameras.bin" : "cameras.txt")).string();
  const std::string images_file = (model_dir / (model->format == "binary" ? "images.bin" : "images.txt")).string();

  std::map<uint32_t, const ColmapCamera*> cameras;
  for (const ColmapCamera& c : model->cameras) {
    if (c.model != "PINHOLE" && c.model != "SIMPLE_PINHOLE")
      return fail(cameras_file, ": camera ", c.id, " uses the distorted model ", c.model,
                  "; only PINHOLE and SIMPLE_PINHOLE are supported: undistort the images first "
                  "(colmap image_undistorter) and load the undistorted model");
    if (c.width / options.downscale < 1 || c.height / options.downscale < 1)
      return fail(cameras_file, ": downscale factor ", options.downscale, " is larger than camera ", c.id, "'s ",
                  c.width, "x", c.height, " image");
    cameras[c.id] = &c;
  }

  Dataset d;
  d.kind = "colmap";
  d.root = std::filesystem::absolute(root).lexically_normal();
  d.background = options.background;
  d.downscale = options.downscale;
  std::string first_missing;
  for (const ColmapImage& im : model->images) {
    auto it = cameras.find(im.camera_id);
    if (it == cameras.end()) return fail(images_file, ": image ", im.id, " (", im.name, ") refers to unknown camera ", im.camera_id);
    const ColmapCamera& c = *it->second;
    const double qn = im.qvec.norm();
    if (!(qn > 1e-12)) return fail(images_file, ": image ", im.id, " (", im.name, ") has a zero rotation quaternion");
    DatasetView v;
    v.image_path = (std::filesystem::absolute(images_dir) / im.name).lexically_normal();
    v.name = v.image_path.stem().string();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(v.image_path, ec)) {
      if (d.missing_images++ == 0) first_missing = v.image_path.string();
      continue;
    }
    Camera cam;
    cam.width = c.width;
    cam.height = c.height;
    if (c.model == "PINHOLE") {
      cam.fx = float(c.params[0]);
      cam.fy = float(c.params[1]);
      cam.cx = float(c.params[2]);
      cam.cy = float(c.params[3]);
    } else {
      cam.fx = cam.fy = float(c.params[0]);
      cam.cx = float(c.params[1]);
      cam.cy = float(c.params[2]);
    }
    const Eigen::Vector4d q = im.qvec / qn;
    cam.R = quat_to_matrix(q.cast<float>());
    cam.t = im.tvec.cast<float>();
    v.camera = cam.downscaled(options.downscale);
    d.views.push_back(std::move(v));
  }
  if (d.missing_images > 0)
    log::warning(images_file + ": skipped " + std::to_string(d.missing_images) + " of " +
                 std::to_string(model->images.size()) + " images that are missing (first: " + first_missing + ")");
  if (d.views.empty())
    return fail(images_file, ": no usable images (", model->images.size(), " registered, ", d.missing_images,
                " missing under ", images_dir.string(), ")");
  d.points.reserve(3 * model->points.size());
  d.point_colors.reserve(3 * model->points.size());
  for (const ColmapPoint& p : model->points)
    for (int a = 0; a < 3; ++a) {
      d.points.push_back(float(p.xyz[a]));
      d.point_colors.push_back(float(p.rgb[size_t(a)]) / 255.f);
    }
  return d;
}

}  // namespace cine::dataset_formats
