#pragma once
// A physics model built for a test: fails the test (naming the reason) when the build fails.
#include <gtest/gtest.h>

#include "cine/physics/sim.h"

namespace cine::test {

inline cine::PhysicsModel built_model(const cine::SplatScene& scene, const cine::ModelInputs& in) {
  auto m = cine::build_physics_model(scene, in);
  EXPECT_TRUE(m) << m.message();
  return m ? std::move(*m) : cine::PhysicsModel{};
}

}  // namespace cine::test
