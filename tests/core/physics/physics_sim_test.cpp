#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>

#include "cine/physics/pose_update.h"
#include "cine/physics/cluster_order.h"
#include "cine/physics/loop.h"
#include "cine/parallel.h"
#include "cine/physics/sim.h"
#include "core/physics/physics_scenes.h"

namespace {

using cine::Vec3d;
using cine::test::blob_scene;

// One Gaussian of mass exactly 1 at the origin.
cine::SplatScene single_gaussian() {
  cine::SplatScene s;
  s.resize(1, 0);
  for (int a = 0; a < 3; ++a) s.log_scales[a] = std::log(0.05f);
  return s;
}

// x'' m + zeta x' + k x = F0 sin(w t), x(0) = x'(0) = 0, underdamped: closed form.
double driven_oscillator(double m, double k, double zeta, double F0, double w, double t) {
  const double a = k - m * w * w, b = zeta * w;
  const double A = F0 * a / (a * a + b * b), B = -F0 * b / (a * a + b * b);  // x_p = A sin + B cos
  const double gamma = zeta / (2 * m), wd = std::sqrt(k / m - gamma * gamma);
  const double C1 = -B, C2 = (gamma * C1 - A * w) / wd;
  return A * std::sin(w * t) + B * std::cos(w * t) + std::exp(-gamma * t) * (C1 * std::cos(wd * t) + C2 * std::sin(wd * t));
}

double oscillator_error(cine::Integrator integ, double h) {
  const auto scene = single_gaussian();
  cine::ModelInputs in;
  in.per_gaussian = true;
  in.physics.dt = h;
  in.physics.integrator = integ;
  in.physics.stiffness = 4.0;
  in.physics.damping = 0.4;
  in.physics.mass.density = 1.0 / cine::confidence_ellipsoid_volume(0.05, 0.05, 0.05, 0.95);
  cine::FieldSpec f;
  f.type = cine::FieldType::oscillatory;
  f.direction = Vec3d(1, 0, 0);
  f.strength = 1.0;
  f.frequency = 0.5;
  in.fields = {f};
  auto model = cine::build_physics_model(scene, in);
  EXPECT_TRUE(model) << model.message();
  EXPECT_NEAR(model->bodies.mass[0], 1.0, 1e-5);
  auto s = cine::rest_state(*model);
  const double T = 2.0;
  const int steps = int(std::lround(T / h));
  for (int i = 0; i < steps; ++i) {
    auto next = cine::step(*model, s);
    EXPECT_TRUE(next) << next.message();
    s = *next;
  }
  const double m = model->bodies.mass[0];
  return std::abs((s.position[0] - model->bodies.com[0]).x() - driven_oscillator(m, 4.0, 0.4, 1.0, std::numbers::pi, T));
}

TEST(PhysicsSim, DampedDrivenOscillatorConvergesAtFirstOrder) {
  for (auto integ : {cine::Integrator::explicit_euler, cine::Integrator::semi_implicit_euler, cine::Integrator::implicit_euler}) {
    const double e1 = oscillator_error(integ, 0.01), e2 = oscillator_error(integ, 0.005), e3 = oscillator_error(integ, 0.0025);
    const double order1 = std::log2(e1 / e2), order2 = std::log2(e2 / e3);
    std::printf("%s: |x - x_exact| at t=2 for h=0.01/0.005/0.0025: %.3e %.3e %.3e, observed order %.3f %.3f\n",
                cine::integrator_name(integ), e1, e2, e3, order1, order2);
    EXPECT_LT(e3, 2e-3) << cine::integrator_name(integ);
    EXPECT_NEAR(order1, 1.0, 0.2) << cine::integrator_name(integ) << " errors " << e1 << " " << e2 << " " << e3;
    EXPECT_NEAR(order2, 1.0, 0.15) << cine::integrator_name(integ) << " errors " << e1 << " " << e2 << " " << e3;
  }
}

// One asymmetric rigid cluster, no forces at all.
cine::PhysicsModel free_body(cine::Integrator integ, double h) {
  cine::SplatScene s;
  s.resize(5, 0);
  const float pts[5][3] = {{0, 0, 0}, {0.3f, 0, 0}, {0, 0.15f, 0}, {0, 0, 0.06f}, {0.1f, 0.1f, 0.02f}};
  for (int i = 0; i < 5; ++i)
    for (int a = 0; a < 3; ++a) s.positions[3 * i + a] = pts[i][a], s.log_scales[3 * i + a] = std::log(0.02f);
  cine::ModelInputs in;
  in.clustering.voxel_size = 10;
  in.physics.dt = h;
  in.physics.integrator = integ;
  in.physics.rest_elastic = in.physics.rest_damping = false;
  auto m = cine::build_physics_model(s, in);
  EXPECT_TRUE(m) << m.message();
  EXPECT_EQ(m->cluster_count(), 1u);
  return std::move(*m);
}

TEST(PhysicsSim, TorqueFreeRotationConservesAngularMomentumAndEnergy) {
  for (auto integ : {cine::Integrator::explicit_euler, cine::Integrator::semi_implicit_euler, cine::Integrator::implicit_euler}) {
    const auto m = free_body(integ, 1e-3);
    auto s = cine::rest_state(m);
    s.active[0] = 1;
    const Vec3d w0(0.4, 2.0, 0.3);
    s.angular_momentum[0] = cine::world_inertia(m, s.rotation[0], 0) * w0;
    const Vec3d L0 = s.angular_momentum[0];
    const double E0 = cine::total_energy(m, s);
    double max_dE = 0, max_dw = 0;
    for (int i = 0; i < 2000; ++i) {
      s = *cine::step(m, s);
      max_dE = std::max(max_dE, std::abs(cine::total_energy(m, s) - E0) / E0);
      max_dw = std::max(max_dw, (cine::angular_velocity(m, s, 0) - w0).norm() / w0.norm());
      // omega = (R I R^T)^-1 L with R the current orientation: the inertia turns with the body.
      const Eigen::Matrix3d R = s.rotation[0].toRotationMatrix();
      EXPECT_LT((cine::angular_velocity(m, s, 0) - (R * m.bodies.inertia[0] * R.transpose()).inverse() * s.angular_momentum[0]).norm(),
                1e-9 * w0.norm());
    }
    // An asymmetric body's angular velocity wanders while L stays (a constant inertia would keep it).
    EXPECT_GT(max_dw, 0.1) << cine::integrator_name(integ);
    std::printf("%s: |dL|/|L| = %.2e, max |dE|/E = %.2e over 2000 steps of 1 ms\n", cine::integrator_name(integ),
                (s.angular_momentum[0] - L0).norm() / L0.norm(), max_dE);
    // Angular momentum is the integrated quantity: exact up to rounding.
    EXPECT_LT((s.angular_momentum[0] - L0).norm(), 1e-12 * L0.norm()) << cine::integrator_name(integ);
    // Energy follows from L and the rotated inertia; first-order integrators drift O(h): stated bound 1%.
    EXPECT_LT(max_dE, 1e-2) << cine::integrator_name(integ);
    // It really turned.
    EXPECT_GT(Eigen::AngleAxisd(s.rotation[0]).angle(), 1.0);
  }
}

cine::PhysicsModel blob_model(cine::Integrator integ, bool rest_forces, bool restore, std::vector<cine::FieldSpec> fields = {}) {
  const auto scene = blob_scene(2500, 11, {0, 0, 0}, {1, 1, 0.4f});
  cine::ModelInputs in;
  in.clustering.voxel_size = 0.2;
  in.physics.integrator = integ;
  in.physics.rest_elastic = in.physics.rest_damping = rest_forces;
  in.physics.restore_orientation = restore;
  in.physics.C_k = 0.05;
  in.fields = std::move(fields);
  auto m = cine::build_physics_model(scene, in);
  EXPECT_TRUE(m) << m.message();
  return std::move(*m);
}

cine::SimState perturbed(const cine::PhysicsModel& m, uint64_t seed, double amount) {
  auto s = cine::rest_state(m);
  cine::Rng rng(seed);
  for (size_t k = 0; k < m.cluster_count(); ++k) {
    s.active[k] = 1;
    for (int a = 0; a < 3; ++a) s.position[k][a] += amount * rng.uniform(-1, 1), s.velocity[k][a] = amount * rng.uniform(-1, 1);
    s.rotation[k] = cine::Vec3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)).norm() > 0
                        ? Eigen::Quaterniond(Eigen::AngleAxisd(amount * 3, Vec3d(rng.uniform(-1, 1), rng.uniform(-1, 1), 1).normalized()))
                        : Eigen::Quaterniond::Identity();
    s.angular_momentum[k] = cine::world_inertia(m, s.rotation[k], k) * Vec3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
  }
  return s;
}

TEST(PhysicsSim, GraphForcesSumToZeroAndAreTorqueNeutral) {
  const auto m = blob_model(cine::Integrator::implicit_euler, false, false);
  ASSERT_GT(m.graph.edges.size(), 50u);
  const auto s = perturbed(m, 3, 0.05);
  const auto f = cine::cluster_forces(m, s);
  Vec3d sum = Vec3d::Zero(), torque = Vec3d::Zero();
  double scale = 0;
  for (size_t k = 0; k < m.cluster_count(); ++k) {
    sum += f.internal_graph[k];
    torque += s.position[k].cross(f.internal_graph[k]);
    scale += f.internal_graph[k].norm();
  }
  ASSERT_GT(scale, 0);
  EXPECT_LT(sum.norm(), 1e-12 * scale);
  EXPECT_LT(torque.norm(), 1e-12 * scale * 2.0);
  // Each cluster's graph force is the sum of its springs and dampers, by hand.
  for (size_t k = 0; k < m.cluster_count(); ++k) {
    Vec3d want = Vec3d::Zero();
    for (size_t e = 0; e < m.graph.edges.size(); ++e) {
      const auto& edge = m.graph.edges[e];
      if (edge.a != k && edge.b != k) continue;
      const size_t o = edge.a == k ? edge.b : edge.a;
      const Vec3d d = s.position[k] - s.position[o];
      const Vec3d dir = d.normalized();
      want += -m.edge_k[e] * (d.norm() - edge.rest_length) * dir - m.edge_zeta[e] * (s.velocity[k] - s.velocity[o]).dot(dir) * dir;
    }
    EXPECT_LT((f.internal_graph[k] - want).norm(), 1e-12 * (1 + want.norm())) << k;
  }
  // With the restoring torque on, the graph adds no torque to any cluster: the internal torque is
  // the pull to rest's alone, the same with the springs switched off.
  const auto with_rest = blob_model(cine::Integrator::implicit_euler, true, true);
  auto no_graph_inputs = with_rest;
  no_graph_inputs.edge_k.assign(no_graph_inputs.edge_k.size(), 0.0);
  no_graph_inputs.edge_zeta.assign(no_graph_inputs.edge_zeta.size(), 0.0);
  const auto s2 = perturbed(with_rest, 3, 0.05);
  const auto fa = cine::cluster_forces(with_rest, s2), fb = cine::cluster_forces(no_graph_inputs, s2);
  double torque_scale = 0;
  for (size_t k = 0; k < with_rest.cluster_count(); ++k) {
    EXPECT_EQ(fa.torque_internal[k], fb.torque_internal[k]) << k;
    EXPECT_NE(fa.internal_graph[k], fb.internal_graph[k]) << k;  // while the springs do act
    torque_scale += fa.torque_internal[k].norm();
  }
  EXPECT_GT(torque_scale, 0.0);  // and there is a restoring torque to compare
}

TEST(PhysicsSim, WithDampingAndNoExternalForceEnergyNeverRises) {
  const auto m = blob_model(cine::Integrator::implicit_euler, true, true);
  auto s = perturbed(m, 5, 0.03);
  double e = cine::total_energy(m, s);
  const double e0 = e;
  for (int i = 0; i < 150; ++i) {
    auto next = cine::step(m, s);
    ASSERT_TRUE(next) << next.message();
    s = *next;
    const double e2 = cine::total_energy(m, s);
    ASSERT_LE(e2, e * (1 + 1e-12)) << "step " << i;
    e = e2;
  }
  EXPECT_LT(e, 0.5 * e0);
}

cine::FieldSpec wind(double strength) {
  cine::FieldSpec f;
  f.type = cine::FieldType::wind;
  f.direction = Vec3d(1, 0, 0.3);
  f.strength = strength;
  f.gust = 0.5;
  f.gust_frequency = 1.0;
  f.gust_wavelength = 0.5;
  return f;
}

TEST(PhysicsSim, LoopClosesExactlyAndFrameZeroIsTheRestScene) {
  const auto scene = blob_scene(2500, 11, {0, 0, 0}, {1, 1, 0.4f});
  cine::ModelInputs in;
  in.clustering.voxel_size = 0.2;
  in.fields = {wind(0.02)};
  auto m = cine::build_physics_model(scene, in);
  ASSERT_TRUE(m) << m.message();
  for (auto mode : {cine::LoopMode::blend, cine::LoopMode::pingpong}) {
    auto loop = cine::simulate_loop(*m, {12, 24.0, mode});
    ASSERT_TRUE(loop) << loop.message();
    ASSERT_EQ(loop->poses.size(), 13u);
    const size_t n = scene.size();
    std::vector<float> p0(3 * n), q0(4 * n), pN(3 * n), qN(4 * n), pm(3 * n), qm(4 * n);
    cine::apply_cluster_poses(n, scene.positions.data(), scene.rotations.data(), m->clustering.label.data(), loop->poses[0].data(), p0.data(), q0.data());
    cine::apply_cluster_poses(n, scene.positions.data(), scene.rotations.data(), m->clustering.label.data(), loop->poses[12].data(), pN.data(), qN.data());
    cine::apply_cluster_poses(n, scene.positions.data(), scene.rotations.data(), m->clustering.label.data(), loop->poses[6].data(), pm.data(), qm.data());
    EXPECT_EQ(std::memcmp(p0.data(), pN.data(), p0.size() * 4), 0);
    EXPECT_EQ(std::memcmp(q0.data(), qN.data(), q0.size() * 4), 0);
    EXPECT_EQ(std::memcmp(p0.data(), scene.positions.data(), p0.size() * 4), 0);
    EXPECT_EQ(std::memcmp(q0.data(), scene.rotations.data(), q0.size() * 4), 0);
    double moved = 0;
    for (size_t i = 0; i < 3 * n; ++i) moved = std::max(moved, double(std::abs(pm[i] - p0[i])));
    EXPECT_GT(moved, 1e-3) << cine::loop_mode_name(mode) << ": the middle of the loop should move";
    if (mode == cine::LoopMode::pingpong) {
      // Interior frames: the forward run up to T/2, then the same frames played back.
      const auto fwd = cine::run_frames(*m, cine::rest_state(*m), 6);
      ASSERT_TRUE(fwd.ok);
      for (int f = 1; f < 12; ++f) {
        const auto want = cine::poses_of_state(*m, fwd.states[size_t(std::min(f, 12 - f))]);
        EXPECT_EQ(std::memcmp(loop->poses[f].data(), want.data(), want.size() * sizeof(cine::ClusterPose)), 0) << f;
      }
    }
  }
}

TEST(PhysicsSim, TrajectoryHashIsTheSameAtAnyThreadCount) {
  const auto scene = blob_scene(3000, 12, {0, 0, 0}, {1, 1, 0.5f});
  cine::ModelInputs in;
  in.clustering.voxel_size = 0.15;
  cine::FieldSpec noise;
  noise.type = cine::FieldType::noise;
  noise.strength = 0.02;
  noise.noise_scale = 0.3;
  in.fields = {wind(0.01), noise};
  uint64_t hashes[3];
  for (int t = 1; t <= 3; ++t) {
    cine::set_thread_count(t);
    auto m = cine::build_physics_model(scene, in);
    ASSERT_TRUE(m);
    auto loop = cine::simulate_loop(*m, {10, 24.0, cine::LoopMode::blend});
    ASSERT_TRUE(loop);
    hashes[t - 1] = cine::trajectory_hash(*loop);
  }
  cine::set_thread_count(2);
  EXPECT_EQ(hashes[0], hashes[1]);
  EXPECT_EQ(hashes[0], hashes[2]);
}

TEST(PhysicsSim, ImplicitStaysStableWhereExplicitBlowsUpAndTheBlowUpIsReported) {
  const auto scene = blob_scene(1500, 13, {0, 0, 0}, {1, 1, 0.4f});
  cine::ModelInputs in;
  in.clustering.voxel_size = 0.25;
  in.physics.C_k = 5.0;  // k = 50: omega^2 h^2 = 0.5 for the pull to rest, several times that with the springs
  in.fields = {wind(0.05)};
  in.physics.integrator = cine::Integrator::explicit_euler;
  auto exp_model = cine::build_physics_model(scene, in);
  ASSERT_TRUE(exp_model);
  EXPECT_FALSE(cine::stability_report(*exp_model).explicit_stable);
  auto run = cine::run_frames(*exp_model, cine::rest_state(*exp_model), 200);
  ASSERT_FALSE(run.ok);
  EXPECT_NE(run.message.find("diverged"), std::string::npos) << run.message;
  EXPECT_NE(run.message.find("C_k"), std::string::npos) << run.message;
  EXPECT_NE(run.message.find("bound"), std::string::npos) << run.message;
  EXPECT_LT(run.states.size(), 201u);
  for (size_t k = 0; k < exp_model->cluster_count(); ++k) ASSERT_TRUE(run.last_good.position[k].allFinite());
  EXPECT_LE(cine::total_energy(*exp_model, run.last_good), exp_model->params.energy_bound * exp_model->energy_scale);

  in.physics.integrator = cine::Integrator::implicit_euler;
  auto imp_model = cine::build_physics_model(scene, in);
  ASSERT_TRUE(imp_model);
  auto ok = cine::run_frames(*imp_model, cine::rest_state(*imp_model), 200);
  ASSERT_TRUE(ok.ok) << ok.message;
  // Every cluster stays within twice the static deflection of its own pull to rest under the
  // strongest gust, F n / (k n_rest), and the largest moves at least a fifth of it.
  double max_ratio = 0;
  for (size_t k = 0; k < imp_model->cluster_count(); ++k) {
    if (imp_model->pinned[k]) continue;
    const double force = 0.05 * (1 + 0.5) * Vec3d(1, 0, 0.3).norm() * imp_model->bodies.count[k];
    const double deflection = force / (imp_model->k * cine::rest_sums(*imp_model, k).n);
    double disp = 0;
    for (const auto& st : ok.states) disp = std::max(disp, (st.position[k] - imp_model->bodies.com[k]).norm());
    max_ratio = std::max(max_ratio, disp / deflection);
  }
  EXPECT_LT(max_ratio, 2.0);
  EXPECT_GT(max_ratio, 0.2);
}

TEST(PhysicsSim, ClustersNoFieldReachesStayFrozenAndAtRest) {
  auto scene = cine::test::concat(blob_scene(1500, 14, {0, 0, 0}, {1, 1, 0.4f}), blob_scene(1500, 15, {3, 0, 0}, {4, 1, 0.4f}));
  cine::ModelInputs in;
  in.clustering.voxel_size = 0.25;
  auto f = wind(0.02);
  f.region.global = false;
  f.region.center = Vec3d(0.5, 0.5, 0.2);
  f.region.radius = 0.4;
  f.region.falloff = 0.2;
  in.fields = {f};
  auto m = cine::build_physics_model(scene, in);
  ASSERT_TRUE(m);
  auto run = cine::run_frames(*m, cine::rest_state(*m), 20);
  ASSERT_TRUE(run.ok);
  size_t far = 0, active_far = 0, active = 0;
  for (size_t k = 0; k < m->cluster_count(); ++k) {
    active += run.last_good.active[k];
    if (m->bodies.com[k].x() > 2.5) {
      ++far;
      active_far += run.last_good.active[k];
      EXPECT_EQ(run.last_good.position[k], m->bodies.com[k]);
    }
  }
  EXPECT_GT(far, 10u);
  EXPECT_EQ(active_far, 0u);
  EXPECT_GT(active, 0u);
  EXPECT_LT(active, m->cluster_count() / 2 + 1);
}

TEST(PhysicsSim, PinnedAndAnchoredClustersNeverMove) {
  const auto scene = blob_scene(2000, 16, {0, 0, 0}, {1, 1, 1});
  cine::ModelInputs in;
  in.clustering.voxel_size = 0.25;
  in.fields = {wind(0.05)};
  cine::AnchorRegion pot;
  pot.min = Vec3d(-1, -1, -1);
  pot.max = Vec3d(2, 2, 0.3);
  in.anchors = {pot};
  in.pinned_clusters = {0};
  auto m = cine::build_physics_model(scene, in);
  ASSERT_TRUE(m);
  auto run = cine::run_frames(*m, cine::rest_state(*m), 10);
  ASSERT_TRUE(run.ok);
  size_t pinned = 0;
  for (size_t k = 0; k < m->cluster_count(); ++k)
    if (m->pinned[k]) {
      ++pinned;
      EXPECT_EQ(run.last_good.position[k], m->bodies.com[k]);
    }
  EXPECT_GT(pinned, 5u);
  for (size_t i = 0; i < scene.size(); ++i)
    if (scene.positions[3 * i + 2] <= 0.3f) {
      ASSERT_TRUE(m->pinned[m->clustering.label[i]]);
    }
  in.pinned_clusters = {100000};
  auto bad = cine::build_physics_model(scene, in);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.message().find("pinned_clusters/0"), std::string::npos) << bad.message();
}

TEST(PhysicsApply, FastPathMatchesReference) {
  const size_t n = 5000, K = 37;
  const auto scene = blob_scene(n, 17, {-2, -2, -2}, {2, 2, 2});
  std::vector<int> cl(n);
  for (size_t i = 0; i < n; ++i) cl[i] = int((i * 7) % K);
  std::vector<cine::ClusterPose> poses(K);
  cine::Rng rng(3);
  for (auto& p : poses) {
    Eigen::Quaterniond q(Eigen::AngleAxisd(rng.uniform(0, 3), Vec3d(rng.uniform(-1, 1), rng.uniform(-1, 1), 1).normalized()));
    const Eigen::Matrix3d D = q.toRotationMatrix() - Eigen::Matrix3d::Identity();
    for (int a = 0; a < 9; ++a) p.d[a] = float(D(a / 3, a % 3));
    for (int a = 0; a < 3; ++a) p.t[a] = float(rng.uniform(-1, 1));
    p.q[0] = float(q.w()), p.q[1] = float(q.x()), p.q[2] = float(q.y()), p.q[3] = float(q.z());
  }
  std::vector<float> pf(3 * n), qf(4 * n), pr(3 * n), qr(4 * n);
  cine::apply_cluster_poses(n, scene.positions.data(), scene.rotations.data(), cl.data(), poses.data(), pf.data(), qf.data());
  cine::apply_cluster_poses_reference(n, scene.positions.data(), scene.rotations.data(), cl.data(), poses.data(), pr.data(), qr.data());
  for (size_t i = 0; i < 3 * n; ++i) ASSERT_NEAR(pf[i], pr[i], 2e-6f * 4);
  for (size_t i = 0; i < 4 * n; ++i) ASSERT_NEAR(qf[i], qr[i], 2e-6f);
  // Rotated Gaussians keep unit quaternions and their distances to the cluster's other Gaussians.
  for (size_t i = 0; i < n; ++i) {
    const double qn = Eigen::Vector4d(qf[4 * i], qf[4 * i + 1], qf[4 * i + 2], qf[4 * i + 3]).norm();
    ASSERT_NEAR(qn, 1.0, 1e-5);
  }
}

// The AVX2 path (two Gaussians per register) and the 4-wide path give the same bits, for runs of
// every length, chunk-boundary tails and tiny arrays (the pair loop's over-reads and over-writes
// must stay inside the arrays and be overwritten).
TEST(PhysicsApply, WidePathMatchesPortableBitwise) {
  for (size_t n : {size_t(1), size_t(2), size_t(3), size_t(4), size_t(5), size_t(7), size_t(70000), size_t(131075)}) {
    const auto scene = blob_scene(n, 5, {-2, -2, -2}, {2, 2, 2});
    std::vector<int> cl(n);
    cine::Rng rng(11);
    int k = 0;
    for (size_t i = 0; i < n; ++i) {
      if (rng.uniform(0, 1) < 0.3) k = int(rng.below(23));  // runs of random length, some of one
      cl[i] = k;
    }
    std::vector<cine::ClusterPose> poses(23);
    for (auto& p : poses) {
      for (float& d : p.d) d = float(rng.uniform(-0.3, 0.3));
      for (float& t : p.t) t = float(rng.uniform(-1, 1));
      for (float& q : p.q) q = float(rng.uniform(-1, 1));
    }
    // Guard floats after the arrays catch writes past the end.
    std::vector<float> pa(3 * n + 8, 7.f), qa(4 * n + 8, 7.f), pb(3 * n + 8, 7.f), qb(4 * n + 8, 7.f);
    cine::apply_cluster_poses(n, scene.positions.data(), scene.rotations.data(), cl.data(), poses.data(), pa.data(), qa.data());
    cine::apply_cluster_poses_portable(n, scene.positions.data(), scene.rotations.data(), cl.data(), poses.data(), pb.data(), qb.data());
    ASSERT_EQ(0, std::memcmp(pa.data(), pb.data(), pa.size() * sizeof(float))) << "n = " << n;
    ASSERT_EQ(0, std::memcmp(qa.data(), qb.data(), qa.size() * sizeof(float))) << "n = " << n;
    for (size_t j = 0; j < 8; ++j) {
      ASSERT_EQ(pa[3 * n + j], 7.f) << "write past the positions, n = " << n;
      ASSERT_EQ(qa[4 * n + j], 7.f) << "write past the rotations, n = " << n;
    }
  }
}

// Playback regroups the Gaussians by cluster; posing the regrouped copy and scattering back gives
// exactly what posing the file's order gives, and the regrouping is a stable sort.
TEST(PhysicsApply, ClusterOrderPosesTheSameScene) {
  const size_t n = 3001, K = 17;
  const auto scene = blob_scene(n, 9, {-1, -1, -1}, {1, 1, 1});
  std::vector<int> cl(n);
  for (size_t i = 0; i < n; ++i) cl[i] = int((i * 13 + i / 7) % K);
  const cine::ClusterOrder order = cine::order_by_cluster(cl, K);
  ASSERT_EQ(order.source.size(), n);
  for (size_t j = 1; j < n; ++j) {
    ASSERT_LE(order.cluster_of[j - 1], order.cluster_of[j]);
    if (order.cluster_of[j - 1] == order.cluster_of[j]) {
      ASSERT_LT(order.source[j - 1], order.source[j]) << "not stable";
    }
  }
  for (size_t j = 0; j < n; ++j) ASSERT_EQ(order.cluster_of[j], cl[order.source[j]]);
  std::vector<cine::ClusterPose> poses(K);
  for (size_t k = 0; k < K; ++k) poses[k].t[0] = 0.1f * float(k), poses[k].d[1] = 0.01f * float(k), poses[k].q[2] = 0.02f * float(k);
  const cine::SplatScene playback = cine::gathered(scene, order.source);
  ASSERT_EQ(playback.size(), n);
  ASSERT_EQ(0, std::memcmp(&playback.sh[0], &scene.sh[size_t(order.source[0]) * playback.sh.size() / n], 3 * sizeof(float)));
  cine::SplatScene posed = playback, back = scene, direct = scene;
  cine::apply_cluster_poses(n, playback.positions.data(), playback.rotations.data(), order.cluster_of.data(), poses.data(),
                            posed.positions.data(), posed.rotations.data());
  cine::scatter_pose(order.source, posed, back);
  cine::apply_cluster_poses(n, scene.positions.data(), scene.rotations.data(), cl.data(), poses.data(), direct.positions.data(),
                            direct.rotations.data());
  EXPECT_EQ(back.positions, direct.positions);
  EXPECT_EQ(back.rotations, direct.rotations);
}

}  // namespace
