#include "cine/physics/adaptive_clustering.h"

#include <algorithm>
#include <cmath>

#include "cine/physics/cluster_order.h"

namespace cine {
namespace {

constexpr int kLevels = 6;
// Voxel factor of each level: 2^(1 - level / 2).
double level_factor(int level) { return std::pow(2.0, 1.0 - 0.5 * level); }

std::vector<int> strain_levels(const std::vector<float>& strain) {
  std::vector<float> moving;
  for (float g : strain)
    if (g > 0) moving.push_back(g);
  std::vector<int> level(strain.size(), 0);
  if (moving.empty()) return level;
  std::nth_element(moving.begin(), moving.begin() + moving.size() / 2, moving.end());
  const double median = moving[moving.size() / 2];
  for (size_t i = 0; i < strain.size(); ++i) {
    if (!(strain[i] > 0)) continue;  // nothing moves here: the coarsest level
    const double factor = std::pow(double(strain[i]) / median, -0.4);
    // nearest level in log2: factor = 2^(1 - l/2)  =>  l = 2 (1 - log2 factor)
    level[i] = std::clamp(int(std::lround(2.0 * (1.0 - std::log2(factor)))), 0, kLevels - 1);
  }
  return level;
}

// Each level clustered on its own at base x its factor; labels offset level by level.
Result<Clustering> cluster_levels(const SplatScene& scene, const ClusterParams& params, const std::vector<uint8_t>* anchored,
                                  const std::vector<int>& level, double base) {
  Clustering out;
  out.label.assign(scene.size(), 0);
  out.voxel_size = base;
  for (int l = 0; l < kLevels; ++l) {
    std::vector<uint32_t> keep;
    for (size_t i = 0; i < scene.size(); ++i)
      if (level[i] == l) keep.push_back(uint32_t(i));
    if (keep.empty()) continue;
    const SplatScene part = gathered(scene, keep);
    std::vector<uint8_t> part_anchored;
    if (anchored)
      for (uint32_t i : keep) part_anchored.push_back((*anchored)[i]);
    ClusterParams p = params;
    p.voxel_size = base * level_factor(l);
    p.adaptive = false;
    auto c = cluster_gaussians(part, p, anchored ? &part_anchored : nullptr);
    if (!c) return c.error();
    for (size_t j = 0; j < keep.size(); ++j) out.label[keep[j]] = out.cluster_count + c->label[j];
    out.cluster_count += c->cluster_count;
    if (l == 0 || out.connect_cell_size == 0) out.connect_cell_size = c->connect_cell_size;
  }
  build_cluster_members(out);
  return out;
}

}  // namespace

Result<Clustering> adaptive_clustering(const SplatScene& scene, const ClusterParams& params,
                                       const std::vector<uint8_t>* anchored, const std::vector<float>& strain,
                                       size_t target_count) {
  if (strain.size() != scene.size())
    return fail("adaptive clustering: expected one strain value per Gaussian (", scene.size(), "), found ", strain.size());
  const std::vector<int> level = strain_levels(strain);
  double base = params.voxel_size > 0 ? params.voxel_size : std::max(1e-6, double(scene.bounds().size().norm()) / 20.0);
  Result<Clustering> best = fail("adaptive clustering: not run");
  double best_gap = 1e300;
  // The count falls roughly as the voxel's 2.5th power (surfaces to volumes): secant-like steps until
  // the target is bracketed, then bisection in log(base) between the nearest bases on either side.
  // The count is a step function of the base, so secant steps alone can overshoot back and forth.
  double finer = 0, coarser = 0;  // bases known to give more / fewer clusters than the target
  for (int round = 0; round < 16; ++round) {
    auto c = cluster_levels(scene, params, anchored, level, base);
    if (!c) return c.error();
    const double count = std::max(1, c->cluster_count), gap = std::abs(count / double(target_count) - 1.0);
    if (gap < best_gap) best_gap = gap, best = std::move(c);
    if (best_gap <= 0.03 || target_count == 0) break;
    if (count > double(target_count)) finer = finer > 0 ? std::max(finer, base) : base;
    else coarser = coarser > 0 ? std::min(coarser, base) : base;
    if (finer > 0 && coarser > 0) {
      if (coarser / finer < 1.0 + 1e-6) break;  // the step between two counts: nothing nearer to find
      base = std::sqrt(finer * coarser);
    } else {
      base *= std::pow(count / double(target_count), 1.0 / 2.5);
    }
  }
  return best;
}

}  // namespace cine
