// The editor end to end under Xvfb: a scripted session on the demo plant project (open, paint
// three arrows on the leaves and one off the scene, add a spiral and drag its region handle, set
// a key, undo twice, save, quit), then
// the saved project re-opened. Checks the saved projects and the screenshots (not blank, the side
// panels and the viewport where they belong, the field arrows drawn). Skips without xvfb-run.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "cine/project/project.h"
#include "editor_run.h"

namespace {

namespace fs = std::filesystem;
using cine::test::fraction;
using cine::test::have_xvfb;
using cine::test::run_editor;
using cine::test::slurp;

void expect_editor_layout(const fs::path& png) {
  auto im = cine::read_image(png);
  ASSERT_TRUE(im) << im.message();
  ASSERT_EQ(im->width, 1280);
  ASSERT_EQ(im->height, 800);
  auto dark = [](float r, float g, float b) { return r < 0.2f && g < 0.2f && b < 0.2f; };
  // Side panels (ImGui's dark windows) left and right of the viewport; on the left, the strip right
  // of the widgets' labels (the widgets themselves fill the panel's height).
  EXPECT_GT(fraction(*im, 250, 590, 320, 670, dark), 0.8) << png;
  EXPECT_GT(fraction(*im, 950, 620, 1275, 660, dark), 0.8) << png;
  // The viewport shows the plant on its white background: white and green pixels.
  auto white = [](float r, float g, float b) { return r > 0.95f && g > 0.95f && b > 0.95f; };
  auto green = [](float r, float g, float b) { return g > r + 0.05f && g > b + 0.05f; };
  EXPECT_GT(fraction(*im, 345, 30, 935, 670, white), 0.2) << png;
  EXPECT_GT(fraction(*im, 345, 30, 935, 670, green), 0.03) << png;
}

TEST(EditorSession, ScriptedSessionSavesWhatWasDoneAndUndone) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed; the editor's end-to-end test needs it";
  const fs::path dir = cine::test::plant_dir("editor_session");
  const std::string d = dir.string();
  std::ofstream(dir / "session.txt") << "wait-preview\n"
                                        "frame 12\n"
                                        "screenshot " << d << "/open.png\n"
                                        "tool arrows\n"
                                        "drag 640 250 700 230\n"
                                        "drag 600 300 560 260\n"
                                        "drag 680 320 720 330\n"
                                        "drag 400 100 450 100\n"  // off the scene: refused
                                        "tool none\n"
                                        "add-field spiral\n"
                                        "drag-handle field 2 region_center 60 -40\n"
                                        "set /physics/C_k 0.3\n"
                                        "wait-preview\n"
                                        "screenshot " << d << "/spiral.png\n"
                                        "save " << d << "/edited.cine.json\n"
                                        "undo\n"
                                        "undo\n"
                                        "save " << d << "/undone.cine.json\n"
                                        "quit\n";
  ASSERT_EQ(run_editor((dir / "plant.cine.json").string() + " --script " + d + "/session.txt", dir / "session.log"), 0)
      << slurp(dir / "session.log");
  expect_editor_layout(dir / "open.png");
  expect_editor_layout(dir / "spiral.png");
  // The spiral's axis and the wind's direction: arrows in the handles' orange.
  auto im = cine::read_image(dir / "spiral.png");
  ASSERT_TRUE(im);
  auto orange = [](float r, float g, float b) { return r > 0.9f && g > 0.6f && g < 0.85f && b < 0.3f; };
  EXPECT_GT(fraction(*im, 345, 30, 935, 670, orange), 0.0005);
  // The painted arrows are drawn where they were painted (their tails at the presses).
  auto green = [](float r, float g, float b) { return r < 0.3f && g > 0.85f && b < 0.4f && b > 0.25f; };
  for (auto [x, y] : {std::pair{640, 250}, {600, 300}, {680, 320}})
    EXPECT_GT(fraction(*im, x - 5, y - 5, x + 6, y + 6, green), 0.05) << "no arrow tail at " << x << "," << y;

  auto edited = cine::read_project(dir / "edited.cine.json");
  ASSERT_TRUE(edited) << edited.message();
  ASSERT_EQ(edited->model.fields.size(), 3u);  // the wind, the painted arrows, the spiral
  EXPECT_EQ(edited->model.fields[1].type, cine::FieldType::painted);
  EXPECT_EQ(edited->model.fields[1].arrows.size(), 3u);  // the stroke off the scene added nothing
  EXPECT_EQ(edited->model.fields[2].type, cine::FieldType::spiral);
  EXPECT_EQ(edited->model.physics.C_k, 0.3);
  auto undone = cine::read_project(dir / "undone.cine.json");
  ASSERT_TRUE(undone) << undone.message();
  ASSERT_EQ(undone->model.fields.size(), 3u);  // two undos: the key and the drag, not the spiral
  const auto original = cine::read_project(cine::test::source_path("assets/plant.cine.json"));
  ASSERT_TRUE(original) << original.message();
  EXPECT_NE(original->model.physics.C_k, 0.3);
  EXPECT_EQ(undone->model.physics.C_k, original->model.physics.C_k);  // back to the demo project's
  EXPECT_GT((edited->model.fields[2].region.center - undone->model.fields[2].region.center).norm(), 1e-3)
      << "the region handle drag moved the centre, and undo moved it back";
  EXPECT_EQ(undone->scene, "plant.ply");

  // The saved project opens again.
  ASSERT_EQ(run_editor((dir / "undone.cine.json").string() + " --screenshot " + d + "/reopened.png", dir / "reopen.log"), 0)
      << slurp(dir / "reopen.log");
  expect_editor_layout(dir / "reopened.png");
}

TEST(EditorSession, ABadFileIsRefusedWithTheLoadersMessage) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed; the editor's end-to-end test needs it";
  const fs::path dir = cine::test::scratch_dir("editor_bad_file");
  std::ofstream(dir / "bad.cine.json") << "{\"format\": \"cinesplat-project\", \"version\": 1}";
  EXPECT_NE(run_editor((dir / "bad.cine.json").string() + " --screenshot " + dir.string() + "/x.png", dir / "log"), 0);
  EXPECT_NE(slurp(dir / "log").find("/scene: missing"), std::string::npos) << slurp(dir / "log");
}

// A setting that makes the simulation diverge: the core's message in the window's status line (its
// red), the last good loop still playing in the viewport, and nothing in the document but the edit.
TEST(EditorSession, ADivergingSettingShowsTheCoresMessageAndKeepsTheLastGoodLoop) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed; the editor's end-to-end test needs it";
  const fs::path dir = cine::test::plant_dir("editor_diverge");
  const std::string d = dir.string() + "/";
  std::ofstream(dir / "diverge.txt") << "wait-preview\npause\nframe 18\nscreenshot " << d << "good.png\n"
                                     << "set /physics/integrator \"explicit_euler\"\nset /physics/C_k 1000\n"
                                     << "wait-preview\npause\nframe 18\nscreenshot " << d << "bad.png\n"
                                     << "save " << d << "diverged.cine.json\nquit!\n";
  ASSERT_EQ(run_editor((dir / "plant.cine.json").string() + " --script " + d + "diverge.txt", dir / "log"), 0)
      << slurp(dir / "log");
  expect_editor_layout(dir / "good.png");
  expect_editor_layout(dir / "bad.png");
  auto good = cine::read_image(dir / "good.png"), bad = cine::read_image(dir / "bad.png");
  ASSERT_TRUE(good && bad);
  // The status line (below the timeline's progress row): the message's red, none before.
  auto red = [](float r, float g, float b) { return r > 0.9f && g > 0.35f && g < 0.55f && b > 0.35f && b < 0.55f; };
  EXPECT_GT(fraction(*bad, 5, 725, 1275, 795, red), 0.002) << "no preview error in the status line";
  EXPECT_LT(fraction(*good, 5, 725, 1275, 795, red), 0.0005);
  // The viewport shows the same frame of the same (last good) loop.
  double diff = 0;
  for (int y = 30; y < 670; ++y)
    for (int x = 345; x < 935; ++x)
      for (int c = 0; c < 3; ++c) diff += std::abs(good->at(x, y, c) - bad->at(x, y, c));
  EXPECT_LT(diff / (3.0 * 590 * 640), 0.002) << "the viewport did not keep the last good loop";
  // The document holds the edit and nothing else changed.
  auto before = cine::read_project(dir / "plant.cine.json"), after = cine::read_project(dir / "diverged.cine.json");
  ASSERT_TRUE(before && after) << before.message() << after.message();
  EXPECT_EQ(after->model.physics.integrator, cine::Integrator::explicit_euler);
  EXPECT_EQ(after->model.physics.C_k, 1000);
  before->model.physics.integrator = after->model.physics.integrator;
  before->model.physics.C_k = after->model.physics.C_k;
  auto a = cine::project_to_json(*after), b = cine::project_to_json(*before);
  a.erase("scene"), b.erase("scene");  // (written relative to each file's folder: the same folder here)
  EXPECT_EQ(a.dump(), b.dump());
}

}  // namespace
