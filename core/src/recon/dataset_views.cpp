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

Vec3f mean_colour(const std::vector<TrainView>& views) {
  double sum[3] = {0, 0, 0}, total = 0;  // in view and pixel order: the same bits at any thread count
  for (const auto& v : views) {
    const size_t n = size_t(v.image.width) * v.image.height;
    for (size_t i = 0; i < n; ++i) {
      const double w = v.weight.empty() ? 1.0 : v.weight.pixels[i];
      for (int c = 0; c < 3; ++c) sum[c] += w * v.image.pixels[i * v.image.channels + c];
      total += w;
    }
  }
  if (total <= 0) return Vec3f::Constant(0.5f);
  return Vec3f(float(sum[0] / total), float(sum[1] / total), float(sum[2] / total));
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
