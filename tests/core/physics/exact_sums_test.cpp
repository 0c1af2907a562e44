// Value checks of the cluster sums against the per-Gaussian sums they stand for (issue 11 §3, §5):
// the closed-form pull to rest on a multi-Gaussian cluster (both coefficient readings), an inertia
// tensor with off-diagonal terms, the kNN graph keeping every qualifying edge, sigma points against
// per-Gaussian force sums where the field is linear, and the per-Gaussian fallback where it is not.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "cine/parallel.h"
#include "cine/physics/force_sums.h"
#include "cine/physics/graph.h"
#include "cine/physics/sim.h"
#include "cine/physics/sim_stages.h"
#include "physics_scenes.h"

namespace {

using cine::Vec3d;
using Mat3 = Eigen::Matrix3d;

// One cluster of n Gaussians of unequal sizes (so unequal masses) in a tilted slab.
cine::SplatScene slab(size_t n, uint64_t seed) {
  auto s = cine::test::blob_scene(n, seed, {0.f, 0.f, 0.f}, {0.3f, 0.1f, 0.05f}, -3.5f);
  const Eigen::Matrix3f tilt = (Eigen::AngleAxisf(0.6f, Eigen::Vector3f(1, 2, 3).normalized())).toRotationMatrix();
  for (size_t i = 0; i < n; ++i) {
    Eigen::Map<Eigen::Vector3f> p(&s.positions[3 * i]);
    p = tilt * p + Eigen::Vector3f(0.5f, 0.5f, 0.5f);
    s.log_scales[3 * i] += float(i % 5) * 0.3f;  // masses differ by up to e^(3 * 1.2) ~ 36x
  }
  return s;
}

cine::ModelInputs one_cluster() {
  cine::ModelInputs in;
  in.clustering.voxel_size = 5.0;
  in.clustering.min_cluster_size = 1;
  in.physics.active_set = false;
  in.physics.stiffness = 0.7;
  in.physics.damping = 0.3;
  return in;
}

TEST(ExactSums, PullToRestClosedFormMatchesPerGaussianSumsInBothReadings) {
  const auto scene = slab(40, 3);
  for (auto reading : {cine::CoefficientReading::absolute, cine::CoefficientReading::per_mass}) {
    auto in = one_cluster();
    in.physics.coefficients = reading;
    auto m = cine::build_physics_model(scene, in);
    ASSERT_TRUE(m) << m.message();
    ASSERT_EQ(m->cluster_count(), 1u);
    auto s = cine::rest_state(*m);
    s.position[0] += Vec3d(0.02, -0.01, 0.03);
    s.velocity[0] = Vec3d(0.1, 0.2, -0.05);
    s.rotation[0] = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Vec3d(1, -1, 2).normalized()));
    s.angular_momentum[0] = cine::world_inertia(*m, s.rotation[0], 0) * Vec3d(0.4, -0.2, 0.7);
    const Vec3d omega = cine::angular_velocity(*m, s, 0);
    const auto f = cine::cluster_forces(*m, s);
    // Per Gaussian: p = x + R r0, v_i = v + omega x R r0, F_i = -w (k (p - p0) + zeta v_i),
    // w = 1 (absolute) or m_i (per_mass); torque about the moving centre.
    const auto masses = cine::gaussian_masses(scene, in.physics.mass);
    const Mat3 R = s.rotation[0].toRotationMatrix();
    Vec3d F = Vec3d::Zero(), tau = Vec3d::Zero();
    double scale_f = 0, scale_tau = 0;
    for (size_t i = 0; i < scene.size(); ++i) {
      const Vec3d p0 = scene.position(i).cast<double>();
      const Vec3d r0 = p0 - m->bodies.com[0];
      const Vec3d r = R * r0;
      const Vec3d vi = s.velocity[0] + omega.cross(r);
      const double w = reading == cine::CoefficientReading::per_mass ? masses[i] : 1.0;
      const Vec3d Fi = -w * (0.7 * (s.position[0] + r - p0) + 0.3 * vi);
      F += Fi, tau += r.cross(Fi);
      scale_f += Fi.norm(), scale_tau += r.norm() * Fi.norm();
    }
    EXPECT_LT((f.internal_rest[0] - F).norm(), 1e-9 * scale_f) << int(reading);
    EXPECT_LT((f.torque_internal[0] - tau).norm(), 1e-9 * scale_tau) << int(reading);
    EXPECT_GT(tau.norm(), 0.05 * scale_tau);  // a torque the check can get wrong
  }
}

TEST(ExactSums, PerMassReadingMakesThePullToRestScaleWithMass) {
  const auto scene = slab(40, 3);
  auto in = one_cluster();
  in.physics.stiffness = -1, in.physics.damping = -1;  // eq. 24 at the paper's defaults: k = zeta = 0.1
  in.physics.coefficients = cine::CoefficientReading::per_mass;
  in.graph.k = 0;
  auto m = cine::build_physics_model(scene, in);
  ASSERT_TRUE(m) << m.message();
  // omega^2 = k, gamma = zeta whatever the mass: explicit Euler's radius at omega h = 0.1 * sqrt(0.1)... stable.
  const auto rep = cine::stability_report(*m);
  EXPECT_NEAR(rep.omega_h, std::sqrt(0.1) * 0.1, 1e-9);
  EXPECT_NEAR(rep.gamma, 0.1, 1e-9);
  EXPECT_TRUE(rep.explicit_stable);
  in.physics.coefficients = cine::CoefficientReading::absolute;
  auto a = cine::build_physics_model(scene, in);
  ASSERT_TRUE(a) << a.message();
  // Absolute: omega^2 = k n / M, with masses of ~1e-2 at rho = 1000: unstable for explicit Euler.
  EXPECT_NEAR(cine::stability_report(*a).gamma, 0.1 * 40 / a->bodies.mass[0], 1e-9 * 0.1 * 40 / a->bodies.mass[0]);
}

TEST(ExactSums, InertiaTensorWithOffDiagonalTerms) {
  const auto scene = slab(30, 8);
  const auto masses = cine::gaussian_masses(scene, {1000, 0.95});
  auto c = cine::singleton_clustering(scene.size());
  c.cluster_count = 1;
  c.label.assign(scene.size(), 0);
  c.member_start = {0, uint32_t(scene.size())};
  for (size_t i = 0; i < scene.size(); ++i) c.members[i] = uint32_t(i);
  const auto b = cine::cluster_bodies(scene, masses, c, 0.95, false);
  double M = 0;
  Vec3d mp = Vec3d::Zero();
  for (size_t i = 0; i < scene.size(); ++i) M += masses[i], mp += masses[i] * scene.position(i).cast<double>();
  const Vec3d com = mp / M;
  Mat3 I = Mat3::Zero();
  for (size_t i = 0; i < scene.size(); ++i) {
    const Vec3d r = scene.position(i).cast<double>() - com;
    I += masses[i] * (r.squaredNorm() * Mat3::Identity() - r * r.transpose());
  }
  // The tilted slab's inertia is far from diagonal; every entry must match.
  EXPECT_GT(std::abs(I(0, 1)) + std::abs(I(0, 2)) + std::abs(I(1, 2)), 0.1 * I.trace());
  EXPECT_LT((b.inertia[0] - I).norm(), 1e-9 * I.norm());
  EXPECT_LT((b.mass_offset_moment[0] - (0.5 * I.trace() * Mat3::Identity() - I)).norm(), 1e-9 * I.norm());
}

TEST(ExactSums, KnnGraphKeepsEveryQualifyingEdge) {
  auto s = cine::test::blob_scene(400, 11, {0, 0, 0}, {1, 1, 1});
  const int K = 6;
  const auto g = cine::gaussian_graph(s, K, 0.0, 0.1);
  std::set<std::pair<uint32_t, uint32_t>> have;
  for (const auto& e : g.edges) have.insert({e.a, e.b});
  // Brute force: i keeps its K nearest that are no farther than their mean; kept if either end keeps it.
  std::set<std::pair<uint32_t, uint32_t>> want, borderline;
  for (size_t i = 0; i < s.size(); ++i) {
    std::vector<std::pair<double, uint32_t>> d;
    for (size_t j = 0; j < s.size(); ++j)
      if (j != i) d.push_back({(s.position(i) - s.position(j)).cast<double>().norm(), uint32_t(j)});
    std::partial_sort(d.begin(), d.begin() + K + 1, d.end());
    double mean = 0;
    for (int j = 0; j < K; ++j) mean += d[j].first / K;
    for (int j = 0; j < K; ++j) {
      const std::pair<uint32_t, uint32_t> key{std::min(uint32_t(i), d[j].second), std::max(uint32_t(i), d[j].second)};
      if (std::abs(d[j].first - mean) < 1e-5 * mean || std::abs(d[K].first - d[K - 1].first) < 1e-6) borderline.insert(key);
      if (d[j].first <= mean) want.insert(key);
    }
  }
  size_t missing = 0, extra = 0;
  for (const auto& e : want) missing += !have.count(e) && !borderline.count(e);
  for (const auto& e : have) extra += !want.count(e) && !borderline.count(e);
  EXPECT_EQ(missing, 0u);
  EXPECT_EQ(extra, 0u);
  EXPECT_GT(want.size(), s.size());
}

// Clusters of ~30 Gaussians over a 1 x 1 x 0.4 slab.
cine::Result<cine::PhysicsModel> slab_model(const std::vector<cine::FieldSpec>& fields, cine::ForceSampling sampling) {
  const auto scene = cine::test::blob_scene(3000, 21, {0, 0, 0}, {1, 1, 0.4f});
  cine::ModelInputs in;
  in.clustering.voxel_size = 0.1;
  in.physics.active_set = false;
  in.physics.sampling = sampling;
  in.fields = fields;
  return cine::build_physics_model(scene, in);
}

double worst_error(const cine::PhysicsModel& m, double t, bool sigma_only) {
  double worst = 0;
  const Mat3 I = Mat3::Identity();
  for (size_t k = 0; k < m.cluster_count(); ++k) {
    const auto sum = sigma_only ? cine::sigma_point_sum(m, k, m.bodies.com[k], I, t)
                                : cine::external_sum(m, k, m.bodies.com[k], I, t);
    const auto e = cine::force_sum_error(m, k, t, sum);
    worst = std::max({worst, e.force, e.torque});
  }
  return worst;
}

TEST(ExactSums, SigmaPointsMatchPerGaussianSumsWhereTheFieldIsLinear) {
  cine::FieldSpec wind;
  wind.type = cine::FieldType::wind;
  wind.direction = Vec3d(1, 0.2, 0);
  wind.strength = 0.01;
  wind.shear = 1.5;  // linear in height: still exact
  auto m = slab_model({wind}, cine::ForceSampling::sigma_points);
  ASSERT_TRUE(m) << m.message();
  ASSERT_GT(m->cluster_count(), 50u);
  EXPECT_LT(worst_error(*m, 0.0, true), 1e-6);
  // Nothing to fall back on: sigma points everywhere but on clusters of at most 6 Gaussians
  // (summed per Gaussian: no more points).
  for (size_t k = 0; k < m->cluster_count(); ++k)
    EXPECT_EQ(m->exact_sum[k], m->clustering.size_of(int(k)) <= 6 ? cine::kSumPerGaussian : cine::kSumSigmaPoints) << k;
  // In motion too: no check finds the sums missing.
  const auto run = cine::run_frames(*m, cine::rest_state(*m), 12);
  ASSERT_TRUE(run.ok) << run.message;
  const auto& flags = run.states.back().sum_per_gaussian;
  EXPECT_EQ(size_t(std::count(flags.begin(), flags.end(), 1)), 0u);
}

TEST(ExactSums, ClustersWhereTheFieldIsNotLinearAreSummedPerGaussian) {
  cine::FieldSpec spiral;  // its axis runs through the slab: tangential forces turn within clusters
  spiral.type = cine::FieldType::spiral;
  spiral.center = Vec3d(0.43, 0.57, 0.2);
  spiral.axis = Vec3d(0, 0, 1);
  spiral.tangential = 1.0;
  spiral.strength = 0.01;
  cine::FieldSpec edge;  // a wind whose region's falloff edge crosses clusters
  edge.type = cine::FieldType::wind;
  edge.direction = Vec3d(0, 1, 0);
  edge.strength = 0.01;
  edge.region.global = false;
  edge.region.center = Vec3d(0.8, 0.3, 0.2);
  edge.region.radius = 0.1;
  edge.region.falloff = 0.08;
  cine::FieldSpec noise;  // cells smaller than a cluster
  noise.type = cine::FieldType::noise;
  noise.strength = 0.01;
  noise.noise_scale = 0.04;
  for (const auto& fields : {std::vector<cine::FieldSpec>{spiral}, {edge}, {noise}}) {
    auto m = slab_model(fields, cine::ForceSampling::sigma_points);
    ASSERT_TRUE(m) << m.message();
    size_t marked = 0;  // of the clusters of more than 6 Gaussians (the others are summed per Gaussian)
    for (size_t k = 0; k < m->cluster_count(); ++k) marked += m->clustering.size_of(int(k)) > 6 && m->exact_sum[k] != 0;
    EXPECT_GT(worst_error(*m, 0.0, true), 0.01) << int(fields[0].type);  // sigma points alone miss by more than 1%
    for (double t : {0.0, 0.55, 3.3})
      EXPECT_LE(worst_error(*m, t, false), 0.01) << int(fields[0].type) << " t " << t;
    EXPECT_GT(marked, 0u);
    if (fields[0].type != cine::FieldType::noise) {
      EXPECT_LT(marked, m->cluster_count() / 2);  // only where needed
    }
    // Where the sigma points of a split reach the sums, the fewest parts that do: a cluster that
    // straddles the spiral's axis needs a split along one or two axes only. (On this slab no cluster
    // at the region's edge reaches 0.2% with 4 parts or fewer; they take octants.)
    size_t split_in_at_most_four = 0;
    for (size_t k = 0; k < m->cluster_count(); ++k)
      if (m->exact_sum[k] == cine::kSumParts) {
        const uint32_t parts = m->octant_start[k + 1] - m->octant_start[k];
        EXPECT_LT(6 * parts, m->clustering.size_of(int(k)));  // fewer points than Gaussians
        split_in_at_most_four += parts <= 4;
      }
    if (fields[0].type == cine::FieldType::spiral) {
      EXPECT_GT(split_in_at_most_four, 0u);
    }
    // In motion: the marking saw the clusters at rest; the step re-checks those that moved far
    // from their last check. After 24 frames every cluster's sum (the state's, as the next step
    // uses it) is within 1%, where the rest marks alone miss on a cluster that moved.
    const auto run = cine::run_frames(*m, cine::rest_state(*m), 24);
    ASSERT_TRUE(run.ok) << run.message;
    cine::SimState st = run.states.back();
    cine::recheck_sums_in_motion(*m, cine::moving_clusters(*m, st), st.time, st);
    double moved = 0, worst = 0, worst_rest_marks = 0;
    for (size_t k = 0; k < m->cluster_count(); ++k) {
      moved = std::max(moved, (st.position[k] - m->bodies.com[k]).norm());
      const Mat3 R = st.rotation[k].toRotationMatrix();
      const auto sum = cine::external_sum(*m, k, st.position[k], R, st.time, cine::sum_mode(*m, st, k));
      const auto e = cine::force_sum_error(*m, k, st.position[k], R, st.time, sum);
      worst = std::max({worst, e.force, e.torque});
      const auto e0 = cine::force_sum_error(*m, k, st.position[k], R, st.time,
                                            cine::external_sum(*m, k, st.position[k], R, st.time));
      worst_rest_marks = std::max({worst_rest_marks, e0.force, e0.torque});
    }
    EXPECT_GT(moved, 0.01) << int(fields[0].type);  // a tenth of a cluster, or more
    EXPECT_LE(worst, 0.01) << int(fields[0].type);
    std::printf("%d: moved %.4f, worst in motion %.4f%%, with the rest marks alone %.4f%%\n", int(fields[0].type), moved,
                100 * worst, 100 * worst_rest_marks);
    // The simulation's own forces use the fallback.
    const auto f = cine::cluster_forces(*m, cine::rest_state(*m));
    for (size_t k = 0; k < m->cluster_count(); ++k) {
      const auto exact = cine::per_gaussian_sum(*m, k, m->bodies.com[k], Mat3::Identity(), 0.0);
      if (m->exact_sum[k] == cine::kSumPerGaussian) {
        EXPECT_LT((f.external[k] - exact.force).norm(), 1e-12 + 1e-9 * exact.force.norm());
      }
      if (m->exact_sum[k] == cine::kSumParts) {  // the parts' sigma points
        EXPECT_EQ(f.external[k], cine::parts_sum(*m, k, m->bodies.com[k], Mat3::Identity(), 0.0).force);
      }
    }
  }
}

// A wind whose region's falloff edge the clusters are pushed across: the marks made at rest miss
// by far more than 1% once they have moved; the step's checks in motion keep every cluster within
// it at every frame.
TEST(ExactSums, ClustersPushedAcrossARegionEdgeAreCheckedInMotion) {
  cine::FieldSpec edge;
  edge.type = cine::FieldType::wind;
  edge.direction = Vec3d(1, 0, 0);
  edge.strength = 0.03;
  edge.region.global = false;
  edge.region.center = Vec3d(0.4, 0.5, 0.2);
  edge.region.radius = 0.2;
  edge.region.falloff = 0.05;
  auto m = slab_model({edge}, cine::ForceSampling::sigma_points);
  ASSERT_TRUE(m) << m.message();
  const auto run = cine::run_frames(*m, cine::rest_state(*m), 24);
  ASSERT_TRUE(run.ok) << run.message;
  double moved = 0, worst = 0, worst_rest_marks = 0;
  for (size_t f = 4; f < run.states.size(); f += 4) {
    cine::SimState st = run.states[f];
    cine::recheck_sums_in_motion(*m, cine::moving_clusters(*m, st), st.time, st);
    for (size_t k = 0; k < m->cluster_count(); ++k) {
      moved = std::max(moved, (st.position[k] - m->bodies.com[k]).norm());
      const Mat3 R = st.rotation[k].toRotationMatrix();
      const auto e = cine::force_sum_error(*m, k, st.position[k], R, st.time,
                                           cine::external_sum(*m, k, st.position[k], R, st.time, cine::sum_mode(*m, st, k)));
      worst = std::max({worst, e.force, e.torque});
      const auto e0 = cine::force_sum_error(*m, k, st.position[k], R, st.time,
                                            cine::external_sum(*m, k, st.position[k], R, st.time));
      worst_rest_marks = std::max({worst_rest_marks, e0.force, e0.torque});
    }
  }
  std::printf("moved %.4f, worst in motion %.4f%%, with the rest marks alone %.4f%%\n", moved, 100 * worst, 100 * worst_rest_marks);
  EXPECT_GT(moved, 0.05);               // half a cluster, or more
  EXPECT_GT(worst_rest_marks, 0.01);    // what the marks made at rest give
  EXPECT_LE(worst, 0.01);
  // The checks are per cluster: the same flags and the same bits at 1 and 3 threads.
  const int threads = cine::thread_count();
  for (int t : {1, 3}) {
    cine::set_thread_count(t);
    const auto again = cine::run_frames(*m, cine::rest_state(*m), 24);
    ASSERT_TRUE(again.ok) << again.message;
    EXPECT_EQ(again.states.back().sum_per_gaussian, run.states.back().sum_per_gaussian) << t;
    EXPECT_EQ(again.states.back().position, run.states.back().position) << t;
  }
  cine::set_thread_count(threads);
}

}  // namespace
