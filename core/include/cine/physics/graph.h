#pragma once
// The constraint graph (paper §3.4.2): each node's K nearest neighbours, kept when closer than
// the mean distance of those K, made undirected (an edge is kept if either end keeps it).
// Built at Gaussian level (position, optionally colour) and at cluster level (centres of mass);
// a global all-pairs variant exists for the paper's local-vs-global ablation.
#include <cstdint>
#include <vector>

#include "cine/physics/cluster.h"
#include "cine/scene.h"

namespace cine {

struct GraphEdge {
  uint32_t a = 0, b = 0;     // a < b
  double rest_length = 0.0;  // spatial distance at rest, scene units
};
// The end of `edge` that is not `node` (an end of it).
inline uint32_t other_end(const GraphEdge& edge, size_t node) { return edge.a == node ? edge.b : edge.a; }

struct Graph {
  size_t node_count = 0;
  std::vector<GraphEdge> edges;        // sorted by (a, b), unique
  std::vector<uint32_t> incident_start;  // (node_count + 1) CSR into incident
  std::vector<uint32_t> incident;        // edge indices touching each node, ascending
  bool symmetric_check() const;          // every edge listed at both ends exactly once
};

enum class GraphMode { knn, global };

// Points are (n x dim) floats; the first 3 coordinates are the position (rest lengths use those),
// the others (colour scaled by a weight) only enter the neighbour distance D.
Graph knn_graph(const std::vector<float>& points, size_t n, int dim, int k);
// All pairs (n (n-1) / 2 edges): for small n only.
Graph global_graph(const std::vector<float>& points, size_t n, int dim);

// Cluster-level graph over the rest centres of mass.
Graph cluster_graph(const ClusterBodies& bodies, int k, GraphMode mode);
// Gaussian-level graph: D^2 = |dp|^2 + (color_weight * voxel_size)^2 |dc|^2.
Graph gaussian_graph(const SplatScene& scene, int k, double color_weight, double voxel_size);

}  // namespace cine
