#pragma once
// SuperGaussians (paper §3.3.2): supervoxel clustering of the Gaussians by a composite distance of
// position and colour, seeded from a voxel grid, refined a few times, made spatially connected,
// with no empty clusters; and the rigid-body quantities of each cluster (eq. 13, appendix A).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "cine/result.h"
#include "cine/scene.h"

namespace cine {

struct ClusterParams {
  double voxel_size = 0.0;      // seed grid spacing, scene units; 0: bounds diagonal / 20; < 0: "auto", the
                                // coarsest model (voxel and sub-steps) whose estimated error stays under
                                // auto_tolerance (cine/physics/model_estimate.h; build_physics_model decides)
  double color_weight = 1.0;    // composite distance D^2 = (|dp| / voxel)^2 + (color_weight |dc|)^2, dc in [0,1]^3
  int iterations = 4;           // assignment + centre update rounds
  double connect_cell = 0.5;    // connectivity cells are connect_cell * voxel_size wide (26-neighbourhood)
  int min_cluster_size = 4;     // connected pieces smaller than this merge into an adjacent cluster
  double auto_tolerance = 0.02; // "auto": RMS position error allowed, fraction of the RMS motion
  bool adaptive = false;        // finer clusters where the motion strains, coarser where it is rigid or still,
                                // at the uniform grid's cluster count (cine/physics/adaptive_clustering.h)
};
Status check_cluster_params(const ClusterParams& p);  // ranges from project/project_keys.cpp

struct Clustering {
  int cluster_count = 0;
  double voxel_size = 0.0;              // the voxel size used (after the automatic choice)
  double connect_cell_size = 0.0;       // the connectivity cell width used, scene units
  std::vector<int> label;               // (n) cluster of each Gaussian, 0..cluster_count-1
  std::vector<uint32_t> member_start;   // (cluster_count + 1) CSR offsets into members
  std::vector<uint32_t> members;        // (n) Gaussian indices grouped by cluster, ascending within one
  size_t size_of(int k) const { return member_start[k + 1] - member_start[k]; }
};

// Colour of Gaussian i used for clustering: SH DC term + 0.5 clamped to [0, 1] (3 values).
Eigen::Vector3f base_color(const SplatScene& scene, size_t i);

// Clusters the scene. `anchored` (n, optional): Gaussians that never move; they are never mixed
// with moving ones in one cluster. Fails with a message naming the parameter when it is out of range.
Result<Clustering> cluster_gaussians(const SplatScene& scene, const ClusterParams& params,
                                     const std::vector<uint8_t>* anchored = nullptr);

// Every Gaussian in its own cluster (the per-Gaussian reference simulation).
Clustering singleton_clustering(size_t n);
// Fills member_start and members from label and cluster_count.
void build_cluster_members(Clustering& c);

// Rigid-body data of each cluster at rest (all double; K = cluster_count).
struct ClusterBodies {
  std::vector<double> mass;                 // (K) M_k = sum m_i
  std::vector<Eigen::Vector3d> com;         // (K) rest centre of mass, eq. 13, scene units
  std::vector<Eigen::Matrix3d> inertia;     // (K) rest inertia tensor about com (appendix A tensor form,
                                            //     plus each Gaussian's own solid-ellipsoid inertia)
  std::vector<double> count;                // (K) number of Gaussians n_k
  std::vector<Eigen::Vector3d> offset_sum;  // (K) sum_i r_i (unweighted; r_i = p_i - com)
  std::vector<Eigen::Matrix3d> offset_moment;  // (K) sum_i r_i r_i^T (unweighted)
  std::vector<Eigen::Vector3d> mass_offset_sum;     // (K) sum_i m_i r_i (0 up to rounding: com is mass-weighted)
  std::vector<Eigen::Matrix3d> mass_offset_moment;  // (K) sum_i m_i r_i r_i^T
  std::vector<double> radius;               // (K) max_i |r_i| + the Gaussian's confidence radius
  size_t size() const { return mass.size(); }
};

// `own_inertia`: add m_i (q/5)(tr(Sigma_i) I - Sigma_i), the inertia of the uniform solid
// lambda-confidence ellipsoid (q = chi2_3 quantile of `confidence`), so a one-Gaussian cluster
// has a finite rotational inertia.
ClusterBodies cluster_bodies(const SplatScene& scene, const std::vector<double>& masses,
                             const Clustering& clustering, double confidence, bool own_inertia = true);

}  // namespace cine
