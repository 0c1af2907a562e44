#include "cine/physics/skinning.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>

#include "cine/physics/pose_update.h"
#include "cine/parallel.h"
#include "cine/rng.h"
#include "cine/physics/sim.h"
#include "core/physics/physics_scenes.h"

namespace {

using cine::test::blob_scene;
constexpr int kN = cine::kSkinningInfluences;

cine::PhysicsModel blob_model(const cine::SplatScene& scene, double voxel, bool with_anchor) {
  cine::ModelInputs in;
  in.clustering.voxel_size = voxel;
  if (with_anchor) {
    cine::AnchorRegion a;
    a.min = cine::Vec3d(-1, -1, -1);
    a.max = cine::Vec3d(0.2, 2, 2);
    in.anchors = {a};
  }
  auto m = cine::build_physics_model(scene, in);
  EXPECT_TRUE(m) << m.message();
  return std::move(*m);
}

// A random rigid pose per cluster (rotation up to ~0.3 rad about a random axis, translation ~0.05).
std::vector<cine::ClusterPose> random_poses(const cine::PhysicsModel& m, uint64_t seed) {
  cine::Rng rng(seed);
  std::vector<cine::ClusterPose> poses(m.cluster_count());
  for (size_t k = 0; k < poses.size(); ++k) {
    const Eigen::Vector3d axis = Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)).normalized();
    const Eigen::Quaterniond q(Eigen::AngleAxisd(rng.uniform(0, 0.3), axis));
    const Eigen::Matrix3d D = q.toRotationMatrix() - Eigen::Matrix3d::Identity();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) poses[k].d[3 * r + c] = float(D(r, c));
    for (int a = 0; a < 3; ++a) poses[k].t[a] = float(rng.uniform(-0.05, 0.05));
    poses[k].q[0] = float(q.w()), poses[k].q[1] = float(q.x()), poses[k].q[2] = float(q.y()), poses[k].q[3] = float(q.z());
  }
  return poses;
}

TEST(Skinning, WeightsAreNonNegativeSumToOneAndFollowTheGraph) {
  const auto scene = blob_scene(2500, 21, {0, 0, 0}, {1, 1, 0.4f});
  const auto m = blob_model(scene, 0.2, true);
  auto w = cine::skinning_weights(scene, m);
  ASSERT_TRUE(w) << w.message();
  ASSERT_EQ(w->cluster.size(), scene.size() * kN);
  size_t blended = 0;
  for (size_t i = 0; i < scene.size(); ++i) {
    const int own = m.clustering.label[i];
    EXPECT_EQ(w->cluster[i * kN], own);
    double sum = 0;
    for (int s = 0; s < kN; ++s) {
      const float wi = w->weight[i * kN + size_t(s)];
      ASSERT_GE(wi, 0.0f);
      sum += wi;
      const int c = w->cluster[i * kN + size_t(s)];
      if (c == own) continue;
      // Only graph neighbours of the own cluster.
      bool neighbour = false;
      for (const auto& e : m.graph.edges) neighbour |= (int(e.a) == own && int(e.b) == c) || (int(e.b) == own && int(e.a) == c);
      ASSERT_TRUE(neighbour) << "Gaussian " << i << ": cluster " << c << " is no neighbour of " << own;
    }
    EXPECT_NEAR(sum, 1.0, 1e-6);
    if (m.anchored[i] || m.pinned[size_t(own)]) {
      EXPECT_EQ(w->weight[i * kN], 1.0f) << "held Gaussians follow only their cluster";
    }
    blended += w->weight[i * kN] < 0.99f;
  }
  EXPECT_GT(blended, scene.size() / 4) << "most moving Gaussians should blend neighbouring clusters";
}

TEST(Skinning, RejectsBadSigmaAndAForeignModel) {
  const auto scene = blob_scene(500, 22, {0, 0, 0}, {1, 1, 0.4f});
  const auto m = blob_model(scene, 0.25, false);
  cine::SkinningParams p;
  p.sigma_voxels = 0;
  auto bad = cine::skinning_weights(scene, m, p);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.message().find("sigma_voxels"), std::string::npos) << bad.message();
  const auto other = blob_scene(400, 23, {0, 0, 0}, {1, 1, 0.4f});
  EXPECT_FALSE(cine::skinning_weights(other, m));
}

TEST(Skinning, IdentityPosesGiveTheRestSceneExactly) {
  const auto scene = blob_scene(2500, 24, {0, 0, 0}, {1, 1, 0.4f});
  const auto m = blob_model(scene, 0.2, false);
  const auto w = *cine::skinning_weights(scene, m);
  const std::vector<cine::ClusterPose> identity(m.cluster_count());
  const size_t n = scene.size();
  std::vector<float> p(3 * n), q(4 * n);
  cine::apply_skinned_poses(n, scene.positions.data(), scene.rotations.data(), w, identity.data(), p.data(), q.data());
  for (size_t i = 0; i < 3 * n; ++i) ASSERT_EQ(p[i], scene.positions[i]) << i;
  for (size_t i = 0; i < 4 * n; ++i) ASSERT_EQ(q[i], scene.rotations[i]) << i;
}

TEST(Skinning, OneSharedRigidTransformEqualsTheRigidApply) {
  const auto scene = blob_scene(2500, 25, {0, 0, 0}, {1, 1, 0.4f});
  const auto m = blob_model(scene, 0.2, false);
  const auto w = *cine::skinning_weights(scene, m);
  const auto one = random_poses(m, 5)[0];
  const std::vector<cine::ClusterPose> poses(m.cluster_count(), one);
  const size_t n = scene.size();
  std::vector<float> ps(3 * n), qs(4 * n), pr(3 * n), qr(4 * n);
  cine::apply_skinned_poses(n, scene.positions.data(), scene.rotations.data(), w, poses.data(), ps.data(), qs.data());
  cine::apply_cluster_poses(n, scene.positions.data(), scene.rotations.data(), m.clustering.label.data(), poses.data(), pr.data(), qr.data());
  for (size_t i = 0; i < 3 * n; ++i) ASSERT_NEAR(ps[i], pr[i], 1e-6f) << i;
  for (size_t i = 0; i < 4 * n; ++i) ASSERT_NEAR(qs[i], qr[i], 1e-6f) << i;
}

// Against a double-precision evaluation of the blend, with a different pose for every cluster;
// and the same bits at any thread count.
TEST(Skinning, MatchesTheBlendFormulaAndIsDeterministic) {
  const auto scene = blob_scene(3000, 26, {0, 0, 0}, {1, 1, 0.4f});
  const auto m = blob_model(scene, 0.2, false);
  const auto poses = random_poses(m, 6);
  const size_t n = scene.size();
  const int threads = cine::thread_count();
  cine::set_thread_count(1);
  const auto w1 = *cine::skinning_weights(scene, m);
  std::vector<float> p1(3 * n), q1(4 * n);
  cine::apply_skinned_poses(n, scene.positions.data(), scene.rotations.data(), w1, poses.data(), p1.data(), q1.data());
  cine::set_thread_count(3);
  const auto w3 = *cine::skinning_weights(scene, m);
  std::vector<float> p3(3 * n), q3(4 * n);
  cine::apply_skinned_poses(n, scene.positions.data(), scene.rotations.data(), w3, poses.data(), p3.data(), q3.data());
  cine::set_thread_count(threads);
  EXPECT_EQ(w1.cluster, w3.cluster);
  EXPECT_EQ(w1.weight, w3.weight);
  EXPECT_EQ(0, std::memcmp(p1.data(), p3.data(), p1.size() * sizeof(float)));
  EXPECT_EQ(0, std::memcmp(q1.data(), q3.data(), q1.size() * sizeof(float)));
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p0(scene.positions[3 * i], scene.positions[3 * i + 1], scene.positions[3 * i + 2]);
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    Eigen::Vector4d qb = Eigen::Vector4d::Zero();
    const auto& qo = poses[size_t(w1.cluster[i * kN])].q;
    for (int s = 0; s < kN; ++s) {
      const auto& P = poses[size_t(w1.cluster[i * kN + size_t(s)])];
      Eigen::Matrix3d D;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) D(r, c) = P.d[3 * r + c];
      const double ws = w1.weight[i * kN + size_t(s)];
      p += ws * (p0 + D * p0 + Eigen::Vector3d(P.t[0], P.t[1], P.t[2]));
      const Eigen::Vector4d qk(P.q[0], P.q[1], P.q[2], P.q[3]);
      const double sign = qk.dot(Eigen::Vector4d(qo[0], qo[1], qo[2], qo[3])) < 0 ? -1.0 : 1.0;
      qb += sign * ws * qk;
    }
    qb.normalize();
    const Eigen::Quaterniond q = Eigen::Quaterniond(qb[0], qb[1], qb[2], qb[3]) *
                                 Eigen::Quaterniond(scene.rotations[4 * i], scene.rotations[4 * i + 1], scene.rotations[4 * i + 2], scene.rotations[4 * i + 3]);
    for (int a = 0; a < 3; ++a) ASSERT_NEAR(p1[3 * i + size_t(a)], p[a], 1e-5) << i;
    const double qd[4] = {q.w(), q.x(), q.y(), q.z()};
    for (int a = 0; a < 4; ++a) ASSERT_NEAR(q1[4 * i + size_t(a)], qd[a], 1e-5) << i;
  }
}

// Tight clumps far apart (spacing 1, kernel width 0.125): a Gaussian's neighbours weigh ~e^-32,
// so it follows its own cluster exactly as the rigid update moves it, whatever the neighbours do.
TEST(Skinning, AGaussianFarFromItsNeighboursFollowsItsCluster) {
  cine::SplatScene scene;
  uint64_t seed = 30;
  for (int gx = 0; gx < 3; ++gx)
    for (int gy = 0; gy < 3; ++gy) {
      const float cx = 0.25f + float(gx), cy = 0.25f + float(gy);
      auto clump = blob_scene(40, seed++, {cx - 0.03f, cy - 0.03f, 0.22f}, {cx + 0.03f, cy + 0.03f, 0.28f});
      scene = scene.size() == 0 ? clump : cine::test::concat(scene, clump);
    }
  const auto m = blob_model(scene, 0.5, false);
  ASSERT_GT(m.graph.edges.size(), 0u);
  cine::SkinningParams sp;
  sp.sigma_voxels = 0.25;
  const auto w = *cine::skinning_weights(scene, m, sp);
  const auto poses = random_poses(m, 7);
  const size_t n = scene.size();
  std::vector<float> ps(3 * n), qs(4 * n), pr(3 * n), qr(4 * n);
  cine::apply_skinned_poses(n, scene.positions.data(), scene.rotations.data(), w, poses.data(), ps.data(), qs.data());
  cine::apply_cluster_poses(n, scene.positions.data(), scene.rotations.data(), m.clustering.label.data(), poses.data(), pr.data(), qr.data());
  size_t isolated = 0;
  for (size_t i = 0; i < n; ++i) {
    if (w.weight[i * kN] < 1.0f - 1e-6f) continue;
    ++isolated;
    for (int a = 0; a < 3; ++a) ASSERT_NEAR(ps[3 * i + size_t(a)], pr[3 * i + size_t(a)], 1e-6f) << i;
    for (int a = 0; a < 4; ++a) ASSERT_NEAR(qs[4 * i + size_t(a)], qr[4 * i + size_t(a)], 1e-6f) << i;
  }
  EXPECT_GT(isolated, n / 2) << "clumps 1 apart with a 0.125 kernel: most Gaussians should weigh ~1 on their own cluster";
}

}  // namespace
