// The GPU radix sort against std::stable_sort: same keys, and equal keys in input order.
#include "cine/gpu/radix_sort.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <numeric>
#include <random>

#include "cine/gpu/gl_context.h"

namespace {

void expect_matches_stable_sort(cine::gpu::RadixSort& sorter, std::vector<uint32_t> keys) {
  std::vector<uint32_t> values(keys.size());
  std::iota(values.begin(), values.end(), 0u);
  std::vector<uint32_t> expected(values);
  std::stable_sort(expected.begin(), expected.end(), [&](uint32_t a, uint32_t b) { return keys[a] < keys[b]; });
  std::vector<uint32_t> gpu_keys = keys;
  sorter.sort_host(gpu_keys, values);
  ASSERT_EQ(values, expected);
  for (size_t i = 0; i < keys.size(); ++i) ASSERT_EQ(gpu_keys[i], keys[expected[i]]) << i;
}

TEST(RadixSort, MatchesStableSortWithTiesAndOddSizes) {
  auto ctx = cine::gpu::create_headless_gl_context();
  ASSERT_TRUE(ctx.ok()) << ctx.message();
  auto sorter = cine::gpu::RadixSort::create();
  ASSERT_TRUE(sorter.ok()) << sorter.message();
  std::mt19937 rng(7);
  for (uint32_t n : {1u, 2u, 255u, 2048u, 2049u, 50001u}) {
    std::vector<uint32_t> keys(n);
    // Many duplicates (ties must keep index order) and the full 32-bit range, including the cull key.
    for (auto& k : keys) {
      const uint32_t r = rng();
      k = (r & 3) == 0 ? 0xffffffffu : (r & 3) == 1 ? (r >> 24) : rng();
    }
    expect_matches_stable_sort(**sorter, keys);
  }
  // Depth keys as the renderer makes them: float bits of positive depths.
  std::vector<uint32_t> depth_keys(10000);
  std::uniform_real_distribution<float> depth(0.2f, 100.f);
  for (auto& k : depth_keys) {
    const float z = std::round(depth(rng) * 4.f) / 4.f;  // coarse, so many equal depths
    std::memcpy(&k, &z, 4);
  }
  expect_matches_stable_sort(**sorter, depth_keys);
}

}  // namespace
