// SH evaluation against values worked out by hand for dir = (1, 2, 2) / 3 from the closed forms
// of the real SH basis (constants typed in again here, so a wrong constant in sh.h fails).
#include <gtest/gtest.h>

#include <cmath>

#include "cine/sh.h"

namespace cine {
namespace {

constexpr double C0 = 0.28209479177387814, C1 = 0.4886025119029199;
constexpr double C2_0 = 1.0925484305920792, C2_2 = 0.31539156525252005, C2_4 = 0.5462742152960396;
constexpr double C3_0 = 0.5900435899266435, C3_1 = 2.890611442640554, C3_2 = 0.4570457994644658;
constexpr double C3_3 = 0.3731763325901154, C3_5 = 1.445305721320277;

// x = 1/3, y = 2/3, z = 2/3: xx = 1/9, yy = zz = 4/9, xy = xz = 2/9, yz = 4/9.
const double kExpected[16] = {
    C0,
    -C1 * 2 / 3, C1 * 2 / 3, -C1 / 3,                  // -C1 y, C1 z, -C1 x
    C2_0 * 2 / 9, -C2_0 * 4 / 9,                       // C2[0] xy, C2[1] yz
    C2_2 * (8.0 / 9 - 1.0 / 9 - 4.0 / 9),              // C2[2] (2zz - xx - yy) = C2[2] / 3
    -C2_0 * 2 / 9, C2_4 * (1.0 / 9 - 4.0 / 9),         // C2[3] xz, C2[4] (xx - yy)
    -C3_0 * (2.0 / 3) * (3.0 / 9 - 4.0 / 9),           // C3[0] y (3xx - yy)  = +0.0437
    C3_1 * (2.0 / 9) * (2.0 / 3),                      // C3[1] xy z
    -C3_2 * (2.0 / 3) * (16.0 / 9 - 5.0 / 9),          // C3[2] y (4zz - xx - yy)
    C3_3 * (2.0 / 3) * (8.0 / 9 - 3.0 / 9 - 12.0 / 9), // C3[3] z (2zz - 3xx - 3yy)
    -C3_2 * (1.0 / 3) * (16.0 / 9 - 5.0 / 9),          // C3[4] x (4zz - xx - yy)
    C3_5 * (2.0 / 3) * (1.0 / 9 - 4.0 / 9),            // C3[5] z (xx - yy)
    -C3_0 * (1.0 / 3) * (1.0 / 9 - 12.0 / 9),          // C3[6] x (xx - 3yy)
};

TEST(Sh, BasisMatchesClosedFormsAtEachDegree) {
  const Eigen::Vector3f dir = Eigen::Vector3f(1, 2, 2) / 3.f;
  for (int degree = 0; degree <= 3; ++degree) {
    float basis[16];
    for (float& b : basis) b = -100.f;  // untouched beyond the degree
    sh_basis(degree, dir, basis);
    const int K = (degree + 1) * (degree + 1);
    for (int k = 0; k < 16; ++k) {
      if (k < K) EXPECT_NEAR(basis[k], kExpected[k], 2e-7) << "degree " << degree << " k " << k;
      else EXPECT_EQ(basis[k], -100.f) << "degree " << degree << " k " << k;
    }
  }
  // Spot values computed by hand to 6 digits (catch a wrong closed form above as well).
  float b[16];
  sh_basis(3, dir, b);
  EXPECT_NEAR(b[1], -0.325735, 1e-6);
  EXPECT_NEAR(b[6], 0.105130, 1e-6);
  EXPECT_NEAR(b[9], 0.0437069, 1e-6);
  EXPECT_NEAR(b[12], -0.193499, 1e-6);
  EXPECT_NEAR(b[15], 0.240388, 1e-6);
}

TEST(Sh, ColourIsSumPlusHalfClampedAtZero) {
  const Eigen::Vector3f dir = Eigen::Vector3f(1, 2, 2) / 3.f;
  for (int degree = 1; degree <= 3; ++degree) {
    const int K = (degree + 1) * (degree + 1);
    std::vector<float> coeffs(3 * K);
    double expected[3] = {0.5, 0.5, 0.5};
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < K; ++k) {
        coeffs[c * K + k] = 0.1f * float((k % 5) - 2) + 0.05f * float(c);
        expected[c] += kExpected[k] * double(coeffs[c * K + k]);
      }
    coeffs[2 * K + 0] = -5.f;  // drives blue far below zero
    bool clamped[3];
    const Eigen::Vector3f rgb = sh_to_rgb(degree, coeffs.data(), dir, clamped);
    EXPECT_NEAR(rgb[0], std::max(0.0, expected[0]), 1e-6) << "degree " << degree;
    EXPECT_NEAR(rgb[1], std::max(0.0, expected[1]), 1e-6) << "degree " << degree;
    EXPECT_EQ(rgb[2], 0.f);
    EXPECT_FALSE(clamped[0]);
    EXPECT_TRUE(clamped[2]);
  }
}

TEST(Sh, DegreeZeroIgnoresDirection) {
  const float coeffs[3] = {1.f, 0.f, -1.f};
  const Eigen::Vector3f a = sh_to_rgb(0, coeffs, Eigen::Vector3f::UnitX());
  const Eigen::Vector3f b = sh_to_rgb(0, coeffs, -Eigen::Vector3f::UnitY());
  EXPECT_EQ(a, b);
  EXPECT_NEAR(a[0], C0 + 0.5, 1e-7);
  EXPECT_NEAR(a[1], 0.5, 1e-7);
  EXPECT_NEAR(a[2], 0.5 - C0, 1e-7);
}

}  // namespace
}  // namespace cine
