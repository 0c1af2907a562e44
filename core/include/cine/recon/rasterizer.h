#pragma once
// The differentiable CPU rasterizer used for training: the 3DGS forward model (DESIGN.md §3, the
// original CUDA rasterizer: EWA projection with Jacobian clamping at 1.3·tan(fov/2), +0.3 dilation,
// radius ceil(3·sqrt(λmax)), near cull z <= 0.2, 16×16 tiles, per-tile depth order with ties by index,
// α = min(0.99, o·exp(power)), skip α < 1/255, stop when T < 1e-4, background) and its analytic
// backward pass. The forward keeps what the backward needs in a ForwardState that is reused across
// iterations (no allocation once warm).
//
// Speed: each splat is evaluated only inside the box where o·G can reach 1/255 (exact: outside it the
// reference skips the pixel too), tiles run in parallel, and per-tile gradient partials are summed per
// Gaussian in tile order, so results are bitwise identical at any thread count.
//
// Pixel convention (as the reference): pixel (x, y) is sampled at (x, y) with the splat centre at
// fx·X/Z + cx − 0.5, fy·Y/Z + cy − 0.5.
#include <cstdint>
#include <vector>

#include "cine/camera.h"
#include "cine/image.h"
#include "cine/recon/splat_gradients.h"
#include "cine/scene.h"

namespace cine::recon {

constexpr int kTileSize = 16;

struct RasterSettings {
  Vec3f background = Vec3f::Ones();
  int sh_degree = -1;  // active SH degree; -1 = the scene's degree
};

// One splat as a tile's inner loop reads it: contiguous, in the tile's depth order.
struct PackedSplat {
  float mx, my;             // centre, pixels
  float A, B, C;            // conic: power = -0.5(A dx² + C dy²) - B dx dy, d = centre - pixel
  float opacity;            // activated
  float r, g, b;            // activated colour (clamped at 0)
  float tau;                // ln(255·opacity)·1.001: outside ½dᵀQd <= tau, alpha < 1/255
  int16_t x0, x1, y0, y1;   // inclusive pixel box where opacity·G >= 1/255 can hold (clipped to image)
};

struct ForwardState {
  int width = 0, height = 0, tiles_x = 0, tiles_y = 0, sh_degree = 0;
  // Per Gaussian (n).
  std::vector<float> cam;          // (n x 3) camera-space centre
  std::vector<float> mean2d;       // (n x 2) pixels
  std::vector<float> cov2d;        // (n x 3) a b c of the dilated 2D covariance
  std::vector<float> conic;        // (n x 3) A B C
  std::vector<float> opacity;      // (n) activated
  std::vector<float> color;        // (n x 3) activated, clamped at 0
  std::vector<uint8_t> clamped;    // (n x 3) 1 where SH colour was below 0
  std::vector<float> dir;          // (n x 3) unit view direction used for SH
  std::vector<int32_t> radius;     // (n) pixels; 0 = not rendered
  std::vector<float> depth;        // (n) view z
  std::vector<int32_t> rect;       // (n x 4) tile rectangle x0 y0 x1 y1 (exclusive max)
  std::vector<int16_t> box;        // (n x 4) pixel box x0 x1 y0 y1 (inclusive)
  std::vector<uint32_t> gauss_offsets;  // (n+1) prefix sums of tiles touched
  std::vector<uint32_t> gauss_entries;  // (entries) entry index of each (Gaussian, tile), tiles ascending
  // Per tile.
  std::vector<uint32_t> tile_offsets;   // (tiles+1)
  std::vector<PackedSplat> entries;     // (entries) in tile order then depth order
  std::vector<uint32_t> entry_gaussian; // (entries)
  // Per pixel.
  std::vector<float> final_T;           // (h x w)
  std::vector<uint32_t> n_contrib;      // (h x w) last contributing entry of the pixel's tile + 1
  Image image;                          // (h x w x 3) rendered colour
  // Scratch.
  std::vector<uint64_t> sort_keys, sort_tmp;
  std::vector<uint32_t> cursor;
  std::vector<float> entry_grads;       // (entries x 9) backward partials
};

// Renders `scene` (raw parameters; quaternions need not be unit) from `camera` into state.image.
void render_forward(const SplatScene& scene, const Camera& camera, const RasterSettings& settings,
                    ForwardState& state);

// Backpropagates dL/dimage (h x w x 3) through the last render_forward of the same scene and camera.
// grads is overwritten (sized like scene). If mean2d_grad is non-null it receives (n x 2) dL/d(centre
// in pixels), the view-space positional gradient 3DGS densifies by.
void render_backward(const SplatScene& scene, const Camera& camera, const RasterSettings& settings,
                     ForwardState& state, const std::vector<float>& dl_dimage, SplatGradients& grads,
                     std::vector<float>* mean2d_grad = nullptr);

}  // namespace cine::recon
