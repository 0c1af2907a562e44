#pragma once
// Adaptive density control as 3DGS does it: clone small / split large Gaussians whose accumulated
// view-space positional gradient is large, prune transparent and oversized ones, reset opacity,
// all under a cap on the count.
#include <cstddef>
#include <vector>

#include "cine/recon/adam.h"
#include "cine/rng.h"
#include "cine/scene.h"

namespace cine::recon {

struct DensifyStats {
  std::vector<float> grad_accum;  // (n) sum over views of |dL/d centre| in NDC units
  std::vector<float> denom;       // (n) number of views the Gaussian was rendered in
  std::vector<float> max_radii;   // (n) largest screen radius seen, pixels
  void reset(size_t n) { grad_accum.assign(n, 0.f), denom.assign(n, 0.f), max_radii.assign(n, 0.f); }
  // Adds one view: mean2d_grad (n x 2) in pixels, radii (n) pixels (0 = not rendered).
  void add_view(const std::vector<float>& mean2d_grad, const std::vector<int32_t>& radii, int width, int height);
};

struct DensifyConfig {
  float grad_threshold = 2e-4f;   // on the mean NDC gradient norm
  float percent_dense = 0.01f;    // clone if max scale <= percent_dense·extent, else split
  float min_opacity = 0.005f;     // prune below
  float extent = 1.f;             // scene extent (world units)
  float max_screen_size = 0.f;    // prune if max radius exceeds this (pixels); 0 = off
  float max_world_scale = 0.1f;   // with max_screen_size on: prune if max scale > this·extent
  size_t max_gaussians = 1000000; // cap: densification never exceeds it
};

struct DensifyReport {
  size_t cloned = 0, split = 0, pruned = 0;
};

// Densifies then prunes; the Adam moments follow their Gaussians (new ones start at zero); stats are
// reset for the new count. New Gaussians are appended after the kept ones in index order.
DensifyReport densify_and_prune(SplatScene& params, AdamState& adam, DensifyStats& stats, const DensifyConfig& config,
                                Rng& rng);

// Prune only (no densification): removes Gaussians with opacity below min_opacity.
size_t prune_transparent(SplatScene& params, AdamState& adam, DensifyStats& stats, float min_opacity);

// opacity = min(opacity, max_opacity) for every Gaussian, and its Adam moments cleared.
void reset_opacity(SplatScene& params, AdamState& adam, float max_opacity = 0.01f);

}  // namespace cine::recon
