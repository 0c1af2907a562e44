#include "cine/physics/affine_posing.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>

#include "cine/physics/pose_update.h"
#include "cine/physics/sim.h"
#include "cine/physics/skinning.h"
#include "core/physics/physics_scenes.h"

namespace {

using cine::test::blob_scene;

// A slab along x, cut into ~5 x 2 x 2 clusters, nothing anchored.
struct Slab {
  cine::SplatScene scene = blob_scene(2000, 31, {0, 0, 0}, {1, 0.3f, 0.3f});
  cine::PhysicsModel model;
  cine::AffineFit fit;
  Slab() {
    cine::ModelInputs in;
    in.clustering.voxel_size = 0.2;
    auto m = cine::build_physics_model(scene, in);
    EXPECT_TRUE(m) << m.message();
    model = std::move(*m);
    auto f = cine::affine_fit(model);
    EXPECT_TRUE(f) << f.message();
    fit = std::move(*f);
  }
  size_t n() const { return scene.size(); }
  size_t K() const { return model.cluster_count(); }
};

cine::ClusterPose rigid_pose(const Eigen::Quaterniond& q, const Eigen::Vector3d& t) {
  cine::ClusterPose p;
  const Eigen::Matrix3d D = q.toRotationMatrix() - Eigen::Matrix3d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) p.d[3 * r + c] = float(D(r, c));
  for (int a = 0; a < 3; ++a) p.t[a] = float(t[a]);
  p.q[0] = float(q.w()), p.q[1] = float(q.x()), p.q[2] = float(q.y()), p.q[3] = float(q.z());
  return p;
}

Eigen::Vector3d apply(const cine::ClusterPose& p, const Eigen::Vector3d& x) {
  Eigen::Vector3d y;
  for (int r = 0; r < 3; ++r) y[r] = x[r] + p.d[3 * r] * x[0] + p.d[3 * r + 1] * x[1] + p.d[3 * r + 2] * x[2] + p.t[r];
  return y;
}

TEST(AffinePosing, RestPosesReproduceTheSceneExactly) {
  Slab s;
  ASSERT_GT(s.K(), 8u);
  std::vector<cine::ClusterPose> rest(s.K()), fitted(s.K());
  cine::affine_cluster_poses(s.fit, rest.data(), fitted.data());
  auto w = cine::skinning_weights(s.scene, s.model);
  ASSERT_TRUE(w) << w.message();
  std::vector<float> pos(3 * s.n()), rot(4 * s.n());
  cine::apply_skinned_poses(s.n(), s.scene.positions.data(), s.scene.rotations.data(), *w, fitted.data(), pos.data(),
                            rot.data());
  EXPECT_EQ(std::memcmp(pos.data(), s.scene.positions.data(), pos.size() * sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(rot.data(), s.scene.rotations.data(), rot.size() * sizeof(float)), 0);
}

TEST(AffinePosing, AGaussianAtAClusterCentreFollowsItsCluster) {
  Slab s;
  // Every cluster its own rigid motion: the fits bend, but each centre still goes where its cluster goes.
  std::vector<cine::ClusterPose> rigid(s.K()), fitted(s.K());
  for (size_t k = 0; k < s.K(); ++k) {
    const double a = 0.05 * double(k % 7);
    rigid[k] = rigid_pose(Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d(0, 1, 1).normalized())),
                          Eigen::Vector3d(0.01 * double(k % 3), -0.02, 0.005 * double(k % 5)));
  }
  cine::affine_cluster_poses(s.fit, rigid.data(), fitted.data());
  double bent = 0;
  for (size_t k = 0; k < s.K(); ++k) {
    const Eigen::Vector3d c = s.model.bodies.com[k];
    EXPECT_LT((apply(fitted[k], c) - apply(rigid[k], c)).norm(), 1e-5) << "cluster " << k;
    for (int i = 0; i < 9; ++i) bent = std::max(bent, double(std::abs(fitted[k].d[i] - rigid[k].d[i])));
  }
  EXPECT_GT(bent, 1e-3) << "different neighbour motions should bend the fits away from the rigid poses";
}

TEST(AffinePosing, AUniformRigidMotionStaysThatMotion) {
  Slab s;
  const auto one = rigid_pose(Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 0.5).normalized())),
                              Eigen::Vector3d(0.1, -0.05, 0.2));
  std::vector<cine::ClusterPose> rigid(s.K(), one), fitted(s.K());
  cine::affine_cluster_poses(s.fit, rigid.data(), fitted.data());
  for (size_t k = 0; k < s.K(); ++k)
    for (size_t i = 0; i < s.n(); i += 97) {
      const Eigen::Vector3d p(s.scene.positions[3 * i], s.scene.positions[3 * i + 1], s.scene.positions[3 * i + 2]);
      EXPECT_LT((apply(fitted[k], p) - apply(one, p)).norm(), 1e-5) << "cluster " << k;
    }
}

TEST(AffinePosing, GaussiansBetweenClustersMovingApartInterpolate) {
  Slab s;
  // Each cluster translated along x in proportion to its centre's x: the slab stretches.
  const double stretch = 0.1;
  std::vector<cine::ClusterPose> rigid(s.K()), fitted(s.K());
  for (size_t k = 0; k < s.K(); ++k)
    rigid[k] = rigid_pose(Eigen::Quaterniond::Identity(), Eigen::Vector3d(stretch * (s.model.bodies.com[k].x() - 0.5), 0, 0));
  cine::affine_cluster_poses(s.fit, rigid.data(), fitted.data());
  double err_rigid = 0, err_affine = 0;
  size_t between = 0;
  for (size_t i = 0; i < s.n(); ++i) {
    const int k = s.model.clustering.label[i];
    const Eigen::Vector3d p(s.scene.positions[3 * i], s.scene.positions[3 * i + 1], s.scene.positions[3 * i + 2]);
    const double want = stretch * (p.x() - 0.5);
    const double u_rigid = apply(rigid[size_t(k)], p).x() - p.x(), u_affine = apply(fitted[size_t(k)], p).x() - p.x();
    err_rigid += (u_rigid - want) * (u_rigid - want);
    err_affine += (u_affine - want) * (u_affine - want);
    // A Gaussian past its own centre towards a neighbour moves past the own centre's displacement, towards the neighbour's.
    const double cx = s.model.bodies.com[size_t(k)].x();
    if (std::abs(p.x() - cx) > 0.05) {
      ++between;
      EXPECT_GT((u_affine - u_rigid) * (p.x() - cx), 0) << "Gaussian " << i;
    }
  }
  ASSERT_GT(between, s.n() / 4);
  EXPECT_LT(std::sqrt(err_affine), 0.2 * std::sqrt(err_rigid)) << "the fit should follow the linear stretch, not step";
}

TEST(AffinePosing, RefusesANonPositiveRotationWeight) {
  Slab s;
  cine::AffineFitParams p;
  p.rotation_weight = 0;
  EXPECT_FALSE(cine::affine_fit(s.model, p));
}

}  // namespace
