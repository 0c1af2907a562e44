// The viewport's view modes on a small simulated loop (cine/ui/view_mode_colours.h): clusters get
// a colour each, the anchored mask highlights exactly the anchored Gaussians, motion is dark at
// rest and lights up where the loop moves, the force heat map and the glyphs follow the field's
// region, and ModePicture recolours only when the mode asks for it.
#include "cine/ui/view_mode_colours.h"

#include <gtest/gtest.h>

#include <set>

#include "core/physics/physics_scenes.h"

namespace {

using cine::ui::ViewMode;

cine::Cinemagraph simulated(bool anchor) {
  cine::Cinemagraph c;
  c.project_path = "small.cine.json";
  c.scene = cine::test::blob_scene(500, 3, {-0.5f, -0.5f, 0.f}, {0.5f, 0.5f, 1.f});
  c.project.model.clustering.voxel_size = 0.25;
  cine::FieldSpec wind;
  wind.strength = 0.01;
  wind.region.global = false;  // the upper half of the blob
  wind.region.center = {0, 0, 1};
  wind.region.radius = 0.4, wind.region.falloff = 0.1;
  c.project.model.fields = {wind};
  if (anchor) {
    cine::AnchorRegion a;
    a.min = {-1, -1, -1}, a.max = {1, 1, 0.2};
    c.project.model.anchors = {a};
  }
  c.project.loop.frames = 8;
  EXPECT_TRUE(cine::build_model(c));
  EXPECT_TRUE(cine::simulate(c));
  return c;
}

Eigen::Vector3f colour(const std::vector<float>& rgb, size_t j) { return {rgb[3 * j], rgb[3 * j + 1], rgb[3 * j + 2]}; }

TEST(ViewModeColours, ClustersGetAColourEachAndTheMaskIsTheAnchoredGaussians) {
  const cine::Cinemagraph c = simulated(true);
  const auto scales = cine::ui::mode_scales(c, ViewMode::clusters);
  EXPECT_EQ(scales.clusters, c.model.cluster_count());
  const auto rgb = cine::ui::mode_colours(c, ViewMode::clusters, c.playback, 0, scales);
  ASSERT_EQ(rgb.size(), 3 * c.playback.size());
  std::set<std::array<float, 3>> distinct;
  for (size_t j = 0; j < c.playback.size(); ++j) {
    distinct.insert({rgb[3 * j], rgb[3 * j + 1], rgb[3 * j + 2]});
    if (j > 0 && c.order.cluster_of[j] == c.order.cluster_of[j - 1]) {
      EXPECT_EQ(colour(rgb, j), colour(rgb, j - 1));
    }
  }
  EXPECT_EQ(distinct.size(), c.model.cluster_count());

  const auto mask_scales = cine::ui::mode_scales(c, ViewMode::anchored);
  const auto mask = cine::ui::mode_colours(c, ViewMode::anchored, c.playback, 0, mask_scales);
  size_t highlighted = 0, low = 0;
  for (size_t j = 0; j < c.playback.size(); ++j) {
    const bool hl = colour(mask, j).isApprox(cine::kMaskHighlight);
    highlighted += hl;
    if (c.playback.positions[3 * j + 2] < 0.2f) {
      ++low;
      EXPECT_TRUE(hl) << j;  // inside the anchor box
    }
  }
  EXPECT_GT(low, 0u);
  EXPECT_EQ(highlighted, mask_scales.masked);
  EXPECT_LT(highlighted, c.playback.size());
  EXPECT_FALSE(cine::ui::mode_legend(ViewMode::anchored, mask_scales).empty());
}

TEST(ViewModeColours, MotionForceAndGlyphsFollowTheLoopAndTheField) {
  const cine::Cinemagraph c = simulated(false);
  const auto ms = cine::ui::mode_scales(c, ViewMode::motion);
  EXPECT_GT(ms.motion, 0.0);
  // At rest every Gaussian has the ramp's bottom colour; in the loop's middle some are brighter.
  const auto rest = cine::ui::mode_colours(c, ViewMode::motion, c.playback, 0, ms);
  for (size_t j = 0; j < c.playback.size(); ++j) EXPECT_TRUE(colour(rest, j).isApprox(cine::heat_colour(0))) << j;
  cine::SplatScene posed = c.playback;
  cine::pose_frame(c, 4, posed);
  const auto moving = cine::ui::mode_colours(c, ViewMode::motion, posed, 4, ms);
  EXPECT_NE(moving, rest);

  // The force heat map: hot in the wind's region (the top), cold far below it.
  const auto fs = cine::ui::mode_scales(c, ViewMode::force);
  EXPECT_GT(fs.force, 0.0);
  const auto force = cine::ui::mode_colours(c, ViewMode::force, c.playback, 0, fs);
  size_t hot = 0, cold = 0;
  for (size_t j = 0; j < c.playback.size(); ++j) {
    const float z = c.playback.positions[3 * j + 2];
    if (z > 0.9f) hot += !colour(force, j).isApprox(cine::heat_colour(0));
    if (z < 0.3f) cold += colour(force, j).isApprox(cine::heat_colour(0));
  }
  EXPECT_GT(hot, 0u);
  EXPECT_GT(cold, 0u);

  // Glyphs: only where the region reaches, along the wind.
  const auto glyphs = cine::ui::mode_glyphs(c, 0, -1, 8);
  ASSERT_FALSE(glyphs.empty());
  for (const cine::FieldGlyph& g : glyphs) {
    EXPECT_GT(g.start.z(), 0.4f);
    EXPECT_GT((g.end - g.start).normalized().x(), 0.9f);
  }
  EXPECT_EQ(cine::ui::mode_glyphs(c, 0, 0, 8).size(), glyphs.size());  // field 0 alone: the same

  // The picture: the posed scene itself for colour, a degree-0 recolouring otherwise.
  cine::ui::ModePicture picture;
  EXPECT_EQ(&picture.of(c, 1, ViewMode::colour, posed, 4), &posed);
  const cine::SplatScene& clusters = picture.of(c, 1, ViewMode::clusters, posed, 4);
  EXPECT_EQ(clusters.sh_degree, 0);
  EXPECT_EQ(clusters.positions, posed.positions);
  EXPECT_EQ(picture.scales().clusters, c.model.cluster_count());
}

}  // namespace
