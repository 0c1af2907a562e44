#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "cine/physics/cluster.h"
#include "cine/physics/graph.h"
#include "cine/physics/mass.h"
#include "core/physics/physics_scenes.h"

namespace {

using cine::test::blob_scene;

// Independent check: the Gaussians of each cluster are 26-connected through cells of width h.
bool clusters_connected(const cine::SplatScene& s, const cine::Clustering& c, double h) {
  const Eigen::Vector3f lo = s.bounds().min;
  for (int k = 0; k < c.cluster_count; ++k) {
    std::set<std::array<long, 3>> cells;
    for (uint32_t j = c.member_start[k]; j < c.member_start[k + 1]; ++j) {
      const uint32_t i = c.members[j];
      cells.insert({long(std::floor((s.positions[3 * i] - lo.x()) / h)), long(std::floor((s.positions[3 * i + 1] - lo.y()) / h)),
                    long(std::floor((s.positions[3 * i + 2] - lo.z()) / h))});
    }
    std::set<std::array<long, 3>> seen{*cells.begin()};
    std::vector<std::array<long, 3>> stack{*cells.begin()};
    while (!stack.empty()) {
      auto cur = stack.back();
      stack.pop_back();
      for (long dx = -1; dx <= 1; ++dx)
        for (long dy = -1; dy <= 1; ++dy)
          for (long dz = -1; dz <= 1; ++dz) {
            std::array<long, 3> nb{cur[0] + dx, cur[1] + dy, cur[2] + dz};
            if (cells.count(nb) && !seen.count(nb)) seen.insert(nb), stack.push_back(nb);
          }
    }
    if (seen.size() != cells.size()) return false;
  }
  return true;
}

TEST(PhysicsCluster, ClustersAreConnectedNonEmptyAndCoverEverything) {
  // Two blobs with a gap, plus a thin bridge: a voxel straddling the gap would join them.
  auto s = cine::test::concat(blob_scene(3000, 1, {0, 0, 0}, {1, 1, 0.3f}), blob_scene(2000, 2, {1.25f, 0, 0}, {2, 1, 0.3f}));
  s = cine::test::concat(s, blob_scene(40, 3, {1, 0.45f, 0.1f}, {1.25f, 0.55f, 0.2f}));
  cine::ClusterParams p;
  p.voxel_size = 0.2;
  auto c = cine::cluster_gaussians(s, p);
  ASSERT_TRUE(c) << c.message();
  EXPECT_GT(c->cluster_count, 30);
  EXPECT_EQ(c->members.size(), s.size());
  for (int k = 0; k < c->cluster_count; ++k) EXPECT_GT(c->size_of(k), 0u) << "cluster " << k << " is empty";
  for (size_t i = 0; i < s.size(); ++i) ASSERT_TRUE(c->label[i] >= 0 && c->label[i] < c->cluster_count);
  EXPECT_TRUE(clusters_connected(s, *c, c->connect_cell_size));
  // Pieces smaller than min_cluster_size were merged (unless isolated, which this scene has not).
  for (int k = 0; k < c->cluster_count; ++k) EXPECT_GE(c->size_of(k), size_t(p.min_cluster_size));
}

TEST(PhysicsCluster, ColourWeightSeparatesColours) {
  // One blob, left half red, right half blue, one voxel covers it all: colour splits it.
  auto s = blob_scene(2000, 4, {0, 0, 0}, {1, 1, 1});
  cine::ClusterParams p;
  p.voxel_size = 0.5;
  p.color_weight = 0.0;
  auto plain = cine::cluster_gaussians(s, p);
  p.color_weight = 20.0;
  auto colour = cine::cluster_gaussians(s, p);
  ASSERT_TRUE(plain && colour);
  // Colour spread within clusters (red channel) must shrink with the colour term.
  auto spread = [&](const cine::Clustering& c) {
    double acc = 0;
    for (int k = 0; k < c.cluster_count; ++k) {
      float lo = 1, hi = 0;
      for (uint32_t j = c.member_start[k]; j < c.member_start[k + 1]; ++j) {
        const float r = cine::base_color(s, c.members[j])[0];
        lo = std::min(lo, r), hi = std::max(hi, r);
      }
      acc += (hi - lo) * c.size_of(k);
    }
    return acc / double(s.size());
  };
  EXPECT_LT(spread(*colour), 0.8 * spread(*plain));
}

TEST(PhysicsCluster, AnchoredGaussiansNeverShareAClusterWithMovingOnes) {
  auto s = blob_scene(3000, 5, {0, 0, 0}, {1, 1, 1});
  std::vector<uint8_t> anchored(s.size());
  for (size_t i = 0; i < s.size(); ++i) anchored[i] = s.positions[3 * i + 2] < 0.33f;
  auto c = cine::cluster_gaussians(s, {0.25, 1.0, 4, 0.5, 4}, &anchored);
  ASSERT_TRUE(c);
  for (int k = 0; k < c->cluster_count; ++k) {
    const uint8_t f = anchored[c->members[c->member_start[k]]];
    for (uint32_t j = c->member_start[k]; j < c->member_start[k + 1]; ++j) ASSERT_EQ(anchored[c->members[j]], f);
  }
}

TEST(PhysicsCluster, TooSmallVoxelIsAnErrorNamingTheParameter) {
  auto s = blob_scene(100, 6, {0, 0, 0}, {10, 10, 10});
  auto c = cine::cluster_gaussians(s, {1e-4, 1.0, 4, 0.5, 4});
  ASSERT_FALSE(c);
  EXPECT_NE(c.message().find("voxel_size"), std::string::npos) << c.message();
}

TEST(PhysicsCluster, BodiesMatchEq13AndTheInertiaTensor) {
  // Four equal point-like Gaussians on a square of side 2 in the xy plane, plus nothing else.
  cine::SplatScene s;
  s.resize(4, 0);
  const float pts[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  for (int i = 0; i < 4; ++i) {
    s.positions[3 * i] = pts[i][0] + 5, s.positions[3 * i + 1] = pts[i][1], s.positions[3 * i + 2] = 2;
    for (int a = 0; a < 3; ++a) s.log_scales[3 * i + a] = std::log(0.1f);
  }
  const auto m = cine::gaussian_masses(s, {1000, 0.95});
  auto c = cine::singleton_clustering(4);
  c.cluster_count = 1;
  c.label.assign(4, 0);
  c.member_start = {0, 4};
  c.members = {0, 1, 2, 3};
  const auto b = cine::cluster_bodies(s, m, c, 0.95, false);
  EXPECT_NEAR(b.mass[0], 4 * m[0], 1e-12);
  EXPECT_NEAR((b.com[0] - Eigen::Vector3d(5, 0, 2)).norm(), 0, 1e-6);
  // Point masses: Ixx = sum m y^2 = 4m, Iyy = 4m, Izz = sum m (x^2+y^2) = 8m.
  EXPECT_NEAR(b.inertia[0](0, 0), 4 * m[0], 1e-9);
  EXPECT_NEAR(b.inertia[0](1, 1), 4 * m[0], 1e-9);
  EXPECT_NEAR(b.inertia[0](2, 2), 8 * m[0], 1e-9);
  EXPECT_NEAR(b.inertia[0](0, 1), 0, 1e-9);
  // Own inertia: a sphere of radius sqrt(q) sigma adds 2/5 m r^2 per axis.
  const auto b2 = cine::cluster_bodies(s, m, c, 0.95, true);
  const double r2 = cine::chi2_3_quantile(0.95) * 0.01;
  EXPECT_NEAR(b2.inertia[0](2, 2) - b.inertia[0](2, 2), 4 * 0.4 * m[0] * r2, 1e-6 * m[0] * r2);  // float covariance
}

TEST(PhysicsGraph, KnnGraphIsSymmetricAndKeepsOnlyCloserThanMean) {
  auto s = blob_scene(600, 7, {0, 0, 0}, {1, 1, 1});
  const int K = 6;
  auto g = cine::gaussian_graph(s, K, 0.0, 0.1);
  EXPECT_TRUE(g.symmetric_check());
  ASSERT_GT(g.edges.size(), s.size());
  // Brute force: each edge is within the mean K-NN distance of at least one endpoint.
  auto mean_knn = [&](size_t i) {
    std::vector<double> d;
    for (size_t j = 0; j < s.size(); ++j)
      if (j != i) d.push_back((s.position(i) - s.position(j)).cast<double>().norm());
    std::sort(d.begin(), d.end());
    double m = 0;
    for (int j = 0; j < K; ++j) m += d[j];
    return m / K;
  };
  std::vector<double> mean(s.size());
  for (size_t i = 0; i < s.size(); ++i) mean[i] = mean_knn(i);
  for (const auto& e : g.edges) {
    EXPECT_LT(e.a, e.b);
    EXPECT_TRUE(e.rest_length <= mean[e.a] * (1 + 1e-5) || e.rest_length <= mean[e.b] * (1 + 1e-5));
  }
  // Global variant connects all pairs.
  auto glob = cine::global_graph(s.positions, 50, 3);
  EXPECT_EQ(glob.edges.size(), 50u * 49u / 2u);
  EXPECT_TRUE(glob.symmetric_check());
}

}  // namespace
