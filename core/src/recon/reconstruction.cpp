#include "cine/recon/reconstruction.h"

#include <algorithm>
#include <cstdio>

#include "cine/recon/dataset_views.h"

namespace cine::recon {

int default_max_iterations(size_t training_views) {
  constexpr size_t kPasses = 125;
  return int(std::min<size_t>(kPasses * training_views, 1u << 30));
}

size_t default_init_points(int image_width) { return image_width <= 200 ? 10000 : image_width <= 400 ? 20000 : 50000; }

Result<Reconstruction> prepare_reconstruction(const ReconstructOptions& o) {
  auto ds = load_dataset(o.dataset, o.dataset_options);
  if (!ds) return ds.error();
  const ViewSplit split = split_views(ds->views.size(), o.holdout);
  if (split.train.empty()) return fail(o.dataset.string(), ": no views left to train on");
  auto train = load_views(*ds, split.train);
  if (!train) return train.error();
  auto test = load_views(*ds, split.test);
  if (!test) return test.error();
  Reconstruction r;
  r.kind = ds->kind;
  r.train = std::move(*train);
  r.test = std::move(*test);
  TrainConfig config = o.config;
  config.background = o.mean_background ? mean_colour(r.train) : ds->background;
  if (is_timed(config) && config.max_iterations <= 0) config.max_iterations = default_max_iterations(r.train.size());
  const int width = r.train.front().camera.width;
  const size_t points = o.init_points > 0 ? o.init_points : default_init_points(width);
  r.from_sparse_points = !ds->points.empty();
  r.trainer = make_trainer(initial_scene(*ds, r.train, points, config.seed), r.train, config);
  char line[512];
  std::snprintf(line, sizeof line, "%s (%s): %zu training views, %zu held out, %dx%d; %zu initial Gaussians (%s), extent %.3f",
                o.dataset.string().c_str(), r.kind.c_str(), r.train.size(), r.test.size(), width,
                r.train.front().camera.height, r.trainer.params.size(), r.from_sparse_points ? "sparse points" : "random",
                r.trainer.extent);
  r.summary = line;
  if (o.mean_background) {  // the PLY does not keep it: scoring or rendering it elsewhere needs it
    std::snprintf(line, sizeof line, "; background %.4f,%.4f,%.4f (the photos' mean colour)", config.background.x(),
                  config.background.y(), config.background.z());
    r.summary += line;
  }
  // What loading did to the images (the editor shows this line while it trains).
  size_t undistorted = 0, masked = 0;
  for (const DatasetView& v : ds->views) undistorted += v.undistortion.has_value(), masked += !v.mask_path.empty();
  if (undistorted > 0) r.summary += "; " + std::to_string(undistorted) + " images undistorted into pinhole cameras";
  if (masked > 0) r.summary += std::string("; ") + std::to_string(masked) + " masked (" +
                               (ds->masks == MaskUse::ignore ? "no loss" : "trained to the background") + ")";
  if (ds->missing_images > 0) r.summary += "; " + std::to_string(ds->missing_images) + " missing images skipped";
  return r;
}

}  // namespace cine::recon
