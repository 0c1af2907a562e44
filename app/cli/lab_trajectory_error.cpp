// Position and local (neighbour-pair) error of a posed trajectory against a reference trajectory.
#include <cmath>

#include "cine/physics/pose_update.h"
#include "lab.h"

namespace cine::lab {

void pose_scene(const SplatScene& rest, const Posing& how, const LoopTrajectory& loop, size_t frame, float* positions,
                float* rotations) {
  const std::vector<ClusterPose>& poses = loop.poses[frame];
  if (how.secondary) {
    apply_cluster_poses_offset(rest.size(), rest.positions.data(), rest.rotations.data(),
                               how.model->clustering.label.data(), poses.data(), how.secondary->offset[frame].data(),
                               positions, rotations);
    return;
  }
  std::vector<ClusterPose> fitted;
  const ClusterPose* use = poses.data();
  if (how.affine) {
    fitted.resize(poses.size());
    affine_cluster_poses(*how.affine, poses.data(), fitted.data());
    use = fitted.data();
  }
  if (how.relax)
    apply_relaxed_poses(*how.relax, rest.positions.data(), rest.rotations.data(), how.skin, use, positions, rotations);
  else if (how.skin)
    apply_skinned_poses(rest.size(), rest.positions.data(), rest.rotations.data(), *how.skin, use, positions, rotations);
  else
    apply_cluster_poses(rest.size(), rest.positions.data(), rest.rotations.data(), how.model->clustering.label.data(),
                        use, positions, rotations);
}

TrajectoryErrors trajectory_errors(const SplatScene& rest, const Graph& pairs, const Posing& how_a,
                                   const LoopTrajectory& a, const Posing& how_b, const LoopTrajectory& b) {
  const size_t n = rest.size();
  std::vector<float> pa(3 * n), pb(3 * n), qa(4 * n), qb(4 * n);
  TrajectoryErrors e;
  size_t count = 0, pair_count = 0;
  const float* r = rest.positions.data();
  const size_t frames = std::min(a.poses.size(), b.poses.size());
  for (size_t f = 0; f < frames; ++f) {
    pose_scene(rest, how_a, a, f, pa.data(), qa.data());
    pose_scene(rest, how_b, b, f, pb.data(), qb.data());
    for (size_t i = 0; i < 3 * n; ++i) {
      e.position += double(pa[i] - pb[i]) * double(pa[i] - pb[i]);
      e.displacement += double(pb[i] - r[i]) * double(pb[i] - r[i]);
    }
    for (const GraphEdge& g : pairs.edges)
      for (size_t c = 0; c < 3; ++c) {
        const size_t i = 3 * g.a + c, j = 3 * g.b + c;
        const double da = double(pa[i]) - pa[j], db = double(pb[i]) - pb[j], d0 = double(r[i]) - r[j];
        e.local += (da - db) * (da - db);
        e.local_motion += (db - d0) * (db - d0);
      }
    count += n, pair_count += pairs.edges.size();
  }
  if (count) e.position = std::sqrt(e.position / double(count)), e.displacement = std::sqrt(e.displacement / double(count));
  if (pair_count) e.local = std::sqrt(e.local / double(pair_count)), e.local_motion = std::sqrt(e.local_motion / double(pair_count));
  return e;
}

}  // namespace cine::lab
