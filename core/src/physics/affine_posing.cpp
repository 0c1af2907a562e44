#include "cine/physics/affine_posing.h"

#include <cmath>

#include "cine/parallel.h"
#include "physics/pose_displacement.h"

namespace cine {

Result<AffineFit> affine_fit(const PhysicsModel& model, const AffineFitParams& params) {
  if (!(params.rotation_weight > 0 && std::isfinite(params.rotation_weight)))
    return fail("affine posing rotation_weight: expected a positive number, found ", params.rotation_weight);
  const size_t K = model.cluster_count();
  const Graph& g = model.graph;
  if (g.node_count != K || g.incident_start.size() != K + 1)
    return fail("affine posing: the cluster graph has ", g.node_count, " nodes for ", K, " clusters");
  AffineFit f;
  f.cluster_count = K;
  f.start.assign(K + 1, 0);
  f.inverse.assign(9 * K, 0.0);
  f.lambda.assign(K, 0.0);
  f.com.resize(3 * K);
  f.fixed.assign(K, 0);
  for (size_t k = 0; k < K; ++k) {
    for (int c = 0; c < 3; ++c) f.com[3 * k + size_t(c)] = model.bodies.com[k][c];
    f.fixed[k] = !model.pinned.empty() && model.pinned[k];
    f.start[k + 1] = f.start[k] + (g.incident_start[k + 1] - g.incident_start[k]);
  }
  f.neighbour.resize(f.start[K]);
  f.offset.resize(3 * size_t(f.start[K]));
  for (size_t k = 0; k < K; ++k) {
    Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
    double spread = 0;
    uint32_t slot = f.start[k];
    for (uint32_t s = g.incident_start[k]; s < g.incident_start[k + 1]; ++s, ++slot) {
      const GraphEdge& e = g.edges[g.incident[s]];
      const uint32_t j = e.a == uint32_t(k) ? e.b : e.a;
      const Vec3d r = model.bodies.com[j] - model.bodies.com[k];
      f.neighbour[slot] = j;
      for (int c = 0; c < 3; ++c) f.offset[3 * size_t(slot) + size_t(c)] = r[c];
      normal += r * r.transpose();
      spread += r.squaredNorm();
    }
    const uint32_t count = f.start[k + 1] - f.start[k];
    // Without neighbours the fit is the rigid pose: any positive lambda gives D' = D.
    const double lambda = count ? params.rotation_weight * spread / count : 1.0;
    f.lambda[k] = lambda;
    const Eigen::Matrix3d inv = (normal + lambda * Eigen::Matrix3d::Identity()).inverse();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) f.inverse[9 * k + size_t(3 * r + c)] = inv(r, c);
  }
  return f;
}

void affine_cluster_poses(const AffineFit& f, const ClusterPose* rigid, ClusterPose* out) {
  parallel_for(f.cluster_count, 256, [&](size_t b, size_t e) {
    for (size_t k = b; k < e; ++k) {
      out[k] = rigid[k];
      if (f.fixed[k]) continue;
      const double* ck = &f.com[3 * k];
      const Vec3d uk = pose_displacement(rigid[k], ck);
      Eigen::Matrix3d B;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) B(r, c) = f.lambda[k] * double(rigid[k].d[3 * r + c]);
      for (uint32_t s = f.start[k]; s < f.start[k + 1]; ++s) {
        const uint32_t j = f.neighbour[s];
        const Vec3d du = pose_displacement(rigid[j], &f.com[3 * size_t(j)]) - uk;
        const Vec3d r(f.offset[3 * size_t(s)], f.offset[3 * size_t(s) + 1], f.offset[3 * size_t(s) + 2]);
        B += du * r.transpose();
      }
      const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> inv(&f.inverse[9 * k]);
      const Eigen::Matrix3d D = B * inv;
      const Vec3d t = uk - D * Vec3d(ck[0], ck[1], ck[2]);
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) out[k].d[3 * r + c] = float(D(r, c));
        out[k].t[r] = float(t[r]);
      }
    }
  });
}

}  // namespace cine
