// View-mode colours: what the renderer shows of a recoloured scene, distinct cluster colours, the
// mask, the heat ramps' ends and order, and field glyphs on hand-made fields whose values are known.
#include "cine/render/view_modes.h"

#include <gtest/gtest.h>

#include "cine/render/raster_cpu.h"
#include "hand_scene.h"

namespace cine {
namespace {

TEST(ViewModes, RecolouredSceneRendersTheGivenColourFromAnyDirection) {
  SplatScene s;
  s.sh_degree = 1;  // view-dependent colour that the recolouring must drop
  test::add_splat(s, {0, 0, 5}, {0.5f, 0.5f, 0.5f}, 0.999f, {0.1f, 0.2f, 0.3f});
  s.sh[1] = 3.f;  // strong degree-1 term on red
  const std::vector<float> rgb = {0.8f, 0.4f, 0.1f};
  const SplatScene r = recoloured(s, rgb);
  EXPECT_EQ(r.sh_degree, 0);
  EXPECT_TRUE(r.consistent());
  EXPECT_EQ(r.positions, s.positions);
  for (const Eigen::Vector3f& eye : {Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(4, 0, 5), Eigen::Vector3f(0, -3, 9)}) {
    const Camera cam = Camera::look_at(eye, {0, 0, 5}, {0, 1, 0}, 40.f, 33, 33);
    const RenderResult out = render_cpu(r, cam);
    // Opacity clamps at 0.99 at the centre; background black.
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(out.color.at(16, 16, c), 0.99f * rgb[size_t(c)], 1e-3f) << c;
  }
}

TEST(ViewModes, ClusterColoursAreDistinctAndSaturated) {
  const int K = 600;
  std::vector<Eigen::Vector3f> c(K);
  for (int k = 0; k < K; ++k) c[size_t(k)] = cluster_colour(k);
  for (int k = 0; k < K; ++k) {
    EXPECT_GE(c[size_t(k)].minCoeff(), 0.f);
    EXPECT_LE(c[size_t(k)].maxCoeff(), 1.f);
    EXPECT_GT(c[size_t(k)].maxCoeff() - c[size_t(k)].minCoeff(), 0.3f) << "cluster " << k << " is grey";
    // Ids close to each other (spatial neighbours, usually) differ clearly.
    for (int d = 1; d <= 3 && k + d < K; ++d)
      EXPECT_GT((c[size_t(k)] - c[size_t(k + d)]).norm(), 0.25f) << k << " vs " << k + d;
    for (int j = 0; j < k; ++j) EXPECT_GT((c[size_t(k)] - c[size_t(j)]).norm(), 1e-3f) << k << " vs " << j;
  }
  const std::vector<float> rgb = cluster_colours({2, 0, 2});
  EXPECT_EQ(rgb.size(), 9u);
  EXPECT_FLOAT_EQ(rgb[0], rgb[6]);  // same cluster, same colour
  EXPECT_FLOAT_EQ(rgb[3], cluster_colour(0).x());
}

TEST(ViewModes, MaskHighlightsMaskedGaussiansAndGreysTheRest) {
  SplatScene s;
  test::add_splat(s, {0, 0, 0}, {1, 1, 1}, 0.5f, {1.f, 0.f, 0.f});
  test::add_splat(s, {1, 0, 0}, {1, 1, 1}, 0.5f, {1.f, 0.f, 0.f});
  const std::vector<float> rgb = mask_colours(s, {0, 1});
  EXPECT_FLOAT_EQ(rgb[3], kMaskHighlight.x());
  EXPECT_FLOAT_EQ(rgb[5], kMaskHighlight.z());
  EXPECT_FLOAT_EQ(rgb[0], rgb[1]);  // grey
  EXPECT_FLOAT_EQ(rgb[1], rgb[2]);
  EXPECT_NEAR(rgb[0], 0.15f + 0.5f * 0.2126f, 1e-4f);  // luminance of pure red
}

TEST(ViewModes, HeatRampIsOrderedAndClamped) {
  EXPECT_EQ(heat_colour(-1.f), heat_colour(0.f));
  EXPECT_EQ(heat_colour(2.f), heat_colour(1.f));
  float last = -1;
  for (int i = 0; i <= 20; ++i) {  // brightness rises monotonically (readable as "more")
    const Eigen::Vector3f c = heat_colour(float(i) / 20.f);
    const float luma = 0.2126f * c.x() + 0.7152f * c.y() + 0.0722f * c.z();
    EXPECT_GT(luma, last) << i;
    last = luma;
  }
}

TEST(ViewModes, MassAndMotionSpanTheRamp) {
  const std::vector<float> m = mass_colours({1e-6, 1e-3, 1.0});
  EXPECT_FLOAT_EQ(m[0], heat_colour(0).x());
  EXPECT_FLOAT_EQ(m[3], heat_colour(0.5f).x());  // log scale: 1e-3 is half way
  EXPECT_FLOAT_EQ(m[6], heat_colour(1).x());

  SplatScene rest;
  for (int i = 0; i < 3; ++i) test::add_splat(rest, {float(i), 0, 0}, {1, 1, 1}, 0.5f, {0.5f, 0.5f, 0.5f});
  SplatScene posed = rest;
  posed.positions[3 * 1 + 2] += 0.5f;
  posed.positions[3 * 2 + 1] += 2.0f;
  const std::vector<double> d = displacements(rest, posed);
  EXPECT_DOUBLE_EQ(d[0], 0.0);
  EXPECT_DOUBLE_EQ(d[1], 0.5);
  EXPECT_DOUBLE_EQ(d[2], 2.0);
  const std::vector<float> c = motion_colours(rest, posed);
  EXPECT_FLOAT_EQ(c[0], heat_colour(0).x());
  EXPECT_FLOAT_EQ(c[4], heat_colour(0.25f).y());
  EXPECT_FLOAT_EQ(c[8], heat_colour(1).z());
  const std::vector<float> fixed = motion_colours(rest, posed, 1.0);  // given scale: 2.0 saturates
  EXPECT_FLOAT_EQ(fixed[4], heat_colour(0.5f).y());
  EXPECT_FLOAT_EQ(fixed[8], heat_colour(1).z());
  const std::vector<float> still = motion_colours(rest, rest);
  EXPECT_FLOAT_EQ(still[0], heat_colour(0).x());
}

TEST(ViewModes, FieldGlyphsFollowAUniformWind) {
  FieldSpec wind;
  wind.type = FieldType::wind;
  wind.direction = Vec3d(0, 2, 0);  // normalised by the field
  wind.strength = 3.0;
  auto fields = compile_fields({wind});
  ASSERT_TRUE(fields.ok()) << fields.message();
  const Aabb box{Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(4, 4, 4)};
  const std::vector<FieldGlyph> g = field_glyphs(*fields, box, 4, 0.0);
  ASSERT_EQ(g.size(), 64u);
  for (const FieldGlyph& a : g) {
    EXPECT_NEAR(a.magnitude, 3.f, 1e-5f);
    EXPECT_NEAR((a.end - a.start - Eigen::Vector3f(0, 1, 0)).norm(), 0.f, 1e-5f);  // one cell long, along +y
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(a.start[k] - std::floor(a.start[k]), 0.5f, 1e-6f);  // cell centres
  }
  EXPECT_EQ(g.front().start, Eigen::Vector3f(0.5f, 0.5f, 0.5f));
}

TEST(ViewModes, FieldGlyphsOnlyWhereARegionReachesAndScaledToTheStrongest) {
  FieldSpec spiral;
  spiral.type = FieldType::spiral;
  spiral.center = Vec3d(0, 0, 0);
  spiral.axis = Vec3d(0, 0, 1);
  spiral.region.global = false;
  spiral.region.center = Vec3d(-1.5, -1.5, -1.5);
  spiral.region.radius = 1.0;
  spiral.region.falloff = 0.1;
  auto fields = compile_fields({spiral});
  ASSERT_TRUE(fields.ok()) << fields.message();
  const Aabb box{Eigen::Vector3f(-2, -2, -2), Eigen::Vector3f(2, 2, 2)};
  const std::vector<FieldGlyph> g = field_glyphs(*fields, box, 4, 0.0, 0.25f);
  ASSERT_FALSE(g.empty());
  EXPECT_LT(g.size(), 64u);
  float longest = 0;
  for (const FieldGlyph& a : g) {
    EXPECT_LE((a.start.cast<double>() - spiral.region.center).norm(), 1.1 + 1e-6);
    longest = std::max(longest, (a.end - a.start).norm());
    // Tangential: perpendicular to the radius from the axis.
    const Eigen::Vector3f radial(a.start.x(), a.start.y(), 0);
    EXPECT_NEAR((a.end - a.start).dot(radial), 0.f, 1e-5f);
  }
  EXPECT_NEAR(longest, 0.25f, 1e-6f);
  FieldSet none;
  EXPECT_TRUE(field_glyphs(none, box, 4, 0.0).empty());
}

TEST(ViewModes, FieldHeatMapIsTheForceAtEachGaussian) {
  FieldSpec wind;
  wind.type = FieldType::wind;
  wind.strength = 2.0;
  wind.region.global = false;
  wind.region.center = Vec3d(0, 0, 0);
  wind.region.radius = 1.0;
  wind.region.falloff = 1.0;
  auto fields = compile_fields({wind});
  ASSERT_TRUE(fields.ok()) << fields.message();
  SplatScene s;
  for (float x : {0.f, 1.5f, 5.f}) test::add_splat(s, {x, 0, 0}, {0.1f, 0.1f, 0.1f}, 0.5f, {0.5f, 0.5f, 0.5f});
  const std::vector<double> m = field_magnitudes(s, *fields, 0.0);
  EXPECT_NEAR(m[0], 2.0, 1e-12);                 // inside the radius: full strength
  EXPECT_GT(m[1], 0.0);                          // in the falloff: part of it
  EXPECT_LT(m[1], 2.0);
  EXPECT_DOUBLE_EQ(m[2], 0.0);                   // beyond radius + falloff: none
  const std::vector<float> c = field_colours(s, *fields, 0.0);
  EXPECT_FLOAT_EQ(c[0], heat_colour(1).x());
  EXPECT_FLOAT_EQ(c[6], heat_colour(0).x());
  EXPECT_FLOAT_EQ(c[4], heat_colour(float(m[1] / 2.0)).y());
}

}  // namespace
}  // namespace cine
