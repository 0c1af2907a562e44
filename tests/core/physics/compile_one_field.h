#pragma once
// One field spec compiled as the simulation compiles it (a failed compile fails the test).
#include <gtest/gtest.h>

#include "cine/physics/fields.h"

namespace cine::test {

inline CompiledField compile_one(const FieldSpec& s) {
  auto set = compile_fields({s});
  EXPECT_TRUE(set) << set.message();
  return set->fields.at(0);
}

}  // namespace cine::test
