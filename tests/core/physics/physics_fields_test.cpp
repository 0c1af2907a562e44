#include <gtest/gtest.h>

#include <cmath>

#include "cine/physics/fields.h"
#include "cine/rng.h"
#include "core/physics/compile_one_field.h"

namespace {

using cine::Vec3d;

using cine::test::compile_one;

TEST(PhysicsFields, RegionFallsOffSmoothlyAndFieldsAdd) {
  cine::FieldSpec w;
  w.direction = Vec3d(0, 0, 2);
  w.strength = 3.0;
  w.region.global = false;
  w.region.center = Vec3d(1, 0, 0);
  w.region.radius = 1.0;
  w.region.falloff = 0.5;
  const auto f = compile_one(w);
  EXPECT_NEAR((f.eval(Vec3d(1.5, 0, 0), 0) - Vec3d(0, 0, 3)).norm(), 0, 1e-12);
  EXPECT_EQ(f.eval(Vec3d(2.6, 0, 0), 0), Vec3d::Zero());
  EXPECT_NEAR(f.eval(Vec3d(2.25, 0, 0), 0).z(), 1.5, 1e-12);  // half way through the falloff
  double prev = 3.0;
  for (double x = 2.0; x <= 2.5; x += 0.01) {
    const double v = f.eval(Vec3d(x, 0, 0), 0).z();
    EXPECT_LE(v, prev + 1e-12);
    prev = v;
  }
  cine::FieldSpec w2 = w;
  w2.region.global = true;
  auto set = cine::compile_fields({w, w2});
  ASSERT_TRUE(set);
  EXPECT_NEAR(set->eval(Vec3d(1, 0, 0), 0).z(), 6.0, 1e-12);
  EXPECT_TRUE(set->touches(Vec3d(100, 0, 0), 0.1));
  EXPECT_FALSE(compile_one(w).spec.region.touches(Vec3d(3, 0, 0), 0.4));
}

TEST(PhysicsFields, NoiseIsZeroMeanSeededAndTemporallyCoherent) {
  cine::FieldSpec n;
  n.type = cine::FieldType::noise;
  n.noise_scale = 0.1;
  n.frequency = 2.0;
  const auto f = compile_one(n);
  cine::Rng rng(9);
  Vec3d mean = Vec3d::Zero();
  double var = 0;
  const int N = 20000;
  for (int i = 0; i < N; ++i) {
    const Vec3d v = f.eval(Vec3d(rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-5, 5)), rng.uniform(0, 10));
    mean += v;
    var += v.squaredNorm();
  }
  mean /= N;
  var /= N;
  EXPECT_LT(mean.norm(), 0.03);  // 3 sigma of the sample mean is ~0.01 per axis
  EXPECT_GT(var, 0.1);
  // Same seed, same value; another seed, another value.
  const Vec3d p(0.123, 0.456, 0.789);
  EXPECT_EQ(f.eval(p, 1.3), compile_one(n).eval(p, 1.3));
  auto n2 = n;
  n2.seed = 2;
  EXPECT_NE(f.eval(p, 1.3), compile_one(n2).eval(p, 1.3));
  // Coherent: small time steps give small changes; incoherent: jumps between intervals.
  EXPECT_LT((f.eval(p, 1.300) - f.eval(p, 1.301)).norm(), 0.05);
  auto n3 = n;
  n3.temporally_coherent = false;
  const auto g = compile_one(n3);
  EXPECT_EQ(g.eval(p, 1.30), g.eval(p, 1.40));  // same interval (frequency 2: [1.0, 1.5))
  EXPECT_NE(g.eval(p, 1.49), g.eval(p, 1.51));
}

TEST(PhysicsFields, SpiralAndOscillatoryHaveTheirShapes) {
  cine::FieldSpec s;
  s.type = cine::FieldType::spiral;
  s.center = Vec3d(1, 1, 0);
  s.tangential = 2.0;
  s.radial = -0.5;
  const auto f = compile_one(s);
  const Vec3d v = f.eval(Vec3d(2, 1, 5), 0);  // r_perp = +x: tangential along +y, radial along -x
  EXPECT_NEAR((v - Vec3d(-0.5, 2.0, 0)).norm(), 0, 1e-12);
  cine::FieldSpec o;
  o.type = cine::FieldType::oscillatory;
  o.direction = Vec3d(0, 1, 0);
  o.frequency = 0.5;
  const auto g = compile_one(o);
  EXPECT_NEAR(g.eval(Vec3d::Zero(), 0.5).y(), 1.0, 1e-12);
  EXPECT_NEAR(g.eval(Vec3d::Zero(), 1.0).y(), 0.0, 1e-12);
}

std::vector<cine::Arrow> arrows() {
  return {{Vec3d(0, 0, 0), Vec3d(0.1, 0, 0)},   {Vec3d(1, 0, 0), Vec3d(0.1, 0.05, 0)},
          {Vec3d(0, 1, 0), Vec3d(0, 0.1, 0)},   {Vec3d(1, 1, 0.5), Vec3d(-0.05, 0.1, 0.02)},
          {Vec3d(0.5, 0.5, 1), Vec3d(0, 0, 0.1)}};
}

TEST(PhysicsFields, PaintedRbfInterpolatesTheArrows) {
  cine::FieldSpec p;
  p.type = cine::FieldType::painted;
  p.fit = cine::PaintedFit::rbf;
  p.arrows = arrows();
  const auto f = compile_one(p);
  EXPECT_LT(f.fit_error, 1e-6);
  for (const auto& a : p.arrows) EXPECT_LT((f.eval(a.position, 0) - a.force).norm(), 1e-6);
  EXPECT_EQ(f.eval(Vec3d(10, 10, 10), 0), Vec3d::Zero());  // outside its default region
}

TEST(PhysicsFields, PaintedMlpFitsTheArrowsDeterministically) {
  cine::FieldSpec p;
  p.type = cine::FieldType::painted;
  p.fit = cine::PaintedFit::mlp;
  p.mlp_iterations = 500;
  p.arrows = arrows();
  const auto f = compile_one(p);
  // Within the bake's tolerance, 5% of the largest arrow force (0.11): measured 0.0036.
  EXPECT_LT(f.fit_error, 0.05 * 0.11);
  const auto g = compile_one(p);
  EXPECT_EQ(f.eval(Vec3d(0.3, 0.4, 0.5), 0), g.eval(Vec3d(0.3, 0.4, 0.5), 0));
  // The baked grid follows the net closely inside the arrows' box.
  double worst = 0;
  for (double x = 0; x <= 1; x += 0.1)
    for (double y = 0; y <= 1; y += 0.1)
      worst = std::max(worst, (f.eval(Vec3d(x, y, 0.5), 0) - f.eval_unbaked(Vec3d(x, y, 0.5), 0)).norm());
  EXPECT_LT(worst, 0.05 * 0.11);  // the bake's tolerance (measured 0.0043; a 20^3 bake misses by 9%)
  EXPECT_EQ(cine::Mlp::hidden1, 128);
  EXPECT_EQ(cine::Mlp::hidden2, 64);
}

TEST(PhysicsFields, PaintedFitErrorIsThatOfTheBakeTheSimulationSamples) {
  cine::FieldSpec p;
  p.type = cine::FieldType::painted;
  p.fit = cine::PaintedFit::mlp;
  p.mlp_iterations = 500;
  p.arrows = arrows();
  const auto f = compile_one(p);
  double err = 0, err_net = 0, fmax = 0;
  for (const auto& a : p.arrows) {
    // eval() is what the simulation calls (the bake); the region weight is 1 at the arrows.
    err += (f.eval(a.position, 0) - a.force).squaredNorm();
    err_net += (f.eval_unbaked(a.position, 0) - a.force).squaredNorm();
    fmax = std::max(fmax, a.force.norm());
  }
  EXPECT_NEAR(f.fit_error, std::sqrt(err / double(p.arrows.size())), 1e-12);
  EXPECT_NEAR(f.net_fit_error, std::sqrt(err_net / double(p.arrows.size())), 1e-12);
  // The bake reaches the net within its stated tolerance at every arrow and over its box.
  EXPECT_LE(f.bake_error, 0.05);
  EXPECT_GT(f.grid_res, 20);  // 20^3 misses the net by 9% here
  for (const auto& a : p.arrows) EXPECT_LE((f.eval(a.position, 0) - f.eval_unbaked(a.position, 0)).norm(), 0.05 * fmax);
  for (double x = 0; x <= 1; x += 0.05)
    for (double y = 0; y <= 1; y += 0.05) {
      const Vec3d q(x, y, 0.37);
      if (f.spec.region.weight(q) < 1) continue;
      EXPECT_LE((f.eval(q, 0) - f.eval_unbaked(q, 0)).norm(), 0.06 * fmax) << x << " " << y;
    }
}

// The bake's formula by value: at its nodes the net's values, at a cell's centre the mean of its
// 8 corners, a quarter of the way along an edge 3/4 and 1/4 of its ends (a wrong index order,
// weight or cell size fails by the field's own variation, not by a tolerance on the maximum).
TEST(PhysicsFields, PaintedMlpBakeIsTrilinearInTheNetsNodeValues) {
  cine::FieldSpec p;
  p.type = cine::FieldType::painted;
  p.fit = cine::PaintedFit::mlp;
  p.mlp_iterations = 50;  // the fit's quality does not matter here
  p.arrows = arrows();
  const auto f = compile_one(p);
  ASSERT_GT(f.grid_res, 2);
  const auto node = [&](int x, int y, int z) -> Vec3d { return f.grid_min + f.grid_cell.cwiseProduct(Vec3d(x, y, z)); };
  const auto net = [&](const Vec3d& q) -> Vec3d { return f.eval_unbaked(q, 0); };
  const int c = f.grid_res / 2;  // a cell in the middle of the arrows' box (region weight 1 there)
  size_t checked = 0;
  double spread = 0;
  for (int z = c - 1; z <= c; ++z)
    for (int y = c - 1; y <= c; ++y)
      for (int x = c - 1; x <= c; ++x) {
        ASSERT_EQ(f.spec.region.weight(node(x, y, z)), 1.0);
        EXPECT_NEAR((f.eval(node(x, y, z), 0) - net(node(x, y, z))).norm(), 0, 1e-12) << x << " " << y << " " << z;
        spread = std::max(spread, (net(node(x, y, z)) - net(node(c, c, c))).norm());
        ++checked;
      }
  EXPECT_EQ(checked, 8u);
  EXPECT_GT(spread, 1e-4);  // the corners differ, so an interpolation error would show
  Vec3d mean = Vec3d::Zero();
  for (int z = c - 1; z <= c; ++z)
    for (int y = c - 1; y <= c; ++y)
      for (int x = c - 1; x <= c; ++x) mean += net(node(x, y, z)) / 8.0;
  const Vec3d centre = node(c - 1, c - 1, c - 1) + 0.5 * f.grid_cell;
  EXPECT_NEAR((f.eval(centre, 0) - mean).norm(), 0, 1e-12);
  const Vec3d quarter = node(c - 1, c, c) + Vec3d(0.25 * f.grid_cell.x(), 0, 0);
  EXPECT_NEAR((f.eval(quarter, 0) - (0.75 * net(node(c - 1, c, c)) + 0.25 * net(node(c, c, c)))).norm(), 0, 1e-12);
}

TEST(PhysicsFields, BadSpecsAreNamed) {
  cine::FieldSpec p;
  p.type = cine::FieldType::painted;
  auto r = cine::compile_fields({cine::FieldSpec{}, p});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.message(), "fields/1/arrows: expected at least one arrow");
}

}  // namespace
