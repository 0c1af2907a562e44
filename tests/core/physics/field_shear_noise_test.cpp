// Paper §4.3's wind shear and zero-mean Gaussian noise: values by hand at two heights, and the
// noise's moments, determinism, coherence in time and periodic wrap.
#include <gtest/gtest.h>

#include <cmath>

#include "cine/physics/fields.h"
#include "cine/rng.h"
#include "core/physics/compile_one_field.h"

namespace {

using cine::Vec3d;

using cine::test::compile_one;

TEST(FieldShear, WindGrowsLinearlyWithHeightAlongUp) {
  cine::FieldSpec w;
  w.direction = Vec3d(3, 0, 0);  // normalised: +x
  w.strength = 2.0;
  w.shear = 0.5;
  w.shear_height = 1.0;
  w.up = Vec3d(0, 0, 4);  // normalised: +z
  const auto f = compile_one(w);
  // h = 1: factor 1 -> 2; h = 3: 1 + 0.5 * 2 = 2 -> 4; x and y do not matter.
  EXPECT_NEAR((f.eval(Vec3d(0, 0, 1), 0) - Vec3d(2, 0, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((f.eval(Vec3d(5, -2, 3), 0) - Vec3d(4, 0, 0)).norm(), 0, 1e-12);
  // h = 0.2: 1 + 0.5 * (-0.8) = 0.6 -> 1.2; h = -2: 1 - 1.5 < 0, clamped: no reversed wind.
  EXPECT_NEAR(f.eval(Vec3d(0, 0, 0.2), 0).x(), 1.2, 1e-12);
  EXPECT_EQ(f.eval(Vec3d(0, 0, -2), 0), Vec3d::Zero());
  // Another up axis: height along y.
  w.up = Vec3d(0, 1, 0);
  const auto g = compile_one(w);
  EXPECT_NEAR(g.eval(Vec3d(0, 3, 1), 0).x(), 4.0, 1e-12);
  // The shear multiplies the gusts: the ratio between heights stays 2 at any time.
  w.gust = 0.4;
  const auto gusty = compile_one(w);
  for (double t : {0.3, 1.7, 4.1})
    EXPECT_NEAR(gusty.eval(Vec3d(0, 3, 0), t).x(), 2.0 * gusty.eval(Vec3d(0, 1, 0), t).x(), 1e-12);
  // Off by default: no change with height.
  cine::FieldSpec plain;
  const auto p = compile_one(plain);
  EXPECT_EQ(p.eval(Vec3d(0, 0, 7), 0), p.eval(Vec3d(0, 0, -7), 0));
  // A zero up axis is rejected when shear is on.
  cine::FieldSpec bad = w;
  bad.up = Vec3d::Zero();
  auto r = cine::compile_fields({bad});
  ASSERT_FALSE(r);
  EXPECT_NE(r.message().find("fields/0/up"), std::string::npos) << r.message();
}

cine::FieldSpec gaussian_noise(double strength) {
  cine::FieldSpec n;
  n.type = cine::FieldType::noise;
  n.distribution = cine::NoiseDistribution::gaussian;
  n.strength = strength;
  n.noise_scale = 0.1;
  n.frequency = 2.0;
  n.seed = 5;
  return n;
}

struct Moments {
  double mean = 0, var = 0, beyond_2sigma = 0;
};
// Per-component moments over N independent-ish samples (points 10 cells apart or more on average).
Moments moments(const cine::CompiledField& f, const Vec3d& offset_in_cell, int N) {
  cine::Rng rng(11);
  double s = 0, s2 = 0, tails = 0;
  const double sigma = f.spec.strength;
  for (int i = 0; i < N; ++i) {
    // Whole cells (noise_scale 0.1) plus a fixed offset inside the cell, in space and time.
    const Vec3d cell(double(rng.below(2000)), double(rng.below(2000)), double(rng.below(2000)));
    const double t = (double(rng.below(2000)) + offset_in_cell.x()) / f.spec.frequency;
    const Vec3d v = f.eval((cell + offset_in_cell) * f.spec.noise_scale, t);
    for (int a = 0; a < 3; ++a) {
      s += v[a], s2 += v[a] * v[a];
      tails += std::abs(v[a]) > 2 * sigma;
    }
  }
  const double n = 3.0 * N;
  return {s / n, s2 / n - (s / n) * (s / n), tails / n};
}

TEST(FieldNoise, GaussianIsZeroMeanWithTheStrengthAsStandardDeviation) {
  const double sigma = 1.5;
  const auto f = compile_one(gaussian_noise(sigma));
  const int N = 20000;  // 60000 values: the sample mean's sd is sigma / 245, the variance's ~0.6%
  // At lattice nodes, at cell centres (where a plain interpolation would have 1/64 of the variance:
  // the renormalisation is what keeps it sigma^2) and at an arbitrary offset.
  for (const Vec3d& off : {Vec3d(0, 0, 0), Vec3d(0.5, 0.5, 0.5), Vec3d(0.2, 0.7, 0.9)}) {
    const Moments m = moments(f, off, N);
    EXPECT_LT(std::abs(m.mean), 4 * sigma / std::sqrt(3.0 * N)) << off.transpose();
    EXPECT_NEAR(m.var / (sigma * sigma), 1.0, 0.03) << off.transpose();
    // Gaussian tails: P(|z| > 2) = 4.55%; the uniform value noise never exceeds its bound.
    EXPECT_NEAR(m.beyond_2sigma, 0.0455, 0.005) << off.transpose();
  }
  auto u = gaussian_noise(sigma);
  u.distribution = cine::NoiseDistribution::uniform;
  EXPECT_EQ(moments(compile_one(u), Vec3d(0.2, 0.7, 0.9), 2000).beyond_2sigma, 0.0);
}

TEST(FieldNoise, GaussianIsSeededDeterministicAndCoherentInTime) {
  const auto spec = gaussian_noise(1.0);
  const auto f = compile_one(spec);
  const Vec3d p(0.123, 0.456, 0.789);
  EXPECT_EQ(f.eval(p, 1.3), compile_one(spec).eval(p, 1.3));
  auto other = spec;
  other.seed = 6;
  EXPECT_NE(f.eval(p, 1.3), compile_one(other).eval(p, 1.3));
  // Not the uniform noise's values under another name.
  auto u = spec;
  u.distribution = cine::NoiseDistribution::uniform;
  EXPECT_NE(f.eval(p, 1.3), compile_one(u).eval(p, 1.3));
  // Coherent: over 1 ms (frequency 2 Hz: 1/500 of a cell) the change is small everywhere on a
  // sweep through several cells, including across cell boundaries (t = 1.5, 2.0, ...).
  double worst = 0, total = 0;
  for (double t = 1.0; t < 4.0; t += 0.001) {
    const double d = (f.eval(p, t + 0.001) - f.eval(p, t)).norm();
    worst = std::max(worst, d);
    total += d;
  }
  EXPECT_LT(worst, 0.05);
  EXPECT_GT(total, 1.0);  // yet it does move over the 6 cells
  // Piecewise constant when not coherent: equal within a cell, a jump between cells.
  auto step = spec;
  step.temporally_coherent = false;
  const auto g = compile_one(step);
  EXPECT_EQ(g.eval(p, 1.30), g.eval(p, 1.40));
  EXPECT_NE(g.eval(p, 1.49), g.eval(p, 1.51));
}

TEST(FieldNoise, GaussianWrapsInThePeriodicLoop) {
  auto spec = gaussian_noise(1.0);
  spec.frequency = 1.3;
  auto set = cine::compile_fields({spec});
  ASSERT_TRUE(set) << set.message();
  const double T = 4.8;
  const Vec3d p(0.31, 0.12, 0.4);
  EXPECT_GT((set->eval(p, 1.1) - set->eval(p, 1.1 + T)).norm(), 1e-2);
  const auto notices = cine::make_fields_periodic(*set, T);
  ASSERT_EQ(notices.size(), 1u);
  EXPECT_TRUE(cine::fields_periodic(*set, T));
  for (double t : {0.0, 0.37, 1.1, 3.9, 4.7}) {
    EXPECT_LT((set->eval(p, t) - set->eval(p, t + T)).norm(), 1e-9) << t;
    EXPECT_LT((set->eval(p, t) - set->eval(p, t - 2 * T)).norm(), 1e-9) << t;
  }
  EXPECT_LT((set->eval(p, T - 1e-4) - set->eval(p, T + 1e-4)).norm(), 1e-2);
}

}  // namespace
