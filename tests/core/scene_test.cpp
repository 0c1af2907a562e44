#include <gtest/gtest.h>

#include "cine/scene.h"

namespace cine {
namespace {

TEST(Scene, ResizeKeepsArraysConsistent) {
  SplatScene s;
  s.resize(5, 3);
  EXPECT_TRUE(s.consistent());
  EXPECT_EQ(s.sh.size(), 5u * 3 * 16);
  EXPECT_FLOAT_EQ(s.rotations[4 * 4], 1.f);  // new rotations are the identity
  s.positions.pop_back();
  EXPECT_FALSE(s.consistent());
}

TEST(Scene, CovarianceOfRotatedGaussian) {
  SplatScene s;
  s.resize(1, 0);
  s.log_scales = {std::log(2.f), std::log(1.f), std::log(0.5f)};
  const float h = std::sqrt(0.5f);
  s.rotations = {h, 0, 0, h};  // 90 degrees about z: local x -> world y
  const Mat3f c = covariance(s, 0);
  EXPECT_NEAR(c(0, 0), 1.f, 1e-6);
  EXPECT_NEAR(c(1, 1), 4.f, 1e-6);
  EXPECT_NEAR(c(2, 2), 0.25f, 1e-6);
  EXPECT_NEAR(c(0, 1), 0.f, 1e-6);
}

}  // namespace
}  // namespace cine
