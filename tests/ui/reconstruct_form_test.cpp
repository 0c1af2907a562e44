#include "cine/ui/reconstruct_panel.h"

#include <gtest/gtest.h>

namespace {

TEST(ReconstructForm, OutputDefaultsToTheDatasetName) {
  cine::ui::ReconstructForm f;
  f.dataset = "../shared/data/nerf_synthetic/lego";
  EXPECT_EQ(cine::ui::output_path(f), "lego.ply");
  f.dataset = "../shared/data/nerf_synthetic/lego/";
  EXPECT_EQ(cine::ui::output_path(f), "lego.ply");
  f.dataset = "captures/ship/transforms_train.json";
  EXPECT_EQ(cine::ui::output_path(f), "ship.ply");
  f.output = "out/mine.ply";
  EXPECT_EQ(cine::ui::output_path(f), "out/mine.ply");
}

TEST(ReconstructForm, OptionsOrAnErrorNamingTheField) {
  cine::ui::ReconstructForm f;
  auto none = cine::ui::reconstruct_options(f);
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.message().find("Dataset"), std::string::npos);
  f.dataset = "lego";
  f.downscale = 0;
  auto bad = cine::ui::reconstruct_options(f);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("Downscale: expected 1..64, found 0"), std::string::npos) << bad.message();
  f.downscale = 4, f.iterations = 1234, f.holdout = 5;
  auto good = cine::ui::reconstruct_options(f);
  ASSERT_TRUE(good.ok()) << good.message();
  EXPECT_EQ(good->dataset_options.downscale, 4);
  EXPECT_EQ(good->config.iterations, 1234);
  EXPECT_EQ(good->holdout, 5);
  EXPECT_EQ(good->config.time_budget_seconds, 0);  // iterations, not a clock
  f.time_minutes = 2.5;
  auto timed = cine::ui::reconstruct_options(f);
  ASSERT_TRUE(timed.ok()) << timed.message();
  EXPECT_EQ(timed->config.time_budget_seconds, 150);
  f.time_minutes = -1;
  auto negative = cine::ui::reconstruct_options(f);
  ASSERT_FALSE(negative.ok());
  EXPECT_NE(negative.message().find("Time budget: expected 0"), std::string::npos) << negative.message();
}

TEST(ReconstructForm, MaskAndMissingImageChoicesAreTheCliOnes) {
  // As `reconstruct --masks ignore | background` and `--skip-missing` read (cmd_reconstruct.cpp).
  cine::ui::ReconstructForm f;
  f.dataset = "capture";
  auto plain = cine::ui::reconstruct_options(f);
  ASSERT_TRUE(plain.ok()) << plain.message();
  EXPECT_EQ(plain->dataset_options.masks, cine::MaskUse::ignore);
  EXPECT_FALSE(plain->dataset_options.skip_missing_images);
  f.masks_to_background = true;
  f.skip_missing = true;
  auto both = cine::ui::reconstruct_options(f);
  ASSERT_TRUE(both.ok()) << both.message();
  EXPECT_EQ(both->dataset_options.masks, cine::MaskUse::background);
  EXPECT_TRUE(both->dataset_options.skip_missing_images);
}

TEST(ReconstructForm, BackgroundChoiceIsTheCliOnes) {
  // As `reconstruct --background mean | r,g,b` and `--random-background` read (cmd_reconstruct.cpp).
  cine::ui::ReconstructForm f;
  f.dataset = "lego";
  auto dataset = cine::ui::reconstruct_options(f);
  ASSERT_TRUE(dataset.ok()) << dataset.message();
  EXPECT_FALSE(dataset->mean_background);
  EXPECT_EQ(dataset->dataset_options.background, cine::recon::ReconstructOptions{}.dataset_options.background);
  EXPECT_FALSE(dataset->config.random_background);
  f.background = cine::ui::TrainingBackground::mean;
  f.random_background = true;
  auto mean = cine::ui::reconstruct_options(f);
  ASSERT_TRUE(mean.ok()) << mean.message();
  EXPECT_TRUE(mean->mean_background);
  EXPECT_TRUE(mean->config.random_background);
  f.background = cine::ui::TrainingBackground::colour;
  f.colour = Eigen::Vector3f(0.2f, 0.4f, 0.6f);
  auto colour = cine::ui::reconstruct_options(f);
  ASSERT_TRUE(colour.ok()) << colour.message();
  EXPECT_FALSE(colour->mean_background);
  EXPECT_EQ(colour->dataset_options.background, Eigen::Vector3f(0.2f, 0.4f, 0.6f));
  f.colour.x() = 1.5f;
  auto bad = cine::ui::reconstruct_options(f);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("Background: expected a colour"), std::string::npos) << bad.message();
}

}  // namespace
