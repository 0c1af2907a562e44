// mean_colour: the fixed training background of `--background mean` (the photos' mean colour, masked
// pixels left out).
#include <gtest/gtest.h>

#include "cine/recon/dataset_views.h"
#include "cine/recon/reconstruction.h"
#include "test_support.h"

namespace r = cine::recon;

namespace {
r::TrainView flat_view(int w, int h, const cine::Vec3f& colour) {
  r::TrainView v;
  v.image = cine::Image(w, h, 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) v.image.at(x, y, c) = colour[c];
  return v;
}
}  // namespace

TEST(ReconMeanColour, AveragesEveryPixelOfEveryView) {
  // 4 pixels of red-ish and 12 of blue-ish: the mean counts pixels, not views.
  const std::vector<r::TrainView> views{flat_view(2, 2, {1.f, 0.2f, 0.f}), flat_view(4, 3, {0.f, 0.6f, 1.f})};
  const cine::Vec3f m = r::mean_colour(views);
  EXPECT_NEAR(m.x(), 4.f / 16.f, 1e-6f);
  EXPECT_NEAR(m.y(), (4 * 0.2f + 12 * 0.6f) / 16.f, 1e-6f);
  EXPECT_NEAR(m.z(), 12.f / 16.f, 1e-6f);
}

TEST(ReconMeanColour, MaskedPixelsDoNotCount) {
  r::TrainView v = flat_view(2, 1, {0.f, 0.f, 0.f});
  for (int c = 0; c < 3; ++c) v.image.at(1, 0, c) = 0.8f;  // the kept pixel
  v.weight = cine::Image(2, 1, 1, 1.f);
  v.weight.at(0, 0, 0) = 0.f;  // the black pixel is masked out
  const cine::Vec3f m = r::mean_colour({v});
  EXPECT_NEAR(m.x(), 0.8f, 1e-6f);
  EXPECT_NEAR(m.z(), 0.8f, 1e-6f);
}

TEST(ReconMeanColour, NoPixelsGiveMidGrey) {
  EXPECT_EQ(r::mean_colour({}), cine::Vec3f::Constant(0.5f));
  r::TrainView masked = flat_view(1, 1, {1.f, 1.f, 1.f});
  masked.weight = cine::Image(1, 1, 1, 0.f);
  EXPECT_EQ(r::mean_colour({masked}), cine::Vec3f::Constant(0.5f));
}

TEST(ReconMeanColour, ReconstructionTrainsOnThePhotosMean) {
  CINE_REQUIRE_SHARED(points, "colmap/house23/sparse/0/points3D.bin");
  r::ReconstructOptions o;
  o.dataset = points.parent_path().parent_path().parent_path();
  o.dataset_options.downscale = 10;
  o.mean_background = true;
  auto rec = r::prepare_reconstruction(o);
  ASSERT_TRUE(rec.ok()) << rec.message();
  const cine::Vec3f mean = r::mean_colour(rec->train);
  EXPECT_EQ(rec->trainer.config.background, mean);
  EXPECT_GT((mean - cine::Vec3f::Ones()).norm(), 0.3f) << "house23's photos are not white on average";
  EXPECT_NE(rec->summary.find("the photos' mean colour"), std::string::npos) << rec->summary;
  o.mean_background = false;
  auto plain = r::prepare_reconstruction(o);
  ASSERT_TRUE(plain.ok()) << plain.message();
  EXPECT_EQ(plain->trainer.config.background, cine::Vec3f::Ones());
}
