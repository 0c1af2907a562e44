// Each stage of a simulation step against its own contract (cine/physics/sim_stages.h).
#include <gtest/gtest.h>

#include <cmath>

#include "cine/physics/sim_stages.h"
#include "core/physics/physics_scenes.h"

namespace {

using cine::Vec3d;

// Two Gaussians of mass ~1 at (0,0,0) and (1,0,0), each its own cluster, one spring between them.
cine::PhysicsModel pair_model(cine::Integrator integ, bool restore = true) {
  cine::SplatScene s;
  s.resize(2, 0);
  for (int a = 0; a < 6; ++a) s.log_scales[a] = std::log(0.05f);
  s.positions[3] = 1.f;
  cine::ModelInputs in;
  in.per_gaussian = true;
  in.graph.mode = cine::GraphMode::global;
  in.physics.dt = 0.05;
  in.physics.integrator = integ;
  in.physics.stiffness = 4.0;
  in.physics.damping = 0.4;
  in.physics.coefficients = cine::CoefficientReading::absolute;  // k per Gaussian: the values below by hand
  in.physics.restore_orientation = restore;
  in.physics.mass.density = 1.0 / cine::confidence_ellipsoid_volume(0.05, 0.05, 0.05, 0.95);
  auto m = cine::build_physics_model(s, in);
  EXPECT_TRUE(m) << m.message();
  EXPECT_EQ(m->graph.edges.size(), 1u);
  return std::move(*m);
}

// Cluster 0 displaced and moving, cluster 1 at rest; both active.
cine::SimState pushed(const cine::PhysicsModel& m) {
  cine::SimState s = cine::rest_state(m);
  s.active.assign(2, 1);
  s.position[0] += Vec3d(-0.1, 0.02, 0);
  s.velocity[0] = Vec3d(0.3, 0, -0.2);
  return s;
}

TEST(SimStages, OtherEndOfAnEdge) {
  const cine::GraphEdge e{3, 7, 1.0};
  EXPECT_EQ(cine::other_end(e, 3), 7u);
  EXPECT_EQ(cine::other_end(e, 7), 3u);
}

TEST(SimStages, MovingClustersAreTheActiveUnpinnedOnes) {
  auto m = pair_model(cine::Integrator::implicit_euler);
  cine::SimState s = pushed(m);
  EXPECT_EQ(cine::moving_clusters(m, s), (std::vector<uint32_t>{0, 1}));
  m.pinned[0] = 1;
  EXPECT_EQ(cine::moving_clusters(m, s), (std::vector<uint32_t>{1}));
  s.active[1] = 0;
  EXPECT_TRUE(cine::moving_clusters(m, s).empty());
}

TEST(SimStages, ForcesAtRestAreZeroAndTheSpringPullsBack) {
  const auto m = pair_model(cine::Integrator::implicit_euler);
  cine::SimState s = cine::rest_state(m);
  s.active.assign(2, 1);
  for (const auto& e : cine::evaluate_moving(m, s, {0, 1}, 0.0)) {
    EXPECT_EQ(e.f_ext.norm() + e.f_rest_el.norm() + e.f_graph_el.norm() + e.f_graph_damp.norm(), 0.0);
    EXPECT_EQ(e.tau_rest_el.norm(), 0.0);
  }
  s = pushed(m);
  const auto ev = cine::evaluate_moving(m, s, {0, 1}, 0.0);
  // Stretched by 0.1 along x (and a little in y): the spring pulls 0 towards +x, 1 towards -x,
  // equal and opposite; the pull to rest acts on the displaced cluster only.
  EXPECT_GT(ev[0].f_graph_el.x(), 0.0);
  EXPECT_LT((ev[0].f_graph_el + ev[1].f_graph_el).norm(), 1e-15);
  EXPECT_NEAR(ev[0].f_rest_el.x(), 4.0 * 0.1, 1e-12);
  EXPECT_EQ(ev[1].f_rest_el.norm(), 0.0);
  // The batch is the per-cluster evaluation, in order.
  EXPECT_EQ(ev[1].f_graph_el, cine::evaluate_cluster(m, s, 1, 0.0).f_graph_el);
}

TEST(SimStages, ImplicitTranslationSolvesTheBackwardEulerSystem) {
  const auto m = pair_model(cine::Integrator::implicit_euler);
  const cine::SimState s = pushed(m);
  const std::vector<uint32_t> moving = {0, 1};
  const auto ev = cine::evaluate_moving(m, s, moving, 0.0);
  cine::SimState out = s;
  cine::solve_translation_implicit(m, s, moving, ev, out);
  // Residual of (M + h C + h^2 K) v' = M v + h f, K the spring's PSD Jacobian, assembled here
  // directly for the two bodies.
  const double h = m.h, n = 1.0;
  const Vec3d d = s.position[0] - s.position[1];
  const double len = d.norm();
  const Vec3d dir = d / len;
  const Eigen::Matrix3d P = dir * dir.transpose();
  const Eigen::Matrix3d Ke =
      m.edge_k[0] * (P + std::max(0.0, 1.0 - m.graph.edges[0].rest_length / len) * (Eigen::Matrix3d::Identity() - P));
  const Eigen::Matrix3d B = h * m.edge_zeta[0] * P + h * h * Ke;
  double worst = 0;
  for (int k = 0; k < 2; ++k) {
    const double M = m.bodies.mass[k];
    const Eigen::Matrix3d D = (M + h * m.zeta * n + h * h * m.k * n) * Eigen::Matrix3d::Identity() + B;
    const Vec3d rhs = M * s.velocity[k] + h * (ev[k].f_ext + ev[k].f_rest_el + ev[k].f_graph_el + ev[k].f_rest_damp_rot);
    const Vec3d res = D * out.velocity[k] - B * out.velocity[1 - k] - rhs;
    worst = std::max(worst, res.norm() / rhs.norm());
    EXPECT_EQ(out.position[k], s.position[k] + h * out.velocity[k]);
    EXPECT_EQ(out.velocity_change[k], out.velocity[k] - s.velocity[k]);
  }
  EXPECT_LT(worst, 1e-6);
}

TEST(SimStages, ImplicitRotationWithoutTorqueKeepsAngularMomentum) {
  const auto m = pair_model(cine::Integrator::implicit_euler, /*restore=*/false);
  cine::SimState s = cine::rest_state(m);
  s.active.assign(2, 1);
  const Vec3d w0(0.5, -1.0, 2.0);
  s.angular_momentum[0] = cine::world_inertia(m, s.rotation[0], 0) * w0;
  const auto ev = cine::evaluate_moving(m, s, {0}, 0.0);
  cine::SimState out = s;
  cine::solve_rotation_implicit(m, s, {0}, ev, out);
  EXPECT_LT((out.angular_momentum[0] - s.angular_momentum[0]).norm(), 1e-12 * s.angular_momentum[0].norm());
  EXPECT_NEAR(Eigen::AngleAxisd(out.rotation[0]).angle(), m.h * w0.norm(), 1e-9);
  EXPECT_EQ(out.rotation[1].coeffs(), s.rotation[1].coeffs());  // not in `moving`: untouched
}

TEST(SimStages, ExplicitEulerMovesWithTheOldVelocitySemiImplicitWithTheNew) {
  for (auto integ : {cine::Integrator::explicit_euler, cine::Integrator::semi_implicit_euler}) {
    const auto m = pair_model(integ);
    const cine::SimState s = pushed(m);
    const auto ev = cine::evaluate_moving(m, s, {0, 1}, 0.0);
    cine::SimState out = s;
    cine::integrate_explicit(m, s, {0, 1}, ev, out);
    const Vec3d F = ev[0].f_ext + ev[0].f_rest_el + ev[0].f_rest_damp_lin + ev[0].f_rest_damp_rot + ev[0].f_graph_el +
                    ev[0].f_graph_damp;
    EXPECT_EQ(out.velocity[0], s.velocity[0] + (m.h / m.bodies.mass[0]) * F);
    const Vec3d v = integ == cine::Integrator::explicit_euler ? s.velocity[0] : out.velocity[0];
    EXPECT_EQ(out.position[0], s.position[0] + m.h * v) << cine::integrator_name(integ);
  }
}

TEST(SimStages, GuardRejectsANonFiniteStateAndARunawayEnergy) {
  const auto m = pair_model(cine::Integrator::semi_implicit_euler);
  cine::SimState out = pushed(m);
  out.step = 7;
  EXPECT_TRUE(cine::check_step(m, out, {0, 1}));
  cine::SimState bad = out;
  bad.velocity[1].y() = std::nan("");
  auto st = cine::check_step(m, bad, {0, 1});
  ASSERT_FALSE(st);
  EXPECT_NE(st.message().find("diverged at step 7"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("cluster 1 has a non-finite state"), std::string::npos) << st.message();
  EXPECT_TRUE(cine::check_step(m, bad, {0}));  // only the moving clusters are checked
  bad = out;
  bad.velocity[0] = Vec3d(1e6, 0, 0);
  st = cine::check_step(m, bad, {0, 1});
  ASSERT_FALSE(st);
  EXPECT_NE(st.message().find("exceeds the runaway bound"), std::string::npos) << st.message();
}

TEST(SimStages, AFrozenNeighbourWakesWhenTheSpringPullsItMeasurably) {
  auto m = pair_model(cine::Integrator::implicit_euler);
  cine::SimState out = pushed(m);
  out.active[1] = 0;
  m.params.wake_threshold = 1e-6;
  cine::wake_neighbours(m, {0}, out);
  EXPECT_EQ(out.active[1], 1);
  out.active[1] = 0;
  m.params.wake_threshold = 1e3;  // a pull of ~0.05 scene units does not reach 1000 x the extent
  cine::wake_neighbours(m, {0}, out);
  EXPECT_EQ(out.active[1], 0);
  out.active[1] = 0;
  m.params.wake_threshold = 1e-6;
  m.pinned[1] = 1;  // pinned clusters never wake
  cine::wake_neighbours(m, {0}, out);
  EXPECT_EQ(out.active[1], 0);
}

}  // namespace
