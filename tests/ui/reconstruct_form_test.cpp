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

}  // namespace
