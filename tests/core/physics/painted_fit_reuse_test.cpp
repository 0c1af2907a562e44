// A painted field's fit is taken over from an earlier compile when its inputs are the same (the
// editor's preview re-fits only when the arrows change), with the bits a new fit gives, and a set
// cancel flag stops a fit.
#include <gtest/gtest.h>

#include <atomic>

#include "cine/physics/fields.h"

namespace {

cine::FieldSpec painted(cine::PaintedFit fit) {
  cine::FieldSpec f;
  f.type = cine::FieldType::painted;
  f.fit = fit;
  f.mlp_iterations = 300;
  for (int i = 0; i < 6; ++i) f.arrows.push_back({cine::Vec3d(0.2 * i, 0.1 * i * i, 0), cine::Vec3d(1, 0.2 * i, 0)});
  return f;
}

TEST(PaintedFitReuse, SameInputsTakeTheFitAndGiveTheSameBits) {
  for (cine::PaintedFit fit : {cine::PaintedFit::mlp, cine::PaintedFit::rbf}) {
    const cine::FieldSpec a = painted(fit);
    auto first = cine::compile_fields({a});
    ASSERT_TRUE(first) << first.message();
    EXPECT_TRUE(cine::needs_fitting({a}, nullptr));
    EXPECT_FALSE(cine::needs_fitting({a}, &*first));
    // A new strength keeps the fit; the values scale with it, as a fresh compile's do.
    cine::FieldSpec stronger = a;
    stronger.strength = 3;
    auto reused = cine::compile_fields({stronger}, {&*first, nullptr});
    auto fresh = cine::compile_fields({stronger});
    ASSERT_TRUE(reused && fresh);
    if (fit == cine::PaintedFit::mlp) {
      EXPECT_EQ(reused->fields[0].mlp, first->fields[0].mlp);
    }
    for (const cine::Vec3d& p : {cine::Vec3d(0.3, 0.2, 0), cine::Vec3d(0.7, 1.0, 0.1)})
      EXPECT_EQ(reused->eval(p, 0.0), fresh->eval(p, 0.0)) << cine::painted_fit_name(fit);
    // A moved arrow is a new fit.
    cine::FieldSpec moved = a;
    moved.arrows[2].position.x() += 0.05;
    EXPECT_TRUE(cine::needs_fitting({moved}, &*first));
    auto refit = cine::compile_fields({moved}, {&*first, nullptr});
    ASSERT_TRUE(refit);
    EXPECT_NE(refit->eval(cine::Vec3d(0.4, 0.4, 0), 0.0), first->eval(cine::Vec3d(0.4, 0.4, 0), 0.0));
  }
}

TEST(PaintedFitReuse, ASetCancelFlagStopsTheMlpFit) {
  const std::atomic<bool> cancel{true};
  auto r = cine::compile_fields({painted(cine::PaintedFit::mlp)}, {nullptr, &cancel});
  ASSERT_FALSE(r);
  EXPECT_NE(r.message().find("cancelled"), std::string::npos) << r.message();
  EXPECT_NE(r.message().find("fields/0"), std::string::npos) << r.message();
}

}  // namespace
