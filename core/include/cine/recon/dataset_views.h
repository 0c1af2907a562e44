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

// The mean colour of the views' pixels, each weighted by its view's weight (masked pixels do not
// count). As the fixed training background of an opaque capture (reconstruct --background mean) it is
// what a render shows where no splat covers a view: the constant guess nearest, in L2, to the scenery
// a held-out view sees and the photos barely cover. (0.5, 0.5, 0.5) for no pixels.
Vec3f mean_colour(const std::vector<TrainView>& views);

// The initial scene for a dataset: its sparse points when it has them, else `random_points` uniform
// points in the 3DGS synthetic box [-1.3, 1.3]^3 (NeRF-synthetic) or in a cube around the cameras'
// common target otherwise.
SplatScene initial_scene(const Dataset& dataset, const std::vector<TrainView>& views, size_t random_points,
                         uint64_t seed);

}  // namespace cine::recon
