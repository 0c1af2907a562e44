// Painted arrows on the demo plant under Xvfb, through the script's synthesised mouse and keys: a
// stroke with the stroke sub-tool places arrows at the spacing along its path (tails on the
// surface, pointing along the stroke, one undo step), Z pressed while dragging an arrow holds it
// to the world Z axis, and = scales the selected arrow. Skips without xvfb-run.
#include <gtest/gtest.h>

#include <cmath>

#include "cine/project/project.h"
#include "editor_run.h"

namespace {

namespace fs = std::filesystem;
using cine::test::fraction;

std::vector<cine::Arrow> arrows_in(const fs::path& project) {
  auto p = cine::read_project(project);
  EXPECT_TRUE(p) << p.message();
  if (p)
    for (const cine::FieldSpec& f : p->model.fields)
      if (f.type == cine::FieldType::painted) return f.arrows;
  return {};
}

TEST(ArrowStroke, AStrokePlacesSpacedArrowsAnAxisHoldsTheAimAndKeysScale) {
  if (!cine::test::have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed; the editor's end-to-end test needs it";
  const fs::path dir = cine::test::plant_dir("arrow_stroke");
  const std::string d = dir.string();
  std::ofstream(dir / "stroke.txt") << "wait-preview\npause\nframe 10\n"
                                       "tool arrows\n"
                                       "drag 660 300 700 360 left z\n"  // aimed down the window: down the scene's Z
                                       "tool none\n"
                                       "save " << d << "/axis.cine.json\n"
                                       "drag-arrow 0 tail 0 0\n"  // selects it
                                       "key =\n"
                                       "save " << d << "/scaled.cine.json\n"
                                       "screenshot " << d << "/before.png\n"
                                       "tool stroke\nspacing 30\n"
                                       "drag 540 265 740 265\n"  // 200 px: arrows at 0, 30, ..., 150
                                       "tool none\n"
                                       "screenshot " << d << "/stroke.png\n"
                                       "save " << d << "/stroke.cine.json\n"
                                       "undo\n"
                                       "save " << d << "/unstroked.cine.json\n"
                                       "undo\nundo\n"
                                       "save " << d << "/undone.cine.json\n"
                                       "quit!\n";
  ASSERT_EQ(cine::test::run_editor((dir / "plant.cine.json").string() + " --script " + d + "/stroke.txt", dir / "stroke.log"), 0)
      << cine::test::slurp(dir / "stroke.log");

  // Z while dragging: the arrow's force is along Z only, downwards as the mouse went.
  const auto axis = arrows_in(dir / "axis.cine.json");
  ASSERT_EQ(axis.size(), 1u);
  EXPECT_LT(std::abs(axis[0].force.x()) + std::abs(axis[0].force.y()), 1e-6 * axis[0].force.norm());
  EXPECT_LT(axis[0].force.z(), 0) << "dragged down the window: down the plant's Z";
  // = scales the selected arrow by 1.25 (tail kept).
  const auto scaled = arrows_in(dir / "scaled.cine.json");
  ASSERT_EQ(scaled.size(), 1u);
  EXPECT_TRUE(scaled[0].force.isApprox(1.25 * axis[0].force, 1e-6));
  EXPECT_TRUE(scaled[0].position.isApprox(axis[0].position, 1e-9));

  // The stroke: one arrow per 30 px of the path whose tail is on the plant (at most six).
  const auto stroke = arrows_in(dir / "stroke.cine.json");
  ASSERT_GE(stroke.size(), 1u + 4u);
  ASSERT_LE(stroke.size(), 1u + 6u);
  for (size_t i = 2; i < stroke.size(); ++i) {
    // The tails spread along the stroke, and arrows along one straight stroke point the same way.
    EXPECT_GT((stroke[i].position - stroke[i - 1].position).norm(), 0.2 * stroke[i - 1].force.norm());
    EXPECT_GT(stroke[i].force.dot(stroke[i - 1].force), 0);
  }
  // Drawn where painted: the arrows' green along the stroke's row, not there before.
  auto green = [](float r, float g, float b) { return g > 0.75f && r < 0.5f && b < 0.5f; };
  const auto before = cine::read_image(dir / "before.png"), after = cine::read_image(dir / "stroke.png");
  ASSERT_TRUE(before && after);
  EXPECT_GT(fraction(*after, 540, 255, 740, 275, green), 0.02);
  EXPECT_LT(fraction(*before, 540, 255, 740, 275, green), 0.005);
  // The stroke is one undo step; two more undo the scale and the Z arrow.
  EXPECT_EQ(arrows_in(dir / "unstroked.cine.json").size(), 1u);
  EXPECT_TRUE(arrows_in(dir / "undone.cine.json").empty());
}

}  // namespace
