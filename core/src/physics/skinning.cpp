#include "cine/physics/skinning.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "cine/parallel.h"

namespace cine {

namespace {
constexpr int kN = kSkinningInfluences;
// Neighbours whose weight (relative to the largest) falls below this are left out: they would move
// the Gaussian by less than a millionth of the clusters' relative motion.
constexpr double kNegligible = 1e-6;

struct Candidate {
  double weight;  // the exponent until it is turned into a weight
  int32_t cluster;
};
// Larger weight first; equal weights by cluster id, so the choice never depends on graph order.
bool heavier(const Candidate& a, const Candidate& b) {
  return a.weight != b.weight ? a.weight > b.weight : a.cluster < b.cluster;
}
}  // namespace

Result<SkinningWeights> skinning_weights(const SplatScene& rest, const PhysicsModel& model, const SkinningParams& params) {
  if (!(params.sigma_voxels > 0 && std::isfinite(params.sigma_voxels)))
    return fail("skinning sigma_voxels: expected a positive number, found ", params.sigma_voxels);
  const size_t n = rest.size();
  if (model.gaussian_count != n || model.clustering.label.size() != n)
    return fail("skinning: the physics model has ", model.gaussian_count, " Gaussians, the scene ", n);
  const size_t K = model.cluster_count();
  if (model.graph.node_count != K)
    return fail("skinning: the cluster graph has ", model.graph.node_count, " nodes for ", K, " clusters");
  const double sigma = params.sigma_voxels * model.clustering.voxel_size;
  const double inv_two_sigma2 = 1.0 / (2.0 * sigma * sigma);

  SkinningWeights w;
  w.gaussian_count = n;
  w.cluster_count = K;
  w.cluster.resize(n * kN);
  w.weight.resize(n * kN);
  const Graph& g = model.graph;
  parallel_for(n, 4096, [&](size_t b, size_t e) {
    std::vector<Candidate> cand;
    for (size_t i = b; i < e; ++i) {
      const int32_t own = model.clustering.label[i];
      int32_t* ci = &w.cluster[i * kN];
      float* wi = &w.weight[i * kN];
      std::fill(ci, ci + kN, own);
      std::fill(wi, wi + kN, 0.0f);
      wi[0] = 1.0f;
      const bool held = (!model.anchored.empty() && model.anchored[i]) || (!model.pinned.empty() && model.pinned[size_t(own)]);
      if (held) continue;
      const Vec3d p(rest.positions[3 * i], rest.positions[3 * i + 1], rest.positions[3 * i + 2]);
      // Exponents shifted by the largest one (the own cluster's, or a nearer neighbour's): nothing
      // overflows or underflows, and the normalised weights are the same.
      const double e_own = -(p - model.bodies.com[size_t(own)]).squaredNorm() * inv_two_sigma2;
      double e_max = e_own;
      cand.clear();
      for (uint32_t s = g.incident_start[size_t(own)]; s < g.incident_start[size_t(own) + 1]; ++s) {
        const GraphEdge& edge = g.edges[g.incident[s]];
        const int32_t other = int32_t(edge.a == uint32_t(own) ? edge.b : edge.a);
        const double e_other = -(p - model.bodies.com[size_t(other)]).squaredNorm() * inv_two_sigma2;
        cand.push_back({e_other, other});
        e_max = std::max(e_max, e_other);
      }
      for (Candidate& c : cand) c.weight = std::exp(c.weight - e_max);
      std::erase_if(cand, [](const Candidate& c) { return c.weight < kNegligible; });
      const size_t keep = std::min(cand.size(), size_t(kN - 1));
      std::partial_sort(cand.begin(), cand.begin() + ptrdiff_t(keep), cand.end(), heavier);
      const double w_own = std::exp(e_own - e_max);
      double sum = w_own;
      for (size_t j = 0; j < keep; ++j) sum += cand[j].weight;
      wi[0] = float(w_own / sum);
      for (size_t j = 0; j < keep; ++j) ci[j + 1] = cand[j].cluster, wi[j + 1] = float(cand[j].weight / sum);
    }
  });
  return w;
}

SkinningWeights gathered(const SkinningWeights& w, const std::vector<uint32_t>& source) {
  SkinningWeights out;
  out.gaussian_count = source.size();
  out.cluster_count = w.cluster_count;
  out.cluster.resize(source.size() * kN);
  out.weight.resize(source.size() * kN);
  for (size_t j = 0; j < source.size(); ++j)
    for (int s = 0; s < kN; ++s) {
      out.cluster[j * kN + size_t(s)] = w.cluster[size_t(source[j]) * kN + size_t(s)];
      out.weight[j * kN + size_t(s)] = w.weight[size_t(source[j]) * kN + size_t(s)];
    }
  return out;
}

namespace {
// Four floats in one SSE/NEON register (GCC/Clang vector extension, as in apply.cpp).
typedef float v4 __attribute__((vector_size(16)));
inline v4 load4(const float* p) {
  v4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline float sum4(v4 v) { return ((v[0] + v[1]) + v[2]) + v[3]; }

// One cluster's pose re-laid once per call for the blend: the columns of D, t, and the quaternion
// (lane 3 of the columns and t is 0).
struct alignas(16) BlendPose {
  v4 c0, c1, c2, t, q;
};
BlendPose blend_pose(const ClusterPose& P) {
  return {v4{P.d[0], P.d[3], P.d[6], 0}, v4{P.d[1], P.d[4], P.d[7], 0}, v4{P.d[2], P.d[5], P.d[8], 0},
          v4{P.t[0], P.t[1], P.t[2], 0}, load4(P.q)};
}
}  // namespace

void apply_skinned_poses(size_t n, const float* rest_positions, const float* rest_rotations, const SkinningWeights& w,
                         const ClusterPose* poses, float* out_positions, float* out_rotations) {
  if (n == 0) return;
  std::vector<BlendPose> table(w.cluster_count);
  for (size_t k = 0; k < w.cluster_count; ++k) table[k] = blend_pose(poses[k]);
  const BlendPose* T = table.data();
  const int32_t* cl = w.cluster.data();
  const float* wt = w.weight.data();
  parallel_for(n, 16384, [=](size_t b, size_t e) {
    for (size_t i = b; i < e; ++i) {
      const float x = rest_positions[3 * i], y = rest_positions[3 * i + 1], z = rest_positions[3 * i + 2];
      const int32_t* ci = cl + i * kN;
      const float* wi = wt + i * kN;
      // The own cluster first: it sets the hemisphere, so it needs no sign test.
      const BlendPose& O = T[ci[0]];
      const v4 qo = O.q;
      v4 m = wi[0] * (((O.c0 * x + O.c1 * y) + O.c2 * z) + O.t), q = wi[0] * qo;
      for (int s = 1; s < kN; ++s) {
        const float ws = wi[s];
        const BlendPose& P = T[ci[s]];
        m += ws * (((P.c0 * x + P.c1 * y) + P.c2 * z) + P.t);
        q += (sum4(P.q * qo) < 0 ? -ws : ws) * P.q;
      }
      // Divide (not multiply by the reciprocal) so that a single unit quaternion stays bit for bit.
      q /= std::sqrt(sum4(q * q));
      out_positions[3 * i] = x + m[0];
      out_positions[3 * i + 1] = y + m[1];
      out_positions[3 * i + 2] = z + m[2];
      const float* b0 = rest_rotations + 4 * i;
      float* o = out_rotations + 4 * i;
      o[0] = q[0] * b0[0] - q[1] * b0[1] - q[2] * b0[2] - q[3] * b0[3];
      o[1] = q[0] * b0[1] + q[1] * b0[0] + q[2] * b0[3] - q[3] * b0[2];
      o[2] = q[0] * b0[2] - q[1] * b0[3] + q[2] * b0[0] + q[3] * b0[1];
      o[3] = q[0] * b0[3] + q[1] * b0[2] - q[2] * b0[1] + q[3] * b0[0];
    }
  });
}

}  // namespace cine
