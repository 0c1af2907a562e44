#pragma once
// The CPU reference renderer: the 3DGS forward model exactly as the original CUDA rasterizer
// (graphdeco-inria/diff-gaussian-rasterization, forward.cu) computes it, see ../shared/DESIGN.md §3
// and docs/rendering-cpu.md. Every faster renderer is checked against this one.
//
// Three stages, each public so that the GPU renderer and the reconstruction backward pass can
// mirror them step by step:
//   1. preprocess_splats: per Gaussian, view transform, near cull, EWA projection, conic, radius,
//      tile rectangle, colour from SH                                   -> ProjectedSplat
//   2. bin_splats: per 16x16 tile, the list of Gaussians touching it, sorted front to back
//      (by view depth, ties by Gaussian index)                          -> TileBins
//   3. composite_tiles: per pixel, front-to-back alpha blending        -> RenderResult
// Pixel coordinates: pixel (px, py) is sampled at the point (px, py) ("pixel-index coordinates",
// pixf in the reference). A camera point projects to u = fx x/z + cx - 0.5, v = fy y/z + cy - 0.5,
// because Camera's principal point is in continuous coordinates where pixel centres are at +0.5
// (cx = W/2 is the image centre); for cx = W/2 this is the reference's ndc2Pix(ndc, W) =
// ((ndc + 1) W - 1) / 2, so a centre on the optical axis lands at ((W-1)/2, (H-1)/2).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "cine/camera.h"
#include "cine/image.h"
#include "cine/render/splat_constants.h"
#include "cine/scene.h"

namespace cine {


// One Gaussian after stage 1. Plain floats (no Eigen) so the layout is easy to mirror on the GPU.
struct ProjectedSplat {
  float mean2d[2] = {0, 0};   // projected centre, pixel-index coordinates (see above)
  float cov2d[3] = {0, 0, 0}; // 2D covariance (xx, xy, yy) including the +0.3 dilation, pixels^2
  float conic[3] = {0, 0, 0}; // its inverse (a, b, c): [[a b] [b c]], 1 / pixels^2
  float depth = 0;            // view-space z, scene units (the sort key)
  float rgb[3] = {0, 0, 0};   // colour from SH for this camera, >= 0
  float opacity = 0;          // sigmoid(opacity logit), in (0, 1)
  int radius = 0;             // ceil(3 sqrt(lambda_max)), pixels; 0 = culled (nothing else is set)
  int tile_min[2] = {0, 0};   // tiles touched: [tile_min, tile_max) in x and y; empty if culled
  int tile_max[2] = {0, 0};
  bool rgb_clamped[3] = {false, false, false};  // channel clamped at 0 (zero gradient)

  bool visible() const { return radius > 0; }
  int tiles_touched() const { return (tile_max[0] - tile_min[0]) * (tile_max[1] - tile_min[1]); }
};

// Stage 1 for one Gaussian.
ProjectedSplat project_splat(const SplatScene& scene, size_t i, const Camera& camera);
// Stage 1 for all Gaussians (parallel over Gaussians; out is resized to scene.size()).
void preprocess_splats(const SplatScene& scene, const Camera& camera, std::vector<ProjectedSplat>& out);

// Tiles of an image: ceil(W / 16) x ceil(H / 16), row-major.
struct TileGrid {
  int tiles_x = 0, tiles_y = 0;
  static TileGrid for_image(int width, int height) {
    return {(width + kTileSize - 1) / kTileSize, (height + kTileSize - 1) / kTileSize};
  }
  int count() const { return tiles_x * tiles_y; }
};

// Stage 2. Tile t's Gaussians are ids[offsets[t] .. offsets[t+1]), front to back.
struct TileBins {
  TileGrid grid;
  std::vector<uint32_t> offsets;  // (tiles + 1), into ids
  std::vector<uint32_t> ids;      // (total tile-Gaussian pairs), Gaussian indices
};
void bin_splats(const std::vector<ProjectedSplat>& splats, const TileGrid& grid, TileBins& bins);
// The same, reusing `keys` as scratch space (its allocation survives between frames).
void bin_splats(const std::vector<ProjectedSplat>& splats, const TileGrid& grid, TileBins& bins,
                std::vector<uint64_t>& keys);

struct RenderOptions {
  Eigen::Vector3f background = Eigen::Vector3f::Zero();  // colour added with weight T_final
  bool normalize_depth = false;  // depth / alpha (0 where alpha = 0) instead of sum z alpha T
  bool keep_intermediates = false;  // fill RenderResult::splats, bins, last_contributor
};

struct RenderTimings {
  double preprocess_s = 0, binning_s = 0, composite_s = 0;  // wall-clock seconds per stage
  double total() const { return preprocess_s + binning_s + composite_s; }
};

struct RenderResult {
  Image color;   // (H x W x 3): sum rgb alpha T + T_final background
  Image alpha;   // (H x W x 1): 1 - T_final
  Image depth;   // (H x W x 1): sum z alpha T (scene units), or divided by alpha if normalize_depth
  RenderTimings timings;
  size_t visible_splats = 0;    // Gaussians that passed stage 1
  size_t tile_pairs = 0;        // total entries in the tile lists
  // Only with keep_intermediates (what a backward pass needs):
  std::vector<ProjectedSplat> splats;
  TileBins bins;
  Image final_t;                          // (H x W x 1): T_final
  std::vector<uint32_t> last_contributor; // (H x W): 1-based position in the pixel's tile list of
                                          // the last Gaussian blended (0: none), as n_contrib
};

// Stage 3: composites the binned splats into result.color / alpha / depth (and final_t,
// last_contributor when keep_intermediates). Parallel over tiles; each tile's pixels are written
// by one task only, so the output is identical at any thread count.
void composite_tiles(const std::vector<ProjectedSplat>& splats, const TileBins& bins, int width,
                     int height, const RenderOptions& options, RenderResult& result);

// All three stages.
RenderResult render_cpu(const SplatScene& scene, const Camera& camera, const RenderOptions& options = {});

// Buffers of stages 1-2 kept between frames: rendering many frames with one workspace avoids
// re-allocating (and page-faulting) ~100 bytes per Gaussian each frame. Same output bits.
struct RenderWorkspace {
  std::vector<ProjectedSplat> splats;
  TileBins bins;
  std::vector<uint64_t> keys;
};
// With keep_intermediates, splats and bins are copied into the result (the workspace keeps its own).
RenderResult render_cpu(const SplatScene& scene, const Camera& camera, const RenderOptions& options,
                        RenderWorkspace& workspace);

}  // namespace cine
