#pragma once
// From a loaded Dataset to the training/evaluation views the trainer uses, with the hold-out split
// 3DGS uses for evaluation (every N-th view, counting from 0, is held out).
#include <vector>

#include "cine/dataset/dataset.h"
#include "cine/recon/trainer.h"
#include "cine/result.h"

namespace cine::recon {

struct ViewSplit {
  std::vector<size_t> train, test;  // indices into dataset.views
};
// holdout <= 0: everything trains, nothing is held out.
ViewSplit split_views(size_t count, int holdout);

// Loads the images of the given views (in parallel; order kept), composited on the dataset's background.
Result<std::vector<TrainView>> load_views(const Dataset& dataset, const std::vector<size_t>& indices);

// The initial scene for a dataset: its sparse points when it has them, else `random_points` uniform
// points in the 3DGS synthetic box [-1.3, 1.3]^3 (NeRF-synthetic) or in a cube around the cameras'
// common target otherwise.
SplatScene initial_scene(const Dataset& dataset, const std::vector<TrainView>& views, size_t random_points,
                         uint64_t seed);

}  // namespace cine::recon
