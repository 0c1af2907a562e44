#include "cine/physics/relaxed_posing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "cine/parallel.h"
#include "cine/physics/pose_update.h"
#include "cine/physics/skinning.h"
#include "cine/project/project.h"
#include "core/physics/physics_scenes.h"
#include "physics_model.h"

namespace {

using cine::test::built_model;

using cine::test::blob_scene;

cine::RelaxFit fit_of(const cine::SplatScene& scene, const cine::PhysicsModel& model, int iterations, int neighbours = 8) {
  cine::RelaxParams p;
  p.iterations = iterations;
  p.neighbours = neighbours;
  auto f = cine::relax_fit(scene, model, p);
  EXPECT_TRUE(f) << f.message();
  return f ? std::move(*f) : cine::RelaxFit{};
}

cine::ClusterPose translation(const Eigen::Vector3d& t) {
  cine::ClusterPose p;
  for (int a = 0; a < 3; ++a) p.t[a] = float(t[a]);
  return p;
}

// Displacements of every Gaussian under `fit` with the given poses (rigid start).
std::vector<float> relaxed_displacements(const cine::SplatScene& s, const cine::RelaxFit& f,
                                         const std::vector<cine::ClusterPose>& poses) {
  std::vector<float> pos(3 * s.size()), rot(4 * s.size());
  cine::apply_relaxed_poses(f, s.positions.data(), s.rotations.data(), nullptr, poses.data(), pos.data(), rot.data());
  for (size_t i = 0; i < pos.size(); ++i) pos[i] -= s.positions[i];
  return pos;
}

// RMS over the fit's neighbour pairs of the error of the pair vector u_i - u_j against `exact`.
double pair_error(const cine::RelaxFit& f, const std::vector<float>& u, const std::vector<float>& exact) {
  double sum = 0;
  size_t count = 0;
  for (size_t i = 0; i < f.gaussian_count; ++i)
    for (uint32_t s = f.start[i]; s < f.start[i + 1]; ++s, ++count)
      for (int a = 0; a < 3; ++a) {
        const size_t j = f.neighbour[s];
        const double d = (double(u[3 * i + a]) - u[3 * j + a]) - (double(exact[3 * i + a]) - exact[3 * j + a]);
        sum += d * d;
      }
  return std::sqrt(sum / double(count));
}

// A bar along x cut into a few clusters; each cluster slides sideways by an amount that grows
// along the bar, so the rigid poses step at every seam.
struct Bar {
  cine::SplatScene scene = blob_scene(1200, 5, {-1, -0.08f, -0.08f}, {1, 0.08f, 0.08f});
  cine::PhysicsModel model;
  std::vector<cine::ClusterPose> poses;
  Bar() {
    cine::ModelInputs in;
    in.clustering.voxel_size = 0.8;
    model = built_model(scene, in);
    for (size_t c = 0; c < model.cluster_count(); ++c)
      poses.push_back(translation({0, 0.02 * (1.0 + model.bodies.com[c].x()), 0}));
  }
};

TEST(RelaxedPosing, SweepsShrinkTheSeamOfATwoClusterBar) {
  Bar bar;
  ASSERT_GE(bar.model.cluster_count(), 2u);
  // The converged per-Gaussian solution for these poses: many sweeps of the same network.
  const cine::RelaxFit converged = fit_of(bar.scene, bar.model, 1000);
  const std::vector<float> exact = relaxed_displacements(bar.scene, converged, bar.poses);
  double previous = 0;
  for (int it : {0, 1, 2, 8}) {
    const cine::RelaxFit f = fit_of(bar.scene, bar.model, it);
    const double e = pair_error(f, relaxed_displacements(bar.scene, f, bar.poses), exact);
    if (it == 0) {
      EXPECT_GT(e, 1e-4) << "the rigid poses should step at the seam";
    } else {
      EXPECT_LT(e, 0.7 * previous) << it << " sweeps";
    }
    previous = e;
  }
  EXPECT_LT(previous, 0.25 * pair_error(converged, std::vector<float>(exact.size(), 0.0f), exact) + 1e-9);
}

TEST(RelaxedPosing, OneFreeGaussianOnAnAnchoredOneMatchesTheClosedForm) {
  // Two Gaussians, the first anchored: K u = g for the free one is (k I + k_e d d^T) u = g with
  // k_e = k (graph_scale 1, one Gaussian each end), so u = g / 2k along the edge, g / k across it.
  cine::SplatScene s = blob_scene(2, 3, {0, 0, 0}, {0.1f, 0.1f, 0.1f});
  const Eigen::Vector3d p0(s.positions[0], s.positions[1], s.positions[2]);
  const Eigen::Vector3d p1(s.positions[3], s.positions[4], s.positions[5]);
  cine::ModelInputs in;
  in.per_gaussian = true;
  in.graph.k = 1;
  // The closed form is for k as an absolute stiffness (per_mass would scale it by each mass).
  in.physics.coefficients = cine::CoefficientReading::absolute;
  cine::AnchorRegion a;
  a.shape = cine::AnchorRegion::Shape::sphere;
  a.center = p0;
  a.radius = 1e-4;
  in.anchors = {a};
  const cine::PhysicsModel m = built_model(s, in);
  const cine::RelaxFit f = fit_of(s, m, 1, 1);
  ASSERT_EQ(f.start[2] - f.start[1], 1u);
  ASSERT_TRUE(f.fixed[0]);
  ASSERT_FALSE(f.fixed[1]);
  const Eigen::Vector3d d = (p1 - p0).normalized();
  const Eigen::Vector3d across = d.unitOrthogonal();
  const Eigen::Vector3d g = m.k * (0.3 * d + 0.7 * across);
  std::vector<float> target = {0, 0, 0, float(g[0]), float(g[1]), float(g[2])}, u(6, 0.0f);
  cine::relax_sweeps(f, 1, target.data(), u.data());
  const Eigen::Vector3d got(u[3], u[4], u[5]);
  const Eigen::Vector3d expected = 0.3 / 2 * d + 0.7 * across;
  EXPECT_LT((got - expected).norm(), 1e-5 * expected.norm()) << got.transpose() << " vs " << expected.transpose();
  EXPECT_EQ(u[0], 0.0f);
}

TEST(RelaxedPosing, PerGaussianClustersAreAlreadyRelaxed) {
  // With one Gaussian per cluster the cluster network is the Gaussian network: the clusters' poses
  // are a fixed point of the sweeps (g = K u exactly), whatever the poses.
  const cine::SplatScene s = blob_scene(300, 11, {0, 0, 0}, {0.5f, 0.5f, 0.5f});
  cine::ModelInputs in;
  in.per_gaussian = true;
  const cine::PhysicsModel m = built_model(s, in);
  std::vector<cine::ClusterPose> poses;
  for (size_t c = 0; c < m.cluster_count(); ++c)
    poses.push_back(translation({0.01 * std::sin(double(c)), 0.02 * std::cos(3.0 * double(c)), 0.005}));
  const cine::RelaxFit none = fit_of(s, m, 0), some = fit_of(s, m, 4);
  const std::vector<float> rigid = relaxed_displacements(s, none, poses), relaxed = relaxed_displacements(s, some, poses);
  double worst = 0;
  for (size_t i = 0; i < rigid.size(); ++i) worst = std::max(worst, double(std::abs(rigid[i] - relaxed[i])));
  EXPECT_LT(worst, 1e-6);
  // ... and moving one Gaussian off its pose is undone by the sweeps.
  const cine::RelaxFit many = fit_of(s, m, 200);
  std::vector<float> target(rigid.size()), u = rigid;
  // The target of the fixed point: K u for the rigid displacements (zero sweeps away).
  for (size_t i = 0; i < s.size(); ++i) {
    for (int a = 0; a < 3; ++a) target[3 * i + a] = many.pull[i] * rigid[3 * i + a];
    for (uint32_t k = many.start[i]; k < many.start[i + 1]; ++k) {
      const float* sp = &many.spring[4 * k];
      const size_t j = many.neighbour[k];
      float st = 0;
      for (int a = 0; a < 3; ++a) st += sp[a] * (rigid[3 * i + a] - rigid[3 * j + a]);
      for (int a = 0; a < 3; ++a) target[3 * i + a] += sp[3] * st * sp[a];
    }
  }
  u[0] += 0.05f;
  cine::relax_sweeps(many, 200, target.data(), u.data());
  EXPECT_NEAR(u[0], rigid[0], 1e-5);
}

TEST(RelaxedPosing, SameBitsAtOneAndTwoThreads) {
  Bar bar;
  auto w = cine::skinning_weights(bar.scene, bar.model);
  ASSERT_TRUE(w) << w.message();
  const cine::RelaxFit f = fit_of(bar.scene, bar.model, 3);
  const size_t n = bar.scene.size();
  std::vector<float> p1(3 * n), r1(4 * n), p2(3 * n), r2(4 * n);
  const int threads = cine::thread_count();
  cine::set_thread_count(1);
  cine::apply_relaxed_poses(f, bar.scene.positions.data(), bar.scene.rotations.data(), &*w, bar.poses.data(), p1.data(), r1.data());
  cine::set_thread_count(2);
  cine::apply_relaxed_poses(f, bar.scene.positions.data(), bar.scene.rotations.data(), &*w, bar.poses.data(), p2.data(), r2.data());
  cine::set_thread_count(threads);
  EXPECT_EQ(std::memcmp(p1.data(), p2.data(), p1.size() * sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(r1.data(), r2.data(), r1.size() * sizeof(float)), 0);
}

TEST(RelaxedPosing, RejectsBadParametersAndForeignScenes) {
  Bar bar;
  cine::RelaxParams p;
  p.iterations = -1;
  EXPECT_FALSE(cine::relax_fit(bar.scene, bar.model, p));
  p.iterations = 2;
  p.neighbours = 0;
  EXPECT_FALSE(cine::relax_fit(bar.scene, bar.model, p));
  const cine::SplatScene other = blob_scene(10, 1, {0, 0, 0}, {1, 1, 1});
  EXPECT_FALSE(cine::relax_fit(other, bar.model));
}

TEST(RelaxedPosing, ProjectFormatReadsAndWritesTheMode) {
  cine::Project p;
  p.scene = "plant.ply";
  p.posing.mode = cine::PosingMode::relaxed;
  p.posing.relax.iterations = 5;
  auto back = cine::project_from_json(cine::project_to_json(p), "p.cine.json");
  ASSERT_TRUE(back) << back.message();
  EXPECT_EQ(back->posing.mode, cine::PosingMode::relaxed);
  EXPECT_EQ(back->posing.relax.iterations, 5);
  nlohmann::json j = cine::project_to_json(p);
  j["posing"]["iterations"] = 1000;
  EXPECT_FALSE(cine::project_from_json(j, "p.cine.json"));
}

}  // namespace
