// stability_report and amplification_radius against the spectral radius of the real step()'s
// one-step map, measured numerically; the pseudo-inverse of rank-deficient inertia.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "cine/physics/sim.h"

namespace {

using cine::Vec3d;

// One Gaussian of mass 1 at the origin: omega^2 = k, gamma = zeta, h = dt = 1.
cine::Result<cine::PhysicsModel> oscillator(cine::Integrator integ, double omega_h, double gamma_h) {
  cine::SplatScene s;
  s.resize(1, 0);
  for (int a = 0; a < 3; ++a) s.log_scales[a] = std::log(0.05f);
  cine::ModelInputs in;
  in.per_gaussian = true;
  in.physics.dt = 1.0;
  in.physics.integrator = integ;
  in.physics.stiffness = omega_h * omega_h;
  in.physics.damping = gamma_h;
  in.physics.energy_bound = 1e30;
  in.physics.active_set = false;  // no field reaches it: it would stay frozen
  in.physics.mass.density = 1.0 / cine::confidence_ellipsoid_volume(0.05, 0.05, 0.05, 0.95);
  return cine::build_physics_model(s, in);
}

// Spectral radius of the map (x, h v) -> (x', h v') that step() applies, from its two columns.
double measured_radius(const cine::PhysicsModel& m) {
  Eigen::Matrix2d A;
  for (int col = 0; col < 2; ++col) {
    cine::SimState s = cine::rest_state(m);
    const double e = 1e-3;
    if (col == 0) s.position[0].x() += e;
    else s.velocity[0].x() = e / m.h;
    auto next = cine::step(m, s);
    EXPECT_TRUE(next) << next.message();
    A(0, col) = (next->position[0].x() - m.bodies.com[0].x()) / e;
    A(1, col) = next->velocity[0].x() * m.h / e;
  }
  return A.eigenvalues().cwiseAbs().maxCoeff();
}

TEST(Stability, TheIssuesCounterexamplesAreUnstable) {
  // Explicit Euler, omega = 0, gamma h = 3: eigenvalues 1 and -2.
  EXPECT_NEAR(cine::amplification_radius(cine::Integrator::explicit_euler, 0.0, 3.0), 2.0, 1e-12);
  // Semi-implicit Euler, omega^2 h^2 = 2.25, gamma h = 1: eigenvalues 0 and -1.25.
  EXPECT_NEAR(cine::amplification_radius(cine::Integrator::semi_implicit_euler, 1.5, 1.0), 1.25, 1e-12);
  for (auto [integ, wh, gh] : {std::tuple{cine::Integrator::explicit_euler, 0.0, 3.0},
                               std::tuple{cine::Integrator::semi_implicit_euler, 1.5, 1.0}}) {
    auto m = oscillator(integ, wh, gh);
    ASSERT_TRUE(m) << m.message();
    const cine::StabilityReport r = cine::stability_report(*m);
    if (integ == cine::Integrator::explicit_euler) EXPECT_FALSE(r.explicit_stable) << r.describe();
    else EXPECT_FALSE(r.semi_implicit_stable) << r.describe();
  }
}

TEST(Stability, ReportMatchesTheMeasuredSpectralRadiusOverAGrid) {
  int unstable = 0, stable = 0;
  for (auto integ : {cine::Integrator::explicit_euler, cine::Integrator::semi_implicit_euler, cine::Integrator::implicit_euler})
    for (double wh = 0.0; wh <= 3.0; wh += 0.25)
      for (double gh = 0.0; gh <= 4.0; gh += 0.25) {
        auto m = oscillator(integ, wh, gh);
        ASSERT_TRUE(m) << m.message();
        const double measured = measured_radius(*m);
        const double predicted = cine::amplification_radius(integ, wh, gh);
        // 1e-3: at a double root (a Jordan block) rounding of 1e-9 in the measured matrix moves
        // the eigenvalues by its square root.
        ASSERT_NEAR(predicted, measured, 1e-3 * std::max(1.0, measured))
            << cine::integrator_name(integ) << " omega h " << wh << " gamma h " << gh;
        const cine::StabilityReport r = cine::stability_report(*m);
        const bool reported = integ == cine::Integrator::explicit_euler   ? r.explicit_stable
                              : integ == cine::Integrator::semi_implicit_euler ? r.semi_implicit_stable
                                                                               : r.implicit_radius <= 1.0 + 1e-12;
        // Marginal cases (radius 1 within rounding) may go either way.
        if (std::abs(measured - 1.0) < 1e-3) continue;
        EXPECT_EQ(reported, measured <= 1.0) << cine::integrator_name(integ) << " omega h " << wh << " gamma h " << gh
                                             << ": measured radius " << measured << "; " << r.describe();
        (measured <= 1.0 ? stable : unstable)++;
      }
  EXPECT_GT(stable, 50);
  EXPECT_GT(unstable, 50);
}

TEST(Stability, ImplicitEulerIsStableEverywhereOnTheGrid) {
  for (double wh = 0.0; wh <= 10.0; wh += 0.5)
    for (double gh = 0.0; gh <= 10.0; gh += 0.5)
      EXPECT_LE(cine::amplification_radius(cine::Integrator::implicit_euler, wh, gh), 1.0 + 1e-12);
}

TEST(Inertia, RankDeficientInertiaGetsThePseudoInverse) {
  // Gaussians on a line along x, without their own ellipsoid inertia: no inertia about x.
  cine::SplatScene s;
  const int n = 9;
  s.resize(n, 0);
  for (int i = 0; i < n; ++i) {
    s.positions[3 * i] = 0.01f * float(i);
    for (int a = 0; a < 3; ++a) s.log_scales[3 * i + a] = std::log(0.002f);
  }
  cine::ModelInputs in;
  in.physics.own_inertia = false;
  in.clustering.voxel_size = 1.0;
  in.clustering.min_cluster_size = 1;
  auto m = cine::build_physics_model(s, in);
  ASSERT_TRUE(m) << m.message();
  ASSERT_EQ(m->cluster_count(), 1u);
  const Eigen::Matrix3d I = m->bodies.inertia[0];
  ASSERT_LT(std::abs(I(0, 0)), 1e-12 * I.trace());
  cine::SimState st = cine::rest_state(*m);
  st.angular_momentum[0] = Vec3d(1e-6, 2e-6, -1e-6);
  const Vec3d w = cine::angular_velocity(*m, st, 0);
  // (The old 1e-9 trace regularisation gave w.x = 2.5e8 w.y.)
  EXPECT_LT(std::abs(w.x()), 1e-9 * std::abs(w.y())) << "momentum about an axis with no inertia must not spin it";
  EXPECT_NEAR(w.y(), 2e-6 / I(1, 1), 1e-9 * std::abs(2e-6 / I(1, 1)));
  EXPECT_NEAR(w.z(), -1e-6 / I(2, 2), 1e-9 * std::abs(1e-6 / I(2, 2)));
}

}  // namespace
