// Value checks of formulas that the older tests only bounded: eq. 19's torque (external and the
// pull to rest's) on a hand-computed cluster, eq. 13 with unequal masses, and wind gusts.
#include <gtest/gtest.h>

#include <cmath>

#include "cine/physics/sim.h"

namespace {

using cine::Vec3d;

// Two Gaussians at (0.5 -+ 0.1, 0.5, 0.5) with log-scales `log_a`, `log_b`, in one cluster.
cine::SplatScene pair_scene(float log_a, float log_b) {
  cine::SplatScene s;
  s.resize(2, 0);
  const float x[2] = {0.4f, 0.6f}, ls[2] = {log_a, log_b};
  for (int i = 0; i < 2; ++i) {
    s.positions[3 * i] = x[i], s.positions[3 * i + 1] = 0.5f, s.positions[3 * i + 2] = 0.5f;
    for (int a = 0; a < 3; ++a) s.log_scales[3 * i + a] = ls[i];
  }
  return s;
}

cine::ModelInputs one_cluster_inputs() {
  cine::ModelInputs in;
  in.clustering.voxel_size = 5.0;
  in.clustering.min_cluster_size = 1;
  in.physics.active_set = false;
  in.physics.sampling = cine::ForceSampling::per_gaussian;
  return in;
}

TEST(ValueChecks, Eq19TorqueOfASpiralOnAHandComputedCluster) {
  auto in = one_cluster_inputs();
  cine::FieldSpec spiral;
  spiral.type = cine::FieldType::spiral;
  spiral.center = Vec3d(0.5, 0.5, 0.5);
  spiral.axis = Vec3d(0, 0, 1);
  spiral.tangential = 1.0;
  spiral.strength = 0.3;
  in.fields = {spiral};
  auto m = cine::build_physics_model(pair_scene(-4.f, -4.f), in);
  ASSERT_TRUE(m) << m.message();
  ASSERT_EQ(m->cluster_count(), 1u);
  const auto f = cine::cluster_forces(*m, cine::rest_state(*m));
  // r = (-+0.1, 0, 0), f = 0.3 z x r / |r| = (0, -+0.3, 0): forces cancel, each torque r x f =
  // (0, 0, 0.03), total 0.06 about +z (counter-clockwise, the spiral's sense).
  EXPECT_NEAR((f.external[0] - Vec3d::Zero()).norm(), 0.0, 1e-7);
  EXPECT_NEAR((f.torque_external[0] - Vec3d(0, 0, 0.06)).norm(), 0.0, 1e-7);
}

TEST(ValueChecks, PullToRestTorqueOpposesARotationWithItsHandComputedSize) {
  auto in = one_cluster_inputs();
  in.physics.stiffness = 2.0;
  in.physics.damping = 0.0;
  in.physics.coefficients = cine::CoefficientReading::absolute;  // k per Gaussian (per_mass: exact_sums_test.cpp)
  auto m = cine::build_physics_model(pair_scene(-4.f, -4.f), in);
  ASSERT_TRUE(m) << m.message();
  ASSERT_EQ(m->cluster_count(), 1u);
  auto s = cine::rest_state(*m);
  const double theta = 0.2;
  s.rotation[0] = Eigen::Quaterniond(Eigen::AngleAxisd(theta, Vec3d::UnitZ()));
  const auto f = cine::cluster_forces(*m, s);
  // Each Gaussian is pulled by -k (R r - r); the torque sum_i (R r_i) x (-k (R r_i - r_i)) =
  // -k sum |r_i|^2 sin(theta) z = -2 * 2 * 0.01 * sin(0.2) z.
  const Vec3d expected(0, 0, -2.0 * 2 * 0.01 * std::sin(theta));
  EXPECT_NEAR((f.torque_internal[0] - expected).norm(), 0.0, 1e-6 * expected.norm());
  // And the pull to rest on the centre is 0 (the offsets sum to 0).
  EXPECT_LT(f.internal_rest[0].norm(), 1e-7);
}

TEST(ValueChecks, Eq13CentreOfMassWithUnequalMasses) {
  auto in = one_cluster_inputs();
  const float la = std::log(0.01f), lb = std::log(0.03f);
  auto m = cine::build_physics_model(pair_scene(la, lb), in);
  ASSERT_TRUE(m) << m.message();
  ASSERT_EQ(m->cluster_count(), 1u);
  const double rho = in.physics.mass.density, q = in.physics.mass.confidence;
  const double ma = rho * cine::confidence_ellipsoid_volume(std::exp(la), std::exp(la), std::exp(la), q);
  const double mb = rho * cine::confidence_ellipsoid_volume(std::exp(lb), std::exp(lb), std::exp(lb), q);
  ASSERT_NEAR(mb / ma, 27.0, 1e-3);
  const double x = (ma * double(0.4f) + mb * double(0.6f)) / (ma + mb);  // 0.5929 ..., not the midpoint
  EXPECT_NEAR(m->bodies.com[0].x(), x, 1e-7);
  EXPECT_NEAR(m->bodies.mass[0], ma + mb, 1e-6 * (ma + mb));  // scales are stored as float
}

TEST(ValueChecks, WindGustsTravelAlongTheDirectionAndStayWithinTheirAmplitude) {
  cine::FieldSpec w;
  w.type = cine::FieldType::wind;
  w.direction = Vec3d(0, 3, 4);  // unit (0, 0.6, 0.8)
  w.strength = 2.0;
  w.gust = 0.5;
  w.gust_frequency = 0.8;
  w.gust_wavelength = 0.25;
  w.seed = 5;
  auto set = cine::compile_fields({w});
  ASSERT_TRUE(set) << set.message();
  const auto& f = set->fields[0];
  const Vec3d d(0, 0.6, 0.8), p(0.1, 0.2, 0.3);
  double lo = 1e9, hi = -1e9, mean = 0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const double t = 0.0371 * i;
    const Vec3d v = f.eval(p, t);
    const double along = v.dot(d);
    EXPECT_LT((v - along * d).norm(), 1e-12);  // along the direction only
    lo = std::min(lo, along), hi = std::max(hi, along), mean += along / n;
    // g(t f - p.d / lambda): a quarter wavelength downwind, the same gust arrives 1 / (4 f) later.
    const Vec3d q = p + 0.25 * w.gust_wavelength * d;
    EXPECT_NEAR(f.eval(q, t + 0.25 / w.gust_frequency).dot(d), along, 1e-9);
  }
  EXPECT_GE(lo, 2.0 * (1 - 0.5) - 1e-12);
  EXPECT_LE(hi, 2.0 * (1 + 0.5) + 1e-12);
  EXPECT_GT(hi - lo, 0.5);       // the gusts vary by a good part of their range
  EXPECT_NEAR(mean, 2.0, 0.2);   // zero-mean gust noise around the steady strength
}

}  // namespace
