// Every key the parameter panel edits is a key of the core's tables, and both ends of every
// slider are values the project reader accepts: a slider cannot enter a refused value.
#include "cine/ui/parameter_specs.h"

#include <gtest/gtest.h>

#include "cine/ui/editor_state.h"

namespace {

TEST(ParameterSpecs, SlidersLieInsideTheRangesTheCoreAccepts) {
  const cine::Project p;
  for (const auto& spec : cine::ui::parameter_specs()) {
    const cine::ParamInfo* core = cine::ui::core_parameter(spec.pointer);
    ASSERT_NE(core, nullptr) << spec.pointer << " is not a key of the core's tables";
    using K = cine::ui::ParameterSpec::Kind;
    if (spec.kind == K::real || spec.kind == K::integer) {
      double lo = 0, hi = 0;
      cine::ui::slider_range(spec, lo, hi);
      ASSERT_LT(lo, hi) << spec.pointer;
      for (double v : {lo, hi}) {
        const nlohmann::json j =
            spec.kind == K::integer ? nlohmann::json(int(v == lo ? std::ceil(v) : std::floor(v))) : nlohmann::json(v);
        auto changed = cine::ui::with_key(p, spec.pointer, j);
        EXPECT_TRUE(changed) << spec.pointer << " = " << v << ": " << changed.message();
      }
    }
    if (spec.kind == K::choice) {
      for (const char* name : core->names) EXPECT_TRUE(cine::ui::with_key(p, spec.pointer, name)) << spec.pointer << name;
    }
  }
}

// A mode's own setting shows only with its mode: the secondary posing's sweeps.
TEST(ParameterSpecs, SecondarySweepsShowOnlyWithTheSecondaryPosing) {
  const cine::ui::ParameterSpec* sweeps = cine::ui::find_parameter("/posing/sweeps");
  ASSERT_NE(sweeps, nullptr);
  cine::Project p;
  EXPECT_FALSE(cine::ui::parameter_shown(*sweeps, cine::project_to_json(p)));
  auto secondary = cine::ui::with_key(p, "/posing/mode", "secondary");
  ASSERT_TRUE(secondary) << secondary.message();
  EXPECT_TRUE(cine::ui::parameter_shown(*sweeps, cine::project_to_json(*secondary)));
  const cine::ui::ParameterSpec* mode = cine::ui::find_parameter("/posing/mode");
  ASSERT_NE(mode, nullptr);
  EXPECT_TRUE(cine::ui::parameter_shown(*mode, cine::project_to_json(p)));
  EXPECT_NE(std::string(mode->choices).find("secondary"), std::string::npos);
}

}  // namespace
