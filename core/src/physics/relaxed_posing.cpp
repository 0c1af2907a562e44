#include "cine/physics/relaxed_posing.h"

#include <Eigen/Dense>
#include <cmath>

#include "cine/parallel.h"
#include "cine/physics/mass.h"
#include "physics/pose_displacement.h"

namespace cine {

Result<RelaxFit> relax_fit(const SplatScene& rest, const PhysicsModel& model, const RelaxParams& params,
                           const std::vector<uint32_t>* source) {
  if (params.iterations < 0 || params.iterations > 1000)
    return fail("relaxed posing iterations: expected 0 to 1000, found ", params.iterations);
  if (params.neighbours < 1 || params.neighbours > 64)
    return fail("relaxed posing neighbours: expected 1 to 64, found ", params.neighbours);
  const size_t n = rest.size(), K = model.cluster_count();
  if (model.gaussian_count != n || model.clustering.label.size() != n || (source && source->size() != n))
    return fail("relaxed posing: the physics model has ", model.gaussian_count, " Gaussians, the scene ", n);
  if (model.graph.node_count != K)
    return fail("relaxed posing: the cluster graph has ", model.graph.node_count, " nodes for ", K, " clusters");
  const auto original = [&](size_t j) { return source ? size_t((*source)[j]) : j; };
  const bool per_mass = model.params.coefficients == CoefficientReading::per_mass;
  const std::vector<double> mass = per_mass ? gaussian_masses(rest, model.params.mass) : std::vector<double>{};
  const double k = model.k;
  const double edge_scale = model.params.graph_elastic ? model.params.graph_scale : 0.0;

  RelaxFit f;
  f.gaussian_count = n;
  f.cluster_count = K;
  f.iterations = params.iterations;
  f.pull.resize(n);
  f.fixed.resize(n);
  f.cluster_of.resize(n);
  for (size_t j = 0; j < n; ++j) {
    const size_t i = original(j);
    const int32_t c = model.clustering.label[i];
    f.cluster_of[j] = c;
    f.fixed[j] = (!model.anchored.empty() && model.anchored[i]) || (!model.pinned.empty() && model.pinned[size_t(c)]);
    f.pull[j] = float(k * (per_mass ? mass[j] : 1.0));
  }
  // The Gaussian-level spring network of the per-Gaussian model: kNN on rest positions, k_e = graph_scale k (w_a + w_b) / 2.
  const Graph g = knn_graph(rest.positions, n, 3, params.neighbours);
  f.start.assign(n + 1, 0);
  for (size_t j = 0; j < n; ++j) f.start[j + 1] = f.start[j] + (g.incident_start[j + 1] - g.incident_start[j]);
  f.neighbour.resize(f.start[n]);
  f.spring.resize(4 * size_t(f.start[n]));
  f.inverse.resize(9 * n);
  for (size_t j = 0; j < n; ++j) {
    Eigen::Matrix3d A = double(f.pull[j]) * Eigen::Matrix3d::Identity();
    uint32_t slot = f.start[j];
    for (uint32_t s = g.incident_start[j]; s < g.incident_start[j + 1]; ++s, ++slot) {
      const GraphEdge& e = g.edges[g.incident[s]];
      const uint32_t o = other_end(e, j);
      Vec3d d;
      for (int a = 0; a < 3; ++a) d[a] = double(rest.positions[3 * j + a]) - rest.positions[3 * o + a];
      const double len = d.norm();
      d = len > 0 ? Vec3d(d / len) : Vec3d::Zero();
      const double ke = edge_scale * 0.5 * (double(f.pull[j]) + f.pull[o]);
      f.neighbour[slot] = o;
      for (int a = 0; a < 3; ++a) f.spring[4 * size_t(slot) + size_t(a)] = float(d[a]);
      f.spring[4 * size_t(slot) + 3] = float(ke);
      A += ke * d * d.transpose();
    }
    const Eigen::Matrix3d inv = A.inverse();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) f.inverse[9 * j + size_t(3 * r + c)] = float(inv(r, c));
  }
  // Cluster level: phi_c's sums (the rest pull summed over the rigid cluster) and the cluster graph.
  f.com.resize(3 * K);
  f.weight_sum.resize(K);
  f.offset_sum.resize(3 * K);
  f.cluster_fixed.assign(K, 0);
  for (size_t c = 0; c < K; ++c) {
    const RestSums rs = rest_sums(model, c);
    f.weight_sum[c] = rs.n;
    for (int a = 0; a < 3; ++a) f.com[3 * c + size_t(a)] = model.bodies.com[c][a], f.offset_sum[3 * c + size_t(a)] = rs.s[a];
    f.cluster_fixed[c] = !model.pinned.empty() && model.pinned[c];
  }
  for (size_t e = 0; e < model.graph.edges.size(); ++e) {
    const GraphEdge& edge = model.graph.edges[e];
    const Vec3d d = model.bodies.com[edge.b] - model.bodies.com[edge.a];
    const double len = d.norm();
    if (!(len > 0) || !(k > 0)) continue;
    f.edge_a.push_back(edge.a);
    f.edge_b.push_back(edge.b);
    for (int a = 0; a < 3; ++a) f.edge_dir_k.push_back(d[a] / len);
    f.edge_dir_k.push_back(model.edge_k[e] / k);
  }
  return f;
}

namespace {

std::vector<float> cluster_targets(const RelaxFit& f, const ClusterPose* poses) {
  const size_t K = f.cluster_count;
  std::vector<Vec3d> u(K), phi(K);
  for (size_t c = 0; c < K; ++c) {
    u[c] = pose_displacement(poses[c], &f.com[3 * c]);
    Vec3d Ds;
    for (int r = 0; r < 3; ++r)
      Ds[r] = double(poses[c].d[3 * r]) * f.offset_sum[3 * c] + double(poses[c].d[3 * r + 1]) * f.offset_sum[3 * c + 1] +
              double(poses[c].d[3 * r + 2]) * f.offset_sum[3 * c + 2];
    phi[c] = f.weight_sum[c] * u[c] + Ds;
  }
  for (size_t e = 0; e < f.edge_a.size(); ++e) {
    const uint32_t a = f.edge_a[e], b = f.edge_b[e];
    const Vec3d d(f.edge_dir_k[4 * e], f.edge_dir_k[4 * e + 1], f.edge_dir_k[4 * e + 2]);
    const Vec3d pull = f.edge_dir_k[4 * e + 3] * d.dot(u[a] - u[b]) * d;
    phi[a] += pull;
    phi[b] -= pull;
  }
  std::vector<float> out(3 * K, 0.0f);
  for (size_t c = 0; c < K; ++c)
    if (!f.cluster_fixed[c] && f.weight_sum[c] > 0)
      for (int a = 0; a < 3; ++a) out[3 * c + size_t(a)] = float(phi[c][a] / f.weight_sum[c]);
  return out;
}

}  // namespace

void relax_sweeps(const RelaxFit& f, int iterations, const float* target, float* displacement) {
  const size_t n = f.gaussian_count;
  std::vector<float> buffer(displacement, displacement + 3 * n), next(3 * n);
  std::vector<float>& u = buffer;
  for (int it = 0; it < iterations; ++it) {
    parallel_for(n, 2048, [&](size_t b, size_t e) {
      for (size_t i = b; i < e; ++i) {
        const float* ui = &u[3 * i];
        if (f.fixed[i]) {
          for (int a = 0; a < 3; ++a) next[3 * i + size_t(a)] = ui[a];
          continue;
        }
        float r[3];
        for (int a = 0; a < 3; ++a) r[a] = target[3 * i + size_t(a)] - f.pull[i] * ui[a];
        for (uint32_t s = f.start[i]; s < f.start[i + 1]; ++s) {
          const float* sp = &f.spring[4 * size_t(s)];
          const float* uj = &u[3 * size_t(f.neighbour[s])];
          const float stretch = sp[3] * (sp[0] * (ui[0] - uj[0]) + sp[1] * (ui[1] - uj[1]) + sp[2] * (ui[2] - uj[2]));
          for (int a = 0; a < 3; ++a) r[a] -= stretch * sp[a];
        }
        const float* M = &f.inverse[9 * i];
        for (int a = 0; a < 3; ++a) next[3 * i + size_t(a)] = ui[a] + (M[3 * a] * r[0] + M[3 * a + 1] * r[1] + M[3 * a + 2] * r[2]);
      }
    });
    u.swap(next);
  }
  std::copy(u.begin(), u.end(), displacement);
}

void apply_relaxed_poses(const RelaxFit& f, const float* rest_positions, const float* rest_rotations,
                         const SkinningWeights* skin, const ClusterPose* poses, float* out_positions,
                         float* out_rotations) {
  const size_t n = f.gaussian_count;
  if (skin)
    apply_skinned_poses(n, rest_positions, rest_rotations, *skin, poses, out_positions, out_rotations);
  else
    apply_cluster_poses(n, rest_positions, rest_rotations, f.cluster_of.data(), poses, out_positions, out_rotations);
  if (f.iterations == 0) return;
  const std::vector<float> phi = cluster_targets(f, poses);
  // g_i = w_i k phi (own cluster, or the skinned blend of the clusters' phi).
  std::vector<float> target(3 * n), u(3 * n);
  parallel_for(n, 4096, [&](size_t b, size_t e) {
    for (size_t i = b; i < e; ++i) {
      float t[3] = {0, 0, 0};
      if (skin) {
        for (int s = 0; s < kSkinningInfluences; ++s) {
          const float w = skin->weight[size_t(kSkinningInfluences) * i + size_t(s)];
          const size_t c = size_t(skin->cluster[size_t(kSkinningInfluences) * i + size_t(s)]);
          for (int a = 0; a < 3; ++a) t[a] += w * phi[3 * c + size_t(a)];
        }
      } else {
        for (int a = 0; a < 3; ++a) t[a] = phi[3 * size_t(f.cluster_of[i]) + size_t(a)];
      }
      for (int a = 0; a < 3; ++a) {
        target[3 * i + size_t(a)] = f.pull[i] * t[a];
        u[3 * i + size_t(a)] = out_positions[3 * i + size_t(a)] - rest_positions[3 * i + size_t(a)];
      }
    }
  });
  relax_sweeps(f, f.iterations, target.data(), u.data());
  parallel_for(n, 8192, [&](size_t b, size_t e) {
    for (size_t i = b; i < e; ++i)
      for (int a = 0; a < 3; ++a) out_positions[3 * i + size_t(a)] = rest_positions[3 * i + size_t(a)] + u[3 * i + size_t(a)];
  });
}

}  // namespace cine
