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
// tile where alpha >= 1/255 is possible: per row, the span of the ellipse
// power >= -(ln(255 opacity) + 1), one pixel wider; exp is only evaluated where power is above
// -ln(255 opacity) - 0.01. Elsewhere the reference computes alpha < 1/255 and skips, so the result is the same
// (the margins are far above float rounding; ill-conditioned conics use the whole tile). tests/core/render/raster_cpu_test.cpp checks this against a literal per-pixel loop.
#include <algorithm>
#include <cmath>

#include "cine/parallel.h"
#include "cine/render/raster_cpu.h"

namespace cine {
namespace {

constexpr int kTilePixels = kTileSize * kTileSize;

struct PixelBox {
  int x0, y0, x1, y1;  // [x0, x1) x [y0, y1), image pixels
};

// Pixels of a tile where a Gaussian can reach alpha >= 1/255: the ellipse
// a dx^2 + 2 b dx dy + c dy^2 <= 2 tau', tau' = ln(255 opacity) + 1 (a margin of 1 in power), as a
// box of rows and per row a span of columns, each one pixel wider than the ellipse.
class Reach {
 public:
  // log_255_opacity = ln(255 opacity) > 0.
  Reach(const ProjectedSplat& s, double log_255_opacity, const PixelBox& tile) : tile_(tile), box_(tile) {
    a_ = s.conic[0], b_ = s.conic[1], c_ = s.conic[2];
    mx_ = s.mean2d[0], my_ = s.mean2d[1];
    const double det = a_ * c_ - b_ * b_;
    tau2_ = 2.0 * (log_255_opacity + 1.0);
    // Condition of the conic: beyond ~1e4 float rounding in power could exceed the margin.
    const double trace = a_ + c_;
    if (!(det > 0.0) || !(a_ > 0.0) || trace * trace > 4e4 * det) return;  // whole tile
    exact_ = true;
    neg_det_ = -det;
    const double ey = std::sqrt(tau2_ * a_ / det) + 1.0;
    box_.y0 = clamp_floor(my_ - ey, tile.y0, tile.y1);
    box_.y1 = clamp_floor(my_ + ey + 1.0, tile.y0, tile.y1);
  }
  int y0() const { return box_.y0; }
  int y1() const { return box_.y1; }
  // Columns [x0, x1) of row py to visit.
  void row(int py, int& x0, int& x1) const {
    x0 = tile_.x0, x1 = tile_.x1;
    if (!exact_) return;
    const double dy = my_ - double(py);
    const double disc = dy * dy * neg_det_ + a_ * tau2_;  // (b dy)^2 - a (c dy^2 - 2 tau')
    if (disc < 0.0) {
      x1 = x0;
      return;
    }
    const double root = std::sqrt(disc), centre = mx_ + b_ * dy / a_;  // px = mx - dx
    x0 = clamp_floor(centre - root / a_ - 1.0, tile_.x0, tile_.x1);
    x1 = clamp_floor(centre + root / a_ + 2.0, tile_.x0, tile_.x1);
  }

 private:
  static int clamp_floor(double v, int lo, int hi) { return int(std::clamp(std::floor(v), double(lo), double(hi))); }
  PixelBox tile_, box_;
  bool exact_ = false;
  double a_ = 0, b_ = 0, c_ = 0, mx_ = 0, my_ = 0, tau2_ = 0, neg_det_ = 0;
};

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
        // The list is in depth order, the splats in index order: fetch ahead to hide the misses.
        if (j + 8 < count) __builtin_prefetch(&splats[bins.ids[first + j + 8]]);
        const ProjectedSplat& s = splats[bins.ids[first + j]];
        // alpha <= opacity everywhere (exp(power) <= 1 for power <= 0): never reaches 1/255.
        if (!(s.opacity >= kMinAlpha)) continue;  // (also drops a NaN opacity)
        const float a = s.conic[0], b = s.conic[1], c = s.conic[2], op = s.opacity;
        const double log_255_opacity = std::log(255.0 * double(op));
        const Reach reach(s, log_255_opacity, box);
        // Below this power, op exp(power) < (1/255) e^-0.01: skipped without calling exp (the
        // 1% margin dwarfs the rounding of exp and the product, so no decision changes).
        const float no_reach = -float(log_255_opacity) - 0.01f;
        for (int py = reach.y0(); py < reach.y1(); ++py) {
          const float dy = s.mean2d[1] - float(py);
          int x0, x1;
          reach.row(py, x0, x1);
          for (int px = x0; px < x1; ++px) {
            const int p = (py - box.y0) * tile_w + (px - box.x0);
            if (done[p]) continue;
            const float dx = s.mean2d[0] - float(px);
            const float power = -0.5f * (a * dx * dx + c * dy * dy) - b * dx * dy;
            if (power > 0.0f || power < no_reach) continue;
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
