// The viewport's render size while the picture is in motion (cine/ui/preview_resolution.h): half
// the preview size while the camera moves or the mouse holds a slider or handle, the full preview
// size when it lets go; and end to end under Xvfb, a dragged Parameters slider renders its
// pictures at half the size of those rendered with the mouse free (--stats). Skips without xvfb-run.
#include <gtest/gtest.h>

#include <cstdio>

#include "cine/ui/preview_resolution.h"
#include "editor_run.h"

namespace {

namespace fs = std::filesystem;
using cine::ui::preview_render_size;

TEST(PreviewResolution, HalfWhileTheCameraMovesOrADragIsHeldFullWhenStill) {
  const auto still = preview_render_size(600, 400, 0.5f, {});
  EXPECT_EQ(still.width, 300);
  EXPECT_EQ(still.height, 200);
  for (const cine::ui::PreviewMotion m : {cine::ui::PreviewMotion{true, false}, cine::ui::PreviewMotion{false, true},
                                          cine::ui::PreviewMotion{true, true}}) {
    const auto moving = preview_render_size(600, 400, 0.5f, m);
    EXPECT_EQ(moving.width, 150);
    EXPECT_EQ(moving.height, 100);
  }
  const auto full = preview_render_size(600, 400, 1.f, {false, true});
  EXPECT_EQ(full.width, 300);
  EXPECT_EQ(preview_render_size(10, 10, 0.25f, {true, true}).width, 16) << "never below 16 pixels";
}

TEST(PreviewResolution, ASliderDragRendersAtHalfTheStillSize) {
  if (!cine::test::have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed; the editor's end-to-end test needs it";
  const fs::path dir = cine::test::plant_dir("preview_resolution");
  std::ofstream(dir / "drag.txt") << "wait-preview\npause\nframe 10\n"
                                     "drag-slider 0.75 C_k\n"
                                     "wait-preview\nwait 5\n"
                                     "quit!\n";
  ASSERT_EQ(cine::test::run_editor((dir / "plant.cine.json").string() + " --script " + (dir / "drag.txt").string() + " --stats",
                                   dir / "drag.log"),
            0)
      << cine::test::slurp(dir / "drag.log");
  const std::string log = cine::test::slurp(dir / "drag.log");
  // Parsed with sscanf: <regex> under GCC 12's ASan build trips a false -Wmaybe-uninitialized.
  const std::string key = " pictures rendered while a slider or handle was held";
  const size_t at = log.find(key);
  ASSERT_NE(at, std::string::npos) << log;
  const size_t line = log.rfind('\n', at) + 1;  // npos + 1 == 0: the first line
  int held = 0, dw = 0, dh = 0, sw = 0, sh = 0;
  ASSERT_EQ(std::sscanf(log.c_str() + line, "%*[^0-9]%d pictures rendered while a slider or handle was held, at %dx%d; with the mouse free %dx%d",
                        &held, &dw, &dh, &sw, &sh),
            5)
      << log.substr(line, 200);
  EXPECT_GE(held, 1);
  EXPECT_GT(sw, 100) << "the still picture was rendered after the release";
  EXPECT_NEAR(dw, sw / 2, 1);
  EXPECT_NEAR(dh, sh / 2, 1);
}

}  // namespace
