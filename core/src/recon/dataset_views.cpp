#include "cine/recon/dataset_views.h"

#include <optional>

#include "cine/parallel.h"
#include "cine/recon/initialize.h"

namespace cine::recon {

ViewSplit split_views(size_t count, int holdout) {
  ViewSplit s;
  for (size_t i = 0; i < count; ++i) (holdout > 0 && i % size_t(holdout) == 0 ? s.test : s.train).push_back(i);
  return s;
}

Result<std::vector<TrainView>> load_views(const Dataset& dataset, const std::vector<size_t>& indices) {
  std::vector<TrainView> views(indices.size());
  std::vector<std::optional<Error>> errors(indices.size());
  parallel_for(indices.size(), 1, [&](size_t b, size_t e) {
    for (size_t k = b; k < e; ++k) {
      const DatasetView& v = dataset.views[indices[k]];
      auto img = load_view(dataset, v);
      if (!img) { errors[k] = img.error(); continue; }
      if (img->image.width != v.camera.width || img->image.height != v.camera.height) {
        errors[k] = fail(v.image_path.string(), ": image is ", img->image.width, "x", img->image.height,
                         ", camera expects ", v.camera.width, "x", v.camera.height);
        continue;
      }
      views[k] = TrainView{v.name, v.camera, std::move(img->image), std::move(img->weight)};
    }
  });
  for (auto& e : errors)
    if (e) return *e;
  return views;
}

SplatScene initial_scene(const Dataset& dataset, const std::vector<TrainView>& views, size_t random_points,
                         uint64_t seed) {
  if (!dataset.points.empty()) return scene_from_points(dataset.points, dataset.point_colors, 0);
  Aabb box;
  if (dataset.kind == "nerf_synthetic" || views.empty()) {
    box.min = Vec3f::Constant(-1.3f), box.max = Vec3f::Constant(1.3f);
  } else {
    // Cameras of object captures look at a common centre: the mean of the points 'extent' ahead.
    Vec3f centre = Vec3f::Zero();
    const float reach = camera_extent(views);
    for (const auto& v : views) centre += v.camera.center() + reach * v.camera.R.row(2).transpose();
    centre /= float(views.size());
    box.min = centre - Vec3f::Constant(0.5f * reach), box.max = centre + Vec3f::Constant(0.5f * reach);
  }
  return random_scene_in_box(box, random_points, 0, seed);
}

}  // namespace cine::recon
