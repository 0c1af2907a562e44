#include <gtest/gtest.h>

#include <cmath>

#include "cine/splat_stats.h"

namespace cine {
namespace {

TEST(SplatStats, ActivatedRanges) {
  SplatScene s;
  s.resize(2, 1);
  s.positions = {0, 0, 0, 2, -1, 4};
  s.log_scales = {0, std::log(2.f), std::log(0.5f), std::log(4.f), 0, 0};
  s.opacity_logits = {0.f, logit(0.8f)};
  s.sh[0 * 4] = 1.f;  // splat 0, red DC
  s.sh[(3 + 1) * 4] = -1.f;  // splat 1, green DC
  const SplatStats st = compute_stats(s);
  EXPECT_EQ(st.count, 2u);
  EXPECT_EQ(st.sh_degree, 1);
  EXPECT_EQ(st.bounds.max, Vec3f(2, 0, 4));
  EXPECT_EQ(st.bounds.min, Vec3f(0, -1, 0));
  EXPECT_NEAR(st.scale.min, 0.5, 1e-6);
  EXPECT_NEAR(st.scale.max, 4.0, 1e-6);
  EXPECT_NEAR(st.scale.mean, (1 + 2 + 0.5 + 4 + 1 + 1) / 6.0, 1e-6);
  EXPECT_NEAR(st.opacity.min, 0.5, 1e-6);
  EXPECT_NEAR(st.opacity.max, 0.8, 1e-6);
  const double c0 = 0.28209479177387814;
  EXPECT_NEAR(st.color_dc[0].max, 0.5 + c0, 1e-9);
  EXPECT_NEAR(st.color_dc[0].min, 0.5, 1e-9);
  EXPECT_NEAR(st.color_dc[1].min, 0.5 - c0, 1e-9);
  EXPECT_NEAR(st.color_dc[2].mean, 0.5, 1e-9);
}

TEST(SplatStats, EmptySceneIsAllZero) {
  const SplatStats st = compute_stats(SplatScene{});
  EXPECT_EQ(st.count, 0u);
  EXPECT_EQ(st.scale.max, 0.0);
}

}  // namespace
}  // namespace cine
