#include "cine/ui/orbit_controls.h"

#include <gtest/gtest.h>

namespace {

TEST(OrbitControls, DragRotatesWheelZoomsElevationIsClamped) {
  cine::OrbitCamera o;
  o.distance = 2.f;
  EXPECT_FALSE(cine::ui::apply_orbit_input(o, {}));
  EXPECT_TRUE(cine::ui::apply_orbit_input(o, {10.f, 0.f, 0.f}));
  EXPECT_FLOAT_EQ(o.azimuth_deg, 45.f - 3.f);
  EXPECT_TRUE(cine::ui::apply_orbit_input(o, {0.f, 0.f, 2.f}));
  EXPECT_NEAR(o.distance, 2.f * 0.81f, 1e-6f);
  cine::ui::apply_orbit_input(o, {0.f, 10000.f, 0.f});
  EXPECT_FLOAT_EQ(o.elevation_deg, 89.f);
  // The eye stays on the sphere around the target.
  EXPECT_NEAR((o.eye() - o.target).norm(), o.distance, 1e-5f);
}

}  // namespace
