// Stage 3 of the CPU reference renderer (renderCUDA in the 3DGS reference): per pixel, the tile's
// Gaussians front to back,
//   power = -0.5 (a dx^2 + c dy^2) - b dx dy,  dx = mean - pixel; skip power > 0
//   alpha = min(0.99, opacity exp(power));  skip alpha < 1/255
//   if T (1 - alpha) < 1e-4: the pixel is done (this Gaussian is not blended)
//   C += rgb alpha T;  T *= 1 - alpha
// and out = C + T background. The same float operations in the same order as the reference.
//
// Speed without changing a bit: the loop runs Gaussian-outer, pixel-inner over the tile (each
// pixel still sees the Gaussians in list order), and a Gaussian visits only the pixels of its
// tile where alpha >= 1/255 is possible: a box around the ellipse power >= -(ln(255 opacity) + 1),
// one pixel wider. Outside it the reference computes alpha < 1/255 and skips, so the result is
// the same (the margin of 1 in power is far above float rounding; ill-conditioned conics use the
// whole tile). tests/core/raster_cpu_test.cpp checks this against a literal per-pixel loop.
#include <algorithm>
#include <cmath>

#include "cine/parallel.h"
#include "cine/raster_cpu.h"

namespace cine {
namespace {

constexpr int kTilePixels = kTileSize * kTileSize;

struct PixelBox {
  int x0, y0, x1, y1;  // [x0, x1) x [y0, y1), image pixels
};

// Pixels of `tile` where this Gaussian can reach alpha >= 1/255.
PixelBox reach_box(const ProjectedSplat& s, const PixelBox& tile) {
  const double a = s.conic[0], b = s.conic[1], c = s.conic[2];
  const double det = a * c - b * b;
  const double tau = std::log(255.0 * double(s.opacity)) + 1.0;  // power threshold, with margin
  // Condition of the conic: beyond ~1e4 float rounding in power could exceed the margin.
  const double trace = a + c;
  if (!(det > 0.0) || !(a > 0.0) || trace * trace > 4e4 * det) return tile;
  const double ex = std::sqrt(2.0 * tau * c / det) + 1.0;
  const double ey = std::sqrt(2.0 * tau * a / det) + 1.0;
  const double mx = s.mean2d[0], my = s.mean2d[1];
  auto lo = [](double v, int min_v, int max_v) { return int(std::clamp(std::floor(v), double(min_v), double(max_v))); };
  PixelBox box;
  box.x0 = lo(mx - ex, tile.x0, tile.x1);
  box.x1 = lo(mx + ex + 1.0, tile.x0, tile.x1);
  box.y0 = lo(my - ey, tile.y0, tile.y1);
  box.y1 = lo(my + ey + 1.0, tile.y0, tile.y1);
  return box;
}

}  // namespace

void composite_tiles(const std::vector<ProjectedSplat>& splats, const TileBins& bins, int width,
                     int height, const RenderOptions& options, RenderResult& result) {
  result.color = Image(width, height, 3);
  result.alpha = Image(width, height, 1);
  result.depth = Image(width, height, 1);
  const bool keep = options.keep_intermediates;
  if (keep) {
    result.final_t = Image(width, height, 1);
    result.last_contributor.assign(size_t(width) * height, 0u);
  }
  const TileGrid grid = bins.grid;
  const float bg[3] = {options.background[0], options.background[1], options.background[2]};

  parallel_for(size_t(grid.count()), 1, [&](size_t begin, size_t end) {
    // Per-tile accumulators on the stack: no allocation per pixel or per tile.
    float T[kTilePixels], C[kTilePixels][3], D[kTilePixels];
    uint32_t last[kTilePixels];
    bool done[kTilePixels];
    for (size_t tile = begin; tile < end; ++tile) {
      const int tx = int(tile % size_t(grid.tiles_x)), ty = int(tile / size_t(grid.tiles_x));
      const PixelBox box{tx * kTileSize, ty * kTileSize, std::min(width, (tx + 1) * kTileSize),
                         std::min(height, (ty + 1) * kTileSize)};
      const int tile_w = box.x1 - box.x0;
      const int pixels = tile_w * (box.y1 - box.y0);
      std::fill(T, T + pixels, 1.0f);
      std::fill(&C[0][0], &C[0][0] + 3 * pixels, 0.0f);
      std::fill(D, D + pixels, 0.0f);
      std::fill(last, last + pixels, 0u);
      std::fill(done, done + pixels, false);
      int n_done = 0;

      const uint32_t first = bins.offsets[tile], count = bins.offsets[tile + 1] - first;
      for (uint32_t j = 0; j < count && n_done < pixels; ++j) {
        const ProjectedSplat& s = splats[bins.ids[first + j]];
        // alpha <= opacity everywhere (exp(power) <= 1 for power <= 0): never reaches 1/255.
        if (s.opacity < kMinAlpha) continue;
        const PixelBox r = reach_box(s, box);
        const float a = s.conic[0], b = s.conic[1], c = s.conic[2], op = s.opacity;
        for (int py = r.y0; py < r.y1; ++py) {
          const float dy = s.mean2d[1] - float(py);
          for (int px = r.x0; px < r.x1; ++px) {
            const int p = (py - box.y0) * tile_w + (px - box.x0);
            if (done[p]) continue;
            const float dx = s.mean2d[0] - float(px);
            const float power = -0.5f * (a * dx * dx + c * dy * dy) - b * dx * dy;
            if (power > 0.0f) continue;
            const float alpha = std::min(kMaxAlpha, op * std::exp(power));
            if (alpha < kMinAlpha) continue;
            const float test_T = T[p] * (1 - alpha);
            if (test_T < kTransmittanceStop) {
              done[p] = true;
              ++n_done;
              continue;
            }
            for (int ch = 0; ch < 3; ++ch) C[p][ch] += s.rgb[ch] * alpha * T[p];
            D[p] += s.depth * alpha * T[p];
            T[p] = test_T;
            last[p] = j + 1;
          }
        }
      }

      for (int py = box.y0; py < box.y1; ++py) {
        for (int px = box.x0; px < box.x1; ++px) {
          const int p = (py - box.y0) * tile_w + (px - box.x0);
          for (int ch = 0; ch < 3; ++ch) result.color.at(px, py, ch) = C[p][ch] + T[p] * bg[ch];
          const float alpha = 1.0f - T[p];
          result.alpha.at(px, py, 0) = alpha;
          result.depth.at(px, py, 0) = options.normalize_depth ? (alpha > 0.f ? D[p] / alpha : 0.f) : D[p];
          if (keep) {
            result.final_t.at(px, py, 0) = T[p];
            result.last_contributor[size_t(py) * width + px] = last[p];
          }
        }
      }
    }
  });
}

}  // namespace cine
