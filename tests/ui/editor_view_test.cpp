// The editor's viewport end to end under Xvfb, on the demo plant: the view modes (number keys and
// the script's view-mode) change the picture the way each should (clusters: many hues; the
// anchored mask: its highlight blue; motion: the heat ramp's dark end on the still pot), painted
// arrows are moved by the tail, re-aimed by the head and deleted (Delete key, right-click menu),
// one undo step each, and frame
// selection and fly (right button + W) move the camera. Skips without xvfb-run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "cine/project/project.h"
#include "editor_run.h"

namespace {

namespace fs = std::filesystem;
using cine::test::fraction;

// The viewport's rectangle in a 1280 x 800 window (between the 340-pixel side panels).
constexpr int kX0 = 345, kY0 = 30, kX1 = 935, kY1 = 670;

cine::Image shot(const fs::path& png) {
  auto im = cine::read_image(png);
  EXPECT_TRUE(im) << im.message();
  return im ? *im : cine::Image(1280, 800, 3);
}

// Hue bins (of 12) holding at least 1% of the viewport's saturated pixels.
int hue_bins(const cine::Image& im) {
  std::vector<size_t> bins(12, 0);
  size_t n = 0;
  for (int y = kY0; y < kY1; ++y)
    for (int x = kX0; x < kX1; ++x) {
      const float r = im.at(x, y, 0), g = im.at(x, y, 1), b = im.at(x, y, 2);
      const float mx = std::max({r, g, b}), mn = std::min({r, g, b});
      if (mx - mn < 0.25f) continue;
      const float d = mx - mn;
      float h = mx == r ? std::fmod((g - b) / d + 6.f, 6.f) : mx == g ? (b - r) / d + 2.f : (r - g) / d + 4.f;
      ++bins[size_t(std::min(11.f, h * 2.f))], ++n;
    }
  return int(std::count_if(bins.begin(), bins.end(), [n](size_t c) { return c > n / 100; }));
}

double mean_difference(const cine::Image& a, const cine::Image& b) {
  double sum = 0;
  for (int y = kY0; y < kY1; ++y)
    for (int x = kX0; x < kX1; ++x)
      for (int c = 0; c < 3; ++c) sum += std::abs(a.at(x, y, c) - b.at(x, y, c));
  return sum / (3.0 * (kX1 - kX0) * (kY1 - kY0));
}

TEST(EditorView, ViewModesArrowEditsFramingAndFly) {
  if (!cine::test::have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed; the editor's end-to-end test needs it";
  const fs::path dir = cine::test::plant_dir("editor_view");
  const std::string d = dir.string();
  std::ofstream(dir / "view.txt") << "wait-preview\npause\nframe 10\n"
                                     "screenshot " << d << "/colour.png\n"
                                     "key 2\nscreenshot " << d << "/clusters.png\n"
                                     "key 3\nscreenshot " << d << "/anchored.png\n"
                                     "view-mode motion\nscreenshot " << d << "/motion.png\n"
                                     "view-mode glyphs\nscreenshot " << d << "/glyphs.png\n"
                                     "view-mode colour\n"
                                     "tool arrows\n"
                                     "drag 600 230 700 200\n"
                                     "drag 660 300 740 330\n"
                                     "tool none\n"
                                     "save " << d << "/painted.cine.json\n"
                                     "drag-arrow 0 head 0 -80\n"
                                     "drag-arrow 1 tail 200 0\n"  // selects arrow 1; its tail moves clear of the crown, onto the background
                                     "save " << d << "/edited.cine.json\n"
                                     "screenshot " << d << "/edited.png\n"
                                     "key delete\n"
                                     "save " << d << "/deleted.cine.json\n"
                                     "undo\n"
                                     "save " << d << "/undone.cine.json\n"
                                     // A right click on arrow 1 (its tail at 860,300): the menu's Delete.
                                     "drag-arrow 1 tail 0 0 right\nclick 900 332\n"
                                     "save " << d << "/context.cine.json\n"
                                     "undo\n"
                                     "screenshot " << d << "/home.png\n"
                                     "key shift+f\nwait 2\nscreenshot " << d << "/framed.png\n"
                                     "key f\n"
                                     "fly 640 350 0 0 w 4\nwait 2\nscreenshot " << d << "/flown.png\n"
                                     "quit!\n";
  ASSERT_EQ(cine::test::run_editor((dir / "plant.cine.json").string() + " --script " + d + "/view.txt", dir / "view.log"), 0)
      << cine::test::slurp(dir / "view.log");

  // View modes: each changes the picture; clusters show many hues where the plant has two or three.
  const cine::Image colour = shot(dir / "colour.png"), clusters = shot(dir / "clusters.png");
  const cine::Image anchored = shot(dir / "anchored.png"), motion = shot(dir / "motion.png"), glyphs = shot(dir / "glyphs.png");
  // (colour: the plant's greens and browns plus the handles' orange, magenta and blue)
  const int colour_hues = hue_bins(colour), cluster_hues = hue_bins(clusters);
  EXPECT_GE(cluster_hues, 10) << "colour has " << colour_hues;
  EXPECT_GE(cluster_hues, colour_hues + 4);
  for (const cine::Image* im : {&clusters, &anchored, &motion, &glyphs}) EXPECT_GT(mean_difference(colour, *im), 0.02);
  // The anchored pot in the mask's highlight blue (0.15, 0.55, 1); none of it in colour.
  auto mask_blue = [](float r, float g, float b) { return r < 0.3f && g > 0.45f && g < 0.65f && b > 0.9f; };
  EXPECT_GT(fraction(anchored, kX0, kY0, kX1, kY1, mask_blue), 0.03);
  EXPECT_LT(fraction(colour, kX0, kY0, kX1, kY1, mask_blue), 0.001);
  // Motion: the pot does not move, so it shows the ramp's dark end (heat_colour(0)).
  auto ramp_bottom = [](float r, float g, float b) { return r < 0.35f && g < 0.15f && b > 0.2f && b < 0.5f; };
  EXPECT_GT(fraction(motion, kX0, kY0, kX1, kY1, ramp_bottom), 0.03);
  EXPECT_LT(fraction(colour, kX0, kY0, kX1, kY1, ramp_bottom), 0.001);

  // Arrows: the head re-aims arrow 0 (tail kept), the tail moves arrow 1 (force kept).
  auto read = [&](const char* name) {
    auto p = cine::read_project(dir / name);
    EXPECT_TRUE(p) << p.message();
    return p ? *p : cine::Project{};
  };
  auto arrows = [](const cine::Project& p) {
    for (const cine::FieldSpec& f : p.model.fields)
      if (f.type == cine::FieldType::painted) return f.arrows;
    return std::vector<cine::Arrow>{};
  };
  const auto painted = arrows(read("painted.cine.json")), edited = arrows(read("edited.cine.json"));
  ASSERT_EQ(painted.size(), 2u);
  ASSERT_EQ(edited.size(), 2u);
  EXPECT_LT((edited[0].position - painted[0].position).norm(), 1e-6);
  EXPECT_GT((edited[0].force - painted[0].force).norm(), 0.01);
  EXPECT_GT((edited[1].position - painted[1].position).norm(), 0.01);
  EXPECT_LT((edited[1].force - painted[1].force).norm(), 1e-6);
  // The selected arrow is drawn in the selection's yellow at its new tail (pressed at 660,300, moved by 200,0;
  // clear of the foliage, which would draw it dimmed behind the leaves).
  auto yellow = [](float r, float g, float b) { return r > 0.9f && g > 0.8f && g < 0.93f && b < 0.35f; };
  EXPECT_GT(fraction(shot(dir / "edited.png"), 854, 294, 867, 307, yellow), 0.02);
  // Delete removes the selected arrow; undo brings it back.
  const auto deleted = arrows(read("deleted.cine.json")), undone = arrows(read("undone.cine.json"));
  ASSERT_EQ(deleted.size(), 1u);
  EXPECT_LT((deleted[0].position - edited[0].position).norm(), 1e-9);
  ASSERT_EQ(undone.size(), 2u);
  EXPECT_LT((undone[1].position - edited[1].position).norm(), 1e-9);
  const auto context = arrows(read("context.cine.json"));
  ASSERT_EQ(context.size(), 1u) << "the context menu's Delete arrow";
  EXPECT_LT((context[0].position - edited[0].position).norm(), 1e-9);

  // Shift+F frames the selected arrow (closer in); F and then W with the right button flies in.
  const cine::Image home = shot(dir / "home.png");
  EXPECT_GT(mean_difference(home, shot(dir / "framed.png")), 0.03);
  EXPECT_GT(mean_difference(home, shot(dir / "flown.png")), 0.01);
}

}  // namespace
