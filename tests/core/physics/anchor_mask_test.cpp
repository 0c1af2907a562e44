// The anchor mask (cine/physics/anchor_mask.h): runs are maximal, adding and erasing indices gives
// the set a plain flag array gives, the check names the bad key, and the physics anchors exactly
// the mask's Gaussians (with the regions'), pinning their clusters.
#include "cine/physics/anchor_mask.h"

#include <gtest/gtest.h>

#include "cine/physics/sim.h"
#include "cine/rng.h"
#include "core/physics/physics_scenes.h"

namespace {

using cine::AnchorMask;
using cine::IndexRange;

TEST(AnchorMask, RunsAreMaximalAndEditsMatchAFlagArray) {
  EXPECT_EQ(cine::ranges_of({0, 1, 1, 0, 1, 0, 0, 1}), (std::vector<IndexRange>{{1, 3}, {4, 5}, {7, 8}}));
  EXPECT_TRUE(cine::ranges_of({0, 0}).empty());
  cine::Rng rng(3);
  std::vector<uint8_t> flags(500, 0);
  AnchorMask m;
  for (int round = 0; round < 40; ++round) {
    std::vector<uint32_t> idx;
    const uint32_t start = uint32_t(rng.uniform(0, 480));
    for (int k = 0; k < 30; ++k) idx.push_back(start + uint32_t(rng.uniform(0, 19.99)));
    const bool erase = round % 3 == 2;
    size_t expect_changed = 0;
    std::vector<uint8_t> next = flags;
    for (uint32_t i : idx) next[i] = erase ? 0 : 1;
    for (size_t i = 0; i < flags.size(); ++i) expect_changed += next[i] != flags[i];
    EXPECT_EQ(cine::changed_by(m, 500, idx, erase), expect_changed);
    m = cine::with_indices(m, 500, idx, erase);
    flags = next;
    std::vector<uint8_t> got(500, 0);
    cine::mark_anchored(m, got);
    ASSERT_EQ(got, flags) << "round " << round;
    EXPECT_EQ(m.ranges, cine::ranges_of(flags));
    EXPECT_TRUE(cine::check_anchor_mask(m, 500));
  }
  // A mask painted on another count starts over.
  const AnchorMask other = cine::with_indices(m, 20, {3}, false);
  EXPECT_EQ(other.ranges, (std::vector<IndexRange>{{3, 4}}));
  EXPECT_EQ(other.gaussians, 20);
}

TEST(AnchorMask, CheckNamesTheKey) {
  AnchorMask m{10, {{2, 5}, {7, 12}}};
  EXPECT_EQ(cine::check_anchor_mask(m, 10).message(),
            "anchor_mask/ranges/1: expected begin < end <= 10 after the previous range's end 5, found [7, 12)");
  m.ranges = {{2, 5}};
  EXPECT_EQ(cine::check_anchor_mask(m, 11).message(),
            "anchor_mask/gaussians: the mask was painted on 10 Gaussians, the scene has 11 (a different scene "
            "file?); expected the scene's count");
  EXPECT_TRUE(cine::check_anchor_mask(AnchorMask{}, 11));  // empty: nothing to check
}

TEST(AnchorMask, ThePhysicsAnchorsTheMaskedGaussians) {
  const auto scene = cine::test::blob_scene(400, 5, {-0.5f, -0.5f, 0.f}, {0.5f, 0.5f, 1.f});
  cine::ModelInputs in;
  in.clustering.voxel_size = 0.25;
  in.anchor_mask = cine::with_indices({}, 400, {0, 1, 2, 3, 4, 100, 101, 399}, false);
  auto m = cine::build_physics_model(scene, in);
  ASSERT_TRUE(m) << m.message();
  std::vector<uint8_t> expect(400, 0);
  cine::mark_anchored(in.anchor_mask, expect);
  EXPECT_EQ(m->anchored, expect);
  // Anchored Gaussians are clustered apart from moving ones, and their clusters are pinned.
  for (size_t i = 0; i < 400; ++i) {
    const int k = m->clustering.label[i];
    EXPECT_EQ(bool(m->pinned[size_t(k)]), bool(expect[i])) << "Gaussian " << i << " in cluster " << k;
  }
  // A mask painted on another scene is refused, naming the key.
  in.anchor_mask.gaussians = 401;
  auto bad = cine::build_physics_model(scene, in);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.message().find("anchor_mask/gaussians"), std::string::npos) << bad.message();
}

}  // namespace
