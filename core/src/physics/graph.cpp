#include "cine/physics/graph.h"

#include <algorithm>
#include <cmath>
#include <nanoflann.hpp>

#include "cine/parallel.h"

namespace cine {
namespace {

struct PointCloud {
  const float* pts;
  size_t n;
  int dim;
  size_t kdtree_get_point_count() const { return n; }
  float kdtree_get_pt(size_t i, size_t d) const { return pts[i * size_t(dim) + d]; }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const { return false; }
};

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PointCloud>, PointCloud, -1, uint32_t>;

double spatial_distance(const std::vector<float>& p, int dim, size_t a, size_t b) {
  double d = 0;
  for (int c = 0; c < 3; ++c) {
    const double x = double(p[a * dim + c]) - double(p[b * dim + c]);
    d += x * x;
  }
  return std::sqrt(d);
}

Graph finish(size_t n, std::vector<GraphEdge> edges) {
  std::sort(edges.begin(), edges.end(), [](const GraphEdge& x, const GraphEdge& y) {
    return x.a != y.a ? x.a < y.a : x.b < y.b;
  });
  edges.erase(std::unique(edges.begin(), edges.end(),
                          [](const GraphEdge& x, const GraphEdge& y) { return x.a == y.a && x.b == y.b; }),
              edges.end());
  Graph g;
  g.node_count = n;
  g.edges = std::move(edges);
  g.incident_start.assign(n + 1, 0);
  for (const auto& e : g.edges) ++g.incident_start[e.a + 1], ++g.incident_start[e.b + 1];
  for (size_t i = 0; i < n; ++i) g.incident_start[i + 1] += g.incident_start[i];
  g.incident.resize(g.incident_start.back());
  std::vector<uint32_t> fill(g.incident_start.begin(), g.incident_start.end() - 1);
  for (uint32_t e = 0; e < g.edges.size(); ++e) {
    g.incident[fill[g.edges[e].a]++] = e;
    g.incident[fill[g.edges[e].b]++] = e;
  }
  return g;
}

}  // namespace

bool Graph::symmetric_check() const {
  for (size_t v = 0; v < node_count; ++v)
    for (uint32_t j = incident_start[v]; j < incident_start[v + 1]; ++j) {
      const GraphEdge& e = edges[incident[j]];
      const uint32_t other = e.a == v ? e.b : e.a;
      if (e.a != v && e.b != v) return false;
      if (e.a >= e.b) return false;
      // the other end lists the same edge exactly once
      int seen = 0;
      for (uint32_t m = incident_start[other]; m < incident_start[other + 1]; ++m) seen += incident[m] == incident[j];
      if (seen != 1) return false;
    }
  return true;
}

Graph knn_graph(const std::vector<float>& points, size_t n, int dim, int k) {
  if (n < 2 || k < 1) return finish(n, {});
  const int kk = int(std::min<size_t>(size_t(k) + 1, n));  // +1: the query point finds itself
  PointCloud cloud{points.data(), n, dim};
  KdTree tree(dim, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  std::vector<uint32_t> nb(n * size_t(kk));
  std::vector<uint8_t> keep(n * size_t(kk), 0);
  parallel_for(n, 1024, [&](size_t b, size_t e) {
    std::vector<uint32_t> idx(kk);
    std::vector<float> d2(kk);
    for (size_t i = b; i < e; ++i) {
      const size_t found = tree.knnSearch(&points[i * dim], size_t(kk), idx.data(), d2.data());
      double mean = 0;
      int m = 0;
      for (size_t j = 0; j < found; ++j)
        if (idx[j] != i) mean += std::sqrt(double(d2[j])), ++m;
      if (m == 0) continue;
      mean /= m;
      for (size_t j = 0; j < found; ++j) {
        nb[i * kk + j] = idx[j];
        keep[i * kk + j] = idx[j] != i && std::sqrt(double(d2[j])) <= mean;
      }
    }
  });
  std::vector<GraphEdge> edges;
  for (size_t i = 0; i < n; ++i)
    for (int j = 0; j < kk; ++j)
      if (keep[i * kk + j]) {
        const uint32_t o = nb[i * kk + j];
        const uint32_t a = std::min<uint32_t>(uint32_t(i), o), bb = std::max<uint32_t>(uint32_t(i), o);
        edges.push_back({a, bb, spatial_distance(points, dim, a, bb)});
      }
  return finish(n, std::move(edges));
}

Graph global_graph(const std::vector<float>& points, size_t n, int dim) {
  std::vector<GraphEdge> edges;
  edges.reserve(n * (n - 1) / 2);
  for (uint32_t a = 0; a < n; ++a)
    for (uint32_t b = a + 1; b < n; ++b) edges.push_back({a, b, spatial_distance(points, dim, a, b)});
  return finish(n, std::move(edges));
}

Graph cluster_graph(const ClusterBodies& bodies, int k, GraphMode mode) {
  const size_t n = bodies.size();
  std::vector<float> pts(3 * n);
  for (size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) pts[3 * i + a] = float(bodies.com[i][a]);
  if (mode == GraphMode::global) return global_graph(pts, n, 3);
  Graph g = knn_graph(pts, n, 3, k);
  // Rest lengths from the double centres (the float copy only found the neighbours).
  for (auto& e : g.edges) e.rest_length = (bodies.com[e.a] - bodies.com[e.b]).norm();
  return g;
}

Graph gaussian_graph(const SplatScene& scene, int k, double color_weight, double voxel_size) {
  const size_t n = scene.size();
  const int dim = color_weight > 0 ? 6 : 3;
  std::vector<float> pts(n * dim);
  const float w = float(color_weight * voxel_size);
  for (size_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) pts[i * dim + a] = scene.positions[3 * i + a];
    if (dim == 6) {
      const Eigen::Vector3f c = base_color(scene, i);
      for (int a = 0; a < 3; ++a) pts[i * dim + 3 + a] = w * c[a];
    }
  }
  return knn_graph(pts, n, dim, k);
}

}  // namespace cine
