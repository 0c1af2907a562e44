// COLMAP sparse models as a Dataset: pinhole cameras directly, distorted ones (colmap_lens) as the
// pinhole cameras their images are undistorted into at load.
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

  struct Lens {
    DistortedCamera camera;
    std::optional<Undistortion> undistortion;
  };
  std::map<uint32_t, Lens> cameras;
  for (const ColmapCamera& c : model->cameras) {
    auto lens = colmap_lens(c);
    if (!lens) return fail(cameras_file, ": ", lens.message());
    if (c.width / options.downscale < 1 || c.height / options.downscale < 1)
      return fail(cameras_file, ": downscale factor ", options.downscale, " is larger than camera ", c.id, "'s ",
                  c.width, "x", c.height, " image");
    auto undistortion = plan_undistortion(*lens);
    if (!undistortion) return fail(cameras_file, ": camera ", c.id, " (", c.model, "): ", undistortion.message());
    cameras[c.id] = Lens{*lens, *undistortion};
  }

  Dataset d;
  d.kind = "colmap";
  d.root = std::filesystem::absolute(root).lexically_normal();
  d.background = options.background;
  d.downscale = options.downscale;
  d.masks = options.masks;
  d.alpha = options.alpha;
  std::vector<std::string> missing;
  for (const ColmapImage& im : model->images) {
    auto it = cameras.find(im.camera_id);
    if (it == cameras.end()) return fail(images_file, ": image ", im.id, " (", im.name, ") refers to unknown camera ", im.camera_id);
    const Lens& lens = it->second;
    const double qn = im.qvec.norm();
    if (!(qn > 1e-12)) return fail(images_file, ": image ", im.id, " (", im.name, ") has a zero rotation quaternion");
    DatasetView v;
    v.image_path = (std::filesystem::absolute(images_dir) / im.name).lexically_normal();
    v.name = v.image_path.stem().string();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(v.image_path, ec)) {
      missing.push_back(v.image_path.string());
      continue;
    }
    const Eigen::Vector4d q = im.qvec / qn;
    v.camera = view_camera(lens.camera, lens.undistortion, quat_to_matrix(q.cast<float>()), im.tvec.cast<float>(),
                           options.downscale);
    v.undistortion = lens.undistortion;
    v.mask_path = find_mask(d.root, im.name);
    d.views.push_back(std::move(v));
  }
  d.missing_images = missing.size();
  if (auto s = report_missing(images_file, missing, model->images.size(), options); !s) return s.error();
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
