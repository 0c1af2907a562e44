#pragma once
// From a dataset on disk to a trainer ready to run: the dataset loaded, its views split into training
// and held-out sets (every N-th held out) with their images, and the initial scene (the dataset's
// sparse points, else random points). Shared by `cinesplat-cli reconstruct` and the editor's
// Open-dataset action.
#include <filesystem>
#include <string>
#include <vector>

#include "cine/dataset/dataset.h"
#include "cine/recon/trainer.h"
#include "cine/result.h"

namespace cine::recon {

struct ReconstructOptions {
  std::filesystem::path dataset;
  DatasetOptions dataset_options;  // downscale, background (the dataset's own when not set)
  int holdout = 8;                 // every N-th view held out for evaluation; 0 = none
  TrainConfig config;              // its background is set to the dataset's
  // Train on the training photos' mean colour (mean_colour) instead: --background mean, for opaque
  // captures whose held-out views see scenery the photos barely cover (house23: +1.4 dB).
  bool mean_background = false;
  size_t init_points = 0;          // random initial points; 0 = by image width (below)
};

// Random initial points when a dataset has no sparse points: 10k up to 200 px wide, 20k up to
// 400 px, else 50k (enough to cover lego's box at each size without drowning the first iterations).
size_t default_init_points(int image_width);

// A timed run's default end in iterations (TrainConfig::max_iterations, when not given): a fixed
// number of passes over the training photos. 3DGS's 30k iterations are 100–300 passes over its
// benchmark captures' 100–300 photos; a machine fast enough to go much further on a small capture
// only fits its few photos ever more closely (house23, docs/reconstruction.md). 0 = no end but the clock.
int default_max_iterations(size_t training_views);

struct Reconstruction {
  std::string kind;                  // the dataset's format
  std::vector<TrainView> train, test;
  Trainer trainer;
  bool from_sparse_points = false;
  std::string summary;               // one line: dataset, views, size, initial Gaussians
};

Result<Reconstruction> prepare_reconstruction(const ReconstructOptions& options);

}  // namespace cine::recon
