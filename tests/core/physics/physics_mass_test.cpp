#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "cine/physics/mass.h"

namespace {

TEST(PhysicsMass, Chi2QuantilesMatchTables) {
  EXPECT_NEAR(cine::chi2_3_quantile(0.95), 7.814727903, 1e-8);
  EXPECT_NEAR(cine::chi2_3_quantile(0.99), 11.344866730, 1e-8);
  EXPECT_NEAR(cine::chi2_3_quantile(0.6827), 3.5267, 5e-4);
  EXPECT_NEAR(cine::chi2_3_quantile(0.5), 2.365973884, 1e-8);
  EXPECT_NEAR(cine::chi2_3_quantile(0.001), 0.024297586, 1e-8);
  // Far tail, checked against the closed-form CDF.
  const double x = cine::chi2_3_quantile(1 - 1e-6);
  EXPECT_NEAR(1 - (std::erf(std::sqrt(x / 2)) - std::sqrt(2 * x / std::numbers::pi) * std::exp(-x / 2)), 1e-6, 1e-12);
}

TEST(PhysicsMass, QuantileInvertsCdf) {
  for (double p = 0.0005; p < 1.0; p += 0.0173) EXPECT_NEAR(cine::chi2_3_cdf(cine::chi2_3_quantile(p)), p, 1e-12) << p;
  // CDF of chi2(3) has a closed form: erf(sqrt(x/2)) - sqrt(2x/pi) e^(-x/2).
  for (double x = 0.01; x < 40; x *= 1.7)
    EXPECT_NEAR(cine::chi2_3_cdf(x), std::erf(std::sqrt(x / 2)) - std::sqrt(2 * x / std::numbers::pi) * std::exp(-x / 2), 1e-13);
}

TEST(PhysicsMass, MassIsDensityTimesHandComputedEllipsoidVolume) {
  cine::SplatScene s;
  s.resize(1, 0);
  s.log_scales = {std::log(0.1f), std::log(0.2f), std::log(0.3f)};
  s.rotations = {0.5f, 0.5f, 0.5f, 0.5f};  // rotation does not change the volume
  // 95%: semi-axes sqrt(7.814727903) * sigma; V = 4/3 pi abc.
  const double r = std::sqrt(7.814727903);
  const double volume = 4.0 / 3.0 * std::numbers::pi * (0.1 * r) * (0.2 * r) * (0.3 * r);
  const auto m = cine::gaussian_masses(s, {2.5, 0.95});
  ASSERT_EQ(m.size(), 1u);
  EXPECT_NEAR(m[0], 2.5 * volume, 1e-6 * volume);
  EXPECT_NEAR(cine::confidence_ellipsoid_volume(0.1, 0.2, 0.3, 0.95), volume, 1e-7 * volume);
}

TEST(PhysicsMass, BadParametersAreNamed) {
  EXPECT_NE(cine::check_mass_params({-1, 0.9}).message().find("density"), std::string::npos);
  EXPECT_NE(cine::check_mass_params({1, 1.0}).message().find("confidence"), std::string::npos);
}

}  // namespace
