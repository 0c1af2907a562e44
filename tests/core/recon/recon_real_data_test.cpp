// Smoke tests on the real captures (skipped when ../shared/data is absent): a few views of lego at
// 50x50 and of house23 (COLMAP points as the initial scene) train and get better on held-out views.
#include <gtest/gtest.h>

#include "cine/dataset/dataset.h"
#include "cine/recon/dataset_views.h"
#include "cine/recon/evaluate.h"
#include "cine/recon/trainer.h"
#include "test_support.h"

namespace {

namespace r = cine::recon;

// Trains on `train_count` views for `iterations`; returns held-out PSNR before and after.
std::pair<double, double> fit(const cine::Dataset& ds, size_t train_count, size_t test_count, int iterations,
                              size_t random_points) {
  const r::ViewSplit split = r::split_views(ds.views.size(), 8);
  std::vector<size_t> tr(split.train.begin(), split.train.begin() + std::min(train_count, split.train.size()));
  std::vector<size_t> te(split.test.begin(), split.test.begin() + std::min(test_count, split.test.size()));
  auto train = r::load_views(ds, tr);
  auto test = r::load_views(ds, te);
  EXPECT_TRUE(train.ok() && test.ok());
  if (!train || !test) return {0, 0};
  r::TrainConfig c;
  c.iterations = iterations;
  c.background = ds.background;
  c.sh_degree = 1;
  r::Trainer t = r::make_trainer(r::initial_scene(ds, *train, random_points, 1), *train, c);
  const double before = r::evaluate(t.params, *test, c.background, 0, false).mean_psnr;
  r::TrainLoopOptions o;
  o.progress_every = 0;
  EXPECT_TRUE(r::train(t, *train, o).ok());
  return {before, r::evaluate(r::exported_scene(t), *test, c.background, -1, false).mean_psnr};
}

TEST(ReconRealData, LegoTinyImprovesOnHeldOutViews) {
  CINE_REQUIRE_SHARED(lego, "nerf_synthetic/lego");
  cine::DatasetOptions o;
  o.downscale = 16;  // 50x50
  auto ds = cine::load_dataset(lego, o);
  ASSERT_TRUE(ds.ok()) << ds.message();
  EXPECT_EQ(ds->views.front().camera.width, 50);
  const auto [before, after] = fit(*ds, 12, 2, 150, 3000);
  EXPECT_GT(after, before + 3.0) << "before " << before << " dB, after " << after << " dB";
}

TEST(ReconRealData, House23FromColmapPoints) {
  CINE_REQUIRE_SHARED(points, "colmap/house23/sparse/0/points3D.bin");
  cine::DatasetOptions o;
  o.downscale = 10;
  auto ds = cine::load_dataset(points.parent_path().parent_path().parent_path(), o);
  if (!ds && ds.message().find("no dataset found") != std::string::npos)
    GTEST_SKIP() << "this build's load_dataset has no COLMAP reader yet: " << ds.message();
  ASSERT_TRUE(ds.ok()) << ds.message();
  ASSERT_FALSE(ds->points.empty());
  const auto [before, after] = fit(*ds, 6, 1, 60, 0);
  EXPECT_GT(after, before + 1.0) << "before " << before << " dB, after " << after << " dB";
}

}  // namespace
