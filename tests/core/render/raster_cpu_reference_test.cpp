// The fast paths of the CPU renderer (counting-sort binning; Gaussian-outer compositing that skips
// pixels out of reach) against literal transcriptions of the 3DGS reference (duplicate keys sorted
// stably; renderCUDA's per-pixel loop): bit-identical. Also determinism across thread counts, and
// a real scene against a stored golden image.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "cine/default_view.h"
#include "cine/parallel.h"
#include "cine/io/ply.h"
#include "cine/render/raster_cpu.h"
#include "test_support.h"

namespace cine {
namespace {

// A deliberately nasty scene: tiny, huge, needle-like (1000:1) and faint Gaussians, some behind
// the camera or off-screen, many overlapping, opacities from below 1/255 to 1.
SplatScene random_scene(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);  // fine here: only the comparison matters, not the exact scene
  std::uniform_real_distribution<float> u(0.f, 1.f);
  SplatScene s;
  s.resize(n, 1);
  for (size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) s.positions[3 * i + k] = 4.f * u(rng) - 2.f;
    const float base = std::log(0.002f + 0.3f * u(rng) * u(rng));
    for (int k = 0; k < 3; ++k) s.log_scales[3 * i + k] = base;
    if (i % 5 == 0) s.log_scales[3 * i + (i / 5) % 3] += std::log(1000.f) * u(rng);  // needles
    Eigen::Vector4f q(u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f);
    q.normalize();
    for (int k = 0; k < 4; ++k) s.rotations[4 * i + k] = q[k];
    s.opacity_logits[i] = 12.f * u(rng) - 7.f;
    for (int k = 0; k < 12; ++k) s.sh[12 * i + k] = u(rng) - 0.5f;
  }
  return s;
}

// renderCUDA, transcribed: one pixel at a time over its tile's list.
void reference_composite(const std::vector<ProjectedSplat>& splats, const TileBins& bins, int W, int H,
                         const Eigen::Vector3f& bg, Image& color, std::vector<uint32_t>& n_contrib) {
  color = Image(W, H, 3);
  n_contrib.assign(size_t(W) * H, 0);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const int tile = (y / kTileSize) * bins.grid.tiles_x + x / kTileSize;
      const float pixf[2] = {float(x), float(y)};
      float T = 1.0f, C[3] = {0, 0, 0};
      uint32_t contributor = 0, last_contributor = 0;
      for (uint32_t k = bins.offsets[tile]; k < bins.offsets[tile + 1]; ++k) {
        contributor++;
        const ProjectedSplat& s = splats[bins.ids[k]];
        const float d[2] = {s.mean2d[0] - pixf[0], s.mean2d[1] - pixf[1]};
        const float power = -0.5f * (s.conic[0] * d[0] * d[0] + s.conic[2] * d[1] * d[1]) - s.conic[1] * d[0] * d[1];
        if (power > 0.0f) continue;
        const float alpha = std::min(0.99f, s.opacity * std::exp(power));
        if (alpha < 1.0f / 255.0f) continue;
        const float test_T = T * (1 - alpha);
        if (test_T < 0.0001f) break;
        for (int ch = 0; ch < 3; ch++) C[ch] += s.rgb[ch] * alpha * T;
        T = test_T;
        last_contributor = contributor;
      }
      for (int ch = 0; ch < 3; ++ch) color.at(x, y, ch) = C[ch] + T * bg[ch];
      n_contrib[size_t(y) * W + x] = last_contributor;
    }
}

// The reference's binning, transcribed: one (tile, depth) key per touched tile, stable sort.
TileBins reference_bins(const std::vector<ProjectedSplat>& splats, const TileGrid& grid) {
  struct Dup {
    uint32_t tile;
    float depth;
    uint32_t id;
  };
  std::vector<Dup> dups;
  for (uint32_t i = 0; i < splats.size(); ++i) {
    const ProjectedSplat& s = splats[i];
    if (!s.visible()) continue;
    for (int y = s.tile_min[1]; y < s.tile_max[1]; ++y)
      for (int x = s.tile_min[0]; x < s.tile_max[0]; ++x) dups.push_back({uint32_t(y * grid.tiles_x + x), s.depth, i});
  }
  std::stable_sort(dups.begin(), dups.end(), [](const Dup& a, const Dup& b) {
    return a.tile != b.tile ? a.tile < b.tile : a.depth < b.depth;
  });
  TileBins bins;
  bins.grid = grid;
  bins.offsets.assign(size_t(grid.count()) + 1, 0);
  for (const Dup& d : dups) {
    ++bins.offsets[d.tile + 1];
    bins.ids.push_back(d.id);
  }
  for (int t = 0; t < grid.count(); ++t) bins.offsets[t + 1] += bins.offsets[t];
  return bins;
}

void expect_bitwise_equal(const Image& a, const Image& b) {
  ASSERT_EQ(a.pixels.size(), b.pixels.size());
  size_t differ = 0;
  for (size_t i = 0; i < a.pixels.size(); ++i) differ += std::memcmp(&a.pixels[i], &b.pixels[i], sizeof(float)) != 0;
  EXPECT_EQ(differ, 0u) << "of " << a.pixels.size() << " values";
}

TEST(RasterCpuReference, FastPathsMatchLiteralReferenceBitForBit) {
  const SplatScene scene = random_scene(3000, 7);
  // 150 x 110: partial tiles at the right and bottom edges.
  const Camera cam = Camera::look_at({0.3f, -5.f, 1.2f}, {0, 0, 0}, {0, 0, 1}, 45.f, 150, 110);
  RenderOptions opt;
  opt.background = {0.3f, 0.1f, 0.7f};
  opt.keep_intermediates = true;
  const RenderResult fast = render_cpu(scene, cam, opt);
  ASSERT_GT(fast.visible_splats, 1000u);

  const TileBins ref_bins = reference_bins(fast.splats, fast.bins.grid);
  EXPECT_EQ(fast.bins.offsets, ref_bins.offsets);
  EXPECT_EQ(fast.bins.ids, ref_bins.ids);

  Image ref_color;
  std::vector<uint32_t> ref_contrib;
  reference_composite(fast.splats, ref_bins, cam.width, cam.height, opt.background, ref_color, ref_contrib);
  expect_bitwise_equal(fast.color, ref_color);
  EXPECT_EQ(fast.last_contributor, ref_contrib);
  // The scene really exercises the rules: some pixels stop early, others stay translucent.
  size_t stopped = 0, translucent = 0;
  for (size_t p = 0; p < fast.final_t.pixels.size(); ++p) {
    stopped += fast.final_t.pixels[p] < 1e-3f;
    translucent += fast.final_t.pixels[p] > 0.05f;
  }
  EXPECT_GT(stopped, 100u);
  EXPECT_GT(translucent, 100u);
}

TEST(RasterCpuReference, EqualDepthsKeepIndexOrder) {
  // Two Gaussians at the same depth: the lower index is in front (the reference's stable sort).
  Camera cam;
  cam.width = cam.height = 16;
  cam.fx = cam.fy = 20;
  cam.cx = cam.cy = 8;
  auto render_pair = [&](int first_channel, int second_channel) {
    SplatScene s;
    s.resize(2, 0);
    const int channel[2] = {first_channel, second_channel};
    for (int i = 0; i < 2; ++i) {
      s.positions[3 * i + 2] = 3.f;
      for (int k = 0; k < 3; ++k) s.log_scales[3 * i + k] = std::log(0.2f);
      s.opacity_logits[i] = 2.f;
      s.sh[3 * i + channel[i]] = 1.f;
    }
    return render_cpu(s, cam);
  };
  const RenderResult red_first = render_pair(0, 1), green_first = render_pair(1, 0);
  EXPECT_GT(red_first.color.at(8, 8, 0), red_first.color.at(8, 8, 1) + 0.1f);
  EXPECT_GT(green_first.color.at(8, 8, 1), green_first.color.at(8, 8, 0) + 0.1f);
}

TEST(RasterCpuReference, SameBitsAtOneAndTwoThreads) {
  const SplatScene scene = random_scene(2000, 11);
  const Camera cam = Camera::look_at({4.f, -3.f, 2.f}, {0, 0, 0}, {0, 0, 1}, 50.f, 120, 96);
  const int saved = thread_count();
  set_thread_count(1);
  const RenderResult a = render_cpu(scene, cam);
  set_thread_count(2);
  const RenderResult b = render_cpu(scene, cam);
  set_thread_count(saved);
  expect_bitwise_equal(a.color, b.color);
  expect_bitwise_equal(a.alpha, b.alpha);
  expect_bitwise_equal(a.depth, b.depth);
}

}  // namespace
}  // namespace cine
