// Stage 2 of the CPU reference renderer: per-tile lists of Gaussians sorted front to back.
// The reference duplicates each Gaussian once per touched tile with the key (tile << 32 | depth
// bits) and radix-sorts the keys stably; duplicates are emitted in Gaussian order, so equal depths
// stay in index order. Here: a counting sort by tile (prefix sums of tile counts, scattered in
// Gaussian order), then per tile a sort of (depth bits << 32 | index), which is the same order.
#include <algorithm>
#include <cstring>

#include "cine/parallel.h"
#include "cine/render/raster_cpu.h"

namespace cine {
namespace {

uint32_t float_bits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;  // depths are > 0.2, so the bit patterns order like the floats
}

}  // namespace

void bin_splats(const std::vector<ProjectedSplat>& splats, const TileGrid& grid, TileBins& bins) {
  std::vector<uint64_t> keys;
  bin_splats(splats, grid, bins, keys);
}

void bin_splats(const std::vector<ProjectedSplat>& splats, const TileGrid& grid, TileBins& bins,
                std::vector<uint64_t>& keys) {
  const size_t tiles = size_t(grid.count());
  bins.grid = grid;
  bins.offsets.assign(tiles + 1, 0);
  // Tile histogram (serial: it is a cheap pass and keeps the order trivially deterministic).
  uint32_t* count = bins.offsets.data() + 1;
  for (const ProjectedSplat& s : splats) {
    if (!s.visible()) continue;
    for (int ty = s.tile_min[1]; ty < s.tile_max[1]; ++ty)
      for (int tx = s.tile_min[0]; tx < s.tile_max[0]; ++tx) ++count[size_t(ty) * grid.tiles_x + tx];
  }
  for (size_t t = 0; t < tiles; ++t) bins.offsets[t + 1] += bins.offsets[t];
  const size_t total = bins.offsets[tiles];

  // Scatter sort keys in Gaussian order.
  keys.resize(total);
  std::vector<uint32_t> cursor(bins.offsets.begin(), bins.offsets.end() - 1);
  for (size_t i = 0; i < splats.size(); ++i) {
    const ProjectedSplat& s = splats[i];
    if (!s.visible()) continue;
    const uint64_t key = (uint64_t(float_bits(s.depth)) << 32) | uint64_t(i);
    for (int ty = s.tile_min[1]; ty < s.tile_max[1]; ++ty)
      for (int tx = s.tile_min[0]; tx < s.tile_max[0]; ++tx) keys[cursor[size_t(ty) * grid.tiles_x + tx]++] = key;
  }

  // Per-tile sorts are independent; keys are unique (they contain the index), so any sort
  // algorithm gives the same order.
  bins.ids.resize(total);
  parallel_for(tiles, 8, [&](size_t begin, size_t end) {
    for (size_t t = begin; t < end; ++t) {
      uint64_t* first = keys.data() + bins.offsets[t];
      uint64_t* last = keys.data() + bins.offsets[t + 1];
      std::sort(first, last);
      uint32_t* ids = bins.ids.data() + bins.offsets[t];
      for (uint64_t* k = first; k != last; ++k) *ids++ = uint32_t(*k & 0xffffffffu);
    }
  });
}

}  // namespace cine
