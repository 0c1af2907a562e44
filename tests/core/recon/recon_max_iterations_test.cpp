// A timed reconstruction's default end in iterations: a fixed number of passes over the training
// photos (default_max_iterations), applied by prepare_reconstruction unless the run gives its own.
#include <gtest/gtest.h>

#include "cine/recon/reconstruction.h"
#include "test_support.h"

namespace r = cine::recon;

TEST(ReconMaxIterations, GrowsWithThePhotos) {
  EXPECT_GT(r::default_max_iterations(20), 20);
  EXPECT_EQ(r::default_max_iterations(40), 2 * r::default_max_iterations(20));
  EXPECT_EQ(r::default_max_iterations(0), 0);
}

TEST(ReconMaxIterations, TimedRunsOfACaptureEndAfterThePasses) {
  CINE_REQUIRE_SHARED(points, "colmap/house23/sparse/0/points3D.bin");
  r::ReconstructOptions o;
  o.dataset = points.parent_path().parent_path().parent_path();
  o.dataset_options.downscale = 10;
  auto untimed = r::prepare_reconstruction(o);
  ASSERT_TRUE(untimed.ok()) << untimed.message();
  EXPECT_EQ(untimed->trainer.config.max_iterations, 0) << "an iteration-count run is left alone";
  o.config.time_budget_seconds = 300;
  auto timed = r::prepare_reconstruction(o);
  ASSERT_TRUE(timed.ok()) << timed.message();
  ASSERT_EQ(timed->train.size(), 20u);  // 23 photos, every 8th held out
  EXPECT_EQ(timed->trainer.config.max_iterations, r::default_max_iterations(20));
  o.config.max_iterations = 123;  // reconstruct --time with --iterations
  auto given = r::prepare_reconstruction(o);
  ASSERT_TRUE(given.ok()) << given.message();
  EXPECT_EQ(given->trainer.config.max_iterations, 123);
}
