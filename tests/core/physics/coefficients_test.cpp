// Eq. 24's coefficients by value: k = C_k min(1/dt^2, 1/dt), zeta = C_zeta min(1/dt^2, 1/dt).
#include <gtest/gtest.h>

#include "cine/physics/sim.h"

namespace {

TEST(Coefficients, Eq24AtThePapersDtAndInTheInverseSquareBranch) {
  cine::PhysicsParams p;
  p.dt = 0.1;  // 1/dt = 10 < 1/dt^2 = 100
  p.C_k = 0.01, p.C_zeta = 0.02;
  EXPECT_DOUBLE_EQ(p.k(), 0.1);
  EXPECT_DOUBLE_EQ(p.zeta(), 0.2);
  p.dt = 2.0;  // 1/dt^2 = 0.25 < 1/dt = 0.5
  EXPECT_DOUBLE_EQ(p.k(), 0.0025);
  EXPECT_DOUBLE_EQ(p.zeta(), 0.005);
  p.dt = 1.0;  // both branches meet
  EXPECT_DOUBLE_EQ(p.k(), 0.01);
  p.stiffness = 3.0, p.damping = 4.0;  // explicit values win
  EXPECT_DOUBLE_EQ(p.k(), 3.0);
  EXPECT_DOUBLE_EQ(p.zeta(), 4.0);
}

}  // namespace
