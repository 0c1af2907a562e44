// A real trained scene (../shared/data/ply/train-1000.ply, SH degree 3) against a stored golden
// image. The golden was made once with this renderer, after the closed-form tests
// (raster_cpu_test.cpp) and the bit-exact comparison with the literal reference loop
// (raster_cpu_reference_test.cpp) passed, by
//   cinesplat-cli render ../shared/data/ply/train-1000.ply --size 256x256
//     --look-at 0,0,-8,0,0,3,0,-1,0 --fov 60 --out tests/data/golden/train1000_front.png
// (black background). It is an 8-bit PNG, so the render must agree within 1/255 everywhere.
#include <gtest/gtest.h>

#include <cmath>

#include "cine/io/ply.h"
#include "cine/render/raster_cpu.h"
#include "test_support.h"

namespace cine {
namespace {

TEST(RasterCpuGolden, TrainSceneMatchesGoldenImage) {
  CINE_REQUIRE_SHARED(ply, "ply/train-1000.ply");
  auto scene = read_splat_ply(ply);
  ASSERT_TRUE(scene.ok()) << scene.message();
  auto golden = read_image(test::source_path("tests/data/golden/train1000_front.png"));
  ASSERT_TRUE(golden.ok()) << golden.message();
  ASSERT_EQ(golden->width, 256);
  ASSERT_EQ(golden->height, 256);
  ASSERT_EQ(golden->channels, 3);
  const Camera cam = Camera::look_at({0, 0, -8}, {0, 0, 3}, {0, -1, 0}, 60.f, 256, 256);
  const RenderResult r = render_cpu(*scene, cam);
  const std::vector<uint8_t> ours = to_rgb8(r.color);
  int max_diff = 0;
  size_t lit = 0;
  for (size_t i = 0; i < ours.size(); ++i) {
    max_diff = std::max(max_diff, std::abs(int(ours[i]) - int(std::lround(golden->pixels[i] * 255.f))));
    lit += ours[i] > 20;
  }
  EXPECT_LE(max_diff, 1);
  EXPECT_GT(lit, 1000u);  // the view really shows the scene, not an empty frame
}

}  // namespace
}  // namespace cine
