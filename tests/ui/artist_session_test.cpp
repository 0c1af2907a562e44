// Issue 10's "done when": an artist's whole session under Xvfb, as one script on a copy of the demo
// plant. Add a spiral field and move its handles, paint three arrows on the leaves, freeze the pot
// with the brush, drag the stiffness (C_k) and resolution (cluster voxel size) sliders with the
// mouse and see the loop change, undo twice (the two slider drags), export an MP4, a GIF and a PNG
// sequence with a slow orbit, save, quit. Every step's screenshot is checked (not blank, panels in
// place, the arrows' green where they were painted, the brush's dots on the pot, the picture
// changing with the sliders). A second run reopens the saved project (spiral, arrows and mask in
// the file, the mask drawn in the anchored view), and `cinesplat-cli animate` on it with the saved
// orbit camera gives the editor's frames: the PNG files byte for byte, and the MP4s decoded by
// ffmpeg to the same pixels. Skips without xvfb-run or ffmpeg.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "cine/project/project.h"
#include "editor_run.h"

namespace {

namespace fs = std::filesystem;
using cine::test::fraction;
using cine::test::have_tool;
using cine::test::pngs_in;
using cine::test::slurp;

// The viewport's rectangle in a 1280 x 800 window (between the 340-pixel side panels).
constexpr int kX0 = 345, kY0 = 30, kX1 = 935, kY1 = 670;

// The three painted strokes (window pixels, on the leaves) and the brush stroke over the pot.
struct Stroke {
  int x0, y0, x1, y1;
};
constexpr Stroke kArrows[3] = {{600, 230, 690, 200}, {660, 300, 740, 330}, {560, 270, 500, 240}};
constexpr Stroke kPot = {600, 560, 680, 560};


int run(const std::string& cmd, const fs::path& log) { return std::system((cmd + " > " + log.string() + " 2>&1").c_str()); }

int run_script(const fs::path& project, const fs::path& script, const fs::path& log) {
  // A hung session (a dialog left open) fails instead of hanging the suite.
  const int limit = static_cast<int>(240 * cine::test::build_slowdown());
  return run("timeout " + std::to_string(limit) + " xvfb-run -a -s \"-screen 0 1280x800x24\" " CINE_EDITOR_BINARY " " +
                 project.string() + " --script " + script.string(),
             log);
}

cine::Image shot(const fs::path& png) {
  auto im = cine::read_image(png);
  EXPECT_TRUE(im) << png << ": " << im.message();
  return im ? *im : cine::Image(1280, 800, 3);
}

double mean_difference(const cine::Image& a, const cine::Image& b, int x0 = kX0, int y0 = kY0, int x1 = kX1, int y1 = kY1) {
  double sum = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x)
      for (int c = 0; c < 3; ++c) sum += std::abs(a.at(x, y, c) - b.at(x, y, c));
  return sum / (3.0 * (x1 - x0) * (y1 - y0));
}

// Not blank, the side panels' dark ImGui background beside a lit viewport with the plant in it.
void expect_window(const cine::Image& im, const std::string& what) {
  auto dark = [](float r, float g, float b) { return r < 0.2f && g < 0.2f && b < 0.25f; };
  auto white = [](float r, float g, float b) { return r > 0.95f && g > 0.95f && b > 0.95f; };
  auto colourful = [](float r, float g, float b) { return std::max({r, g, b}) - std::min({r, g, b}) > 0.15f; };
  EXPECT_GT(fraction(im, 5, 40, 335, 600, dark), 0.5) << what << ": no Parameters panel";
  EXPECT_GT(fraction(im, 945, 40, 1275, 600, dark), 0.5) << what << ": no Forces panel";
  EXPECT_GT(fraction(im, 5, 690, 1275, 795, dark), 0.5) << what << ": no timeline";
  EXPECT_GT(fraction(im, kX0, kY0, kX1, kY1, white), 0.3) << what << ": the viewport's white background";
  EXPECT_GT(fraction(im, kX0, kY0, kX1, kY1, colourful), 0.03) << what << ": no plant in the viewport";
}

// The painted arrows' green (60, 230, 90), around a point.
double arrow_green(const cine::Image& im, int x, int y, int r = 10) {
  // (also the lighter green of the arrow under the mouse: (150, 255, 160))
  return fraction(im, x - r, y - r, x + r, y + r,
                  [](float rr, float g, float b) { return g > 0.85f && g - rr > 0.3f && g - b > 0.3f; });
}

// The freeze brush's frozen-Gaussian dots (40, 190, 255).
double brush_blue(const cine::Image& im, int x0, int y0, int x1, int y1) {
  return fraction(im, x0, y0, x1, y1, [](float r, float g, float b) { return b > 0.85f && r < 0.35f && g > 0.55f && g < 0.9f; });
}

const cine::FieldSpec* field_of(const cine::Project& p, cine::FieldType t) {
  for (const cine::FieldSpec& f : p.model.fields)
    if (f.type == t) return &f;
  return nullptr;
}

TEST(ArtistSession, EndToEndFromOpenToTheSavedProjectAnimatingLikeTheExport) {
  if (!cine::test::have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed; the editor's end-to-end test needs it";
  if (!have_tool("ffmpeg")) GTEST_SKIP() << "ffmpeg is not installed; it decodes the exported MP4s";
  const fs::path dir = cine::test::plant_dir("artist_session");
  const std::string d = dir.string() + "/";
  std::string script =
      "set /export/width 200\nset /export/height 200\nset /export/frames 6\n"
      "set /export/camera/mode \"orbit\"\nset /export/camera/degrees 30\n"  // a slow orbit: +-15 degrees
      "wait-preview\nframe 24\n"
      "screenshot " + d + "s0_open.png\n"
      // (the editor's own strength: it follows the project's coefficient reading, force_scale.h)
      "add-field spiral tangential=1\nwait-preview\n"
      "screenshot " + d + "s1_spiral.png\n"
      "drag-handle field 1 spiral_center 40 -30\n"
      "drag-handle field 1 axis 50 0\n"
      "wait-preview\nscreenshot " + d + "s2_handles.png\n"
      "save " + d + "handles.cine.json\n"
      "tool arrows\n";
  for (const Stroke& a : kArrows)
    script += "drag " + std::to_string(a.x0) + " " + std::to_string(a.y0) + " " + std::to_string(a.x1) + " " + std::to_string(a.y1) + "\n";
  script += "tool none\nwait-preview\nscreenshot " + d + "s3_arrows.png\n" +
            "brush-stroke " + std::to_string(kPot.x0) + " " + std::to_string(kPot.y0) + " " + std::to_string(kPot.x1) + " " +
            std::to_string(kPot.y1) + " 45\n" +
            "wait-preview\nscreenshot " + d + "s4_brush.png\ntool none\nscreenshot " + d + "s4_still.png\n" +
            "save " + d + "before_sliders.cine.json\n"
            // (a click on the panel's empty foot after each drag takes the mouse and its tooltip off the slider)
            "drag-slider 0.9 C_k\nclick 170 650\nwait-preview\nscreenshot " + d + "s5_stiffness.png\n" +
            // (the clusters view shows the resolution: the colour view's motion barely changes with it)
            "view-mode clusters\nwait 2\nscreenshot " + d + "s6_clusters.png\n" +
            "drag-slider 0.2 cluster voxel size\nclick 170 650\nwait-preview\nscreenshot " + d + "s6_resolution.png\n" +
            "view-mode colour\n" +
            "save " + d + "sliders.cine.json\n" +
            "undo\nundo\nwait-preview\nscreenshot " + d + "s7_undone.png\n" +
            "export " + d + "editor.mp4\nexport " + d + "editor.gif\nexport " + d + "editor_png png\n" +
            // (save as the project's own file: the save-as snapshots above moved the document's path)
            "save " + d + "plant.cine.json\nscreenshot " + d + "s8_saved.png\nquit\n";
  std::ofstream(dir / "session.txt") << script;
  ASSERT_EQ(run_script(dir / "plant.cine.json", dir / "session.txt", dir / "session.log"), 0) << slurp(dir / "session.log");

  auto read = [&](const char* name) {
    auto p = cine::read_project(dir / name);
    EXPECT_TRUE(p) << name << ": " << p.message();
    return p ? *p : cine::Project{};
  };
  const cine::Project handles = read("handles.cine.json"), before = read("before_sliders.cine.json");
  const cine::Project sliders = read("sliders.cine.json"), saved = read("plant.cine.json");

  // The spiral was added and both of its handles moved off the scene's centre and +z axis.
  const cine::FieldSpec* spiral = field_of(handles, cine::FieldType::spiral);
  ASSERT_NE(spiral, nullptr);
  EXPECT_GT((spiral->center - spiral->region.center).norm(), 1e-3) << "the spiral centre handle did not move";
  EXPECT_GT((spiral->axis.normalized() - cine::Vec3d(0, 0, 1)).norm(), 0.05) << "the axis handle did not move";
  EXPECT_NEAR(spiral->tangential, 1.0, 1e-12);

  // Three arrows in one painted field; the pot frozen by the brush.
  const cine::FieldSpec* painted = field_of(before, cine::FieldType::painted);
  ASSERT_NE(painted, nullptr);
  EXPECT_EQ(painted->arrows.size(), 3u);
  EXPECT_GT(before.model.anchor_mask.count(), 200u);

  // The sliders moved C_k and the voxel size; undo twice took both drags back (one step each) and
  // left everything before them.
  EXPECT_GT(sliders.model.physics.C_k, 2 * before.model.physics.C_k);
  EXPECT_LT(sliders.model.clustering.voxel_size, 0.5 * before.model.clustering.voxel_size);
  EXPECT_EQ(saved.model.physics.C_k, before.model.physics.C_k);
  EXPECT_EQ(saved.model.clustering.voxel_size, before.model.clustering.voxel_size);
  EXPECT_EQ(saved.model.anchor_mask.count(), before.model.anchor_mask.count());
  ASSERT_NE(field_of(saved, cine::FieldType::painted), nullptr);
  EXPECT_EQ(field_of(saved, cine::FieldType::painted)->arrows.size(), 3u);
  ASSERT_NE(field_of(saved, cine::FieldType::spiral), nullptr);
  EXPECT_EQ(saved.export_settings.camera.mode, cine::ExportCameraSettings::Mode::orbit);
  const std::string text = slurp(dir / "plant.cine.json");
  for (const char* key : {"\"anchor_mask\"", "\"spiral\"", "\"painted\"", "\"arrows\"", "\"orbit\""})
    EXPECT_NE(text.find(key), std::string::npos) << key << " is not in the saved project";

  // Screenshots: each step's window, and what the step drew.
  const char* names[] = {"s0_open", "s1_spiral", "s2_handles", "s3_arrows", "s4_brush", "s4_still", "s5_stiffness", "s6_clusters", "s6_resolution", "s7_undone", "s8_saved"};
  std::vector<cine::Image> shots;
  for (const char* n : names) {
    shots.push_back(shot(dir / (std::string(n) + ".png")));
    expect_window(shots.back(), n);
  }
  // The spiral's handles appear (its region sphere's blue circles: its centre and axis arrow lie
  // inside the crown, drawn dimmed), and the handle drags change the picture.
  auto region_blue = [](float r, float g, float b) { return r < 0.6f && g > 0.7f && b > 0.9f; };
  EXPECT_GT(fraction(shots[1], kX0, kY0, kX1, kY1, region_blue), fraction(shots[0], kX0, kY0, kX1, kY1, region_blue) + 1e-4);
  EXPECT_GT(mean_difference(shots[1], shots[2]), 0.002);
  // Each arrow's green at the middle of its stroke, none there before.
  for (const Stroke& a : kArrows) {
    const int x = (a.x0 + a.x1) / 2, y = (a.y0 + a.y1) / 2;
    EXPECT_GT(arrow_green(shots[3], x, y), 0.03) << "no arrow drawn at " << x << "," << y;
    EXPECT_LT(arrow_green(shots[2], x, y), 0.01) << "arrow green at " << x << "," << y << " before painting";
  }
  // The brush's blue dots over the pot (the brush is still on in s4), none before.
  EXPECT_GT(brush_blue(shots[4], kPot.x0 - 40, kPot.y0 - 40, kPot.x1 + 40, kPot.y1 + 40), 0.02);
  EXPECT_LT(brush_blue(shots[3], kPot.x0 - 40, kPot.y0 - 40, kPot.x1 + 40, kPot.y1 + 40), 0.002);
  // The loop changes with each slider (same frame, paused), and comes back with the undos.
  const cine::Image &still = shots[5], &stiff = shots[6], &clusters = shots[7], &resolution = shots[8], &undone = shots[9];
  const double stiffened = mean_difference(still, stiff);
  EXPECT_GT(stiffened, 0.002) << "C_k did not change the loop";
  EXPECT_GT(mean_difference(clusters, resolution), 0.02) << "the voxel size did not change the clusters";
  EXPECT_LT(mean_difference(undone, still), 0.1 * stiffened) << "the undos did not bring the loop back";

  // The exports: 6 frames each of the MP4 and PNG sequence, a GIF.
  EXPECT_EQ(slurp(dir / "editor.gif").substr(0, 6), "GIF89a");
  const auto editor_png = pngs_in(dir / "editor_png");
  ASSERT_EQ(editor_png.size(), 6u) << slurp(dir / "session.log");

  // Reopen: the saved project opens with its mask (the brush's dots on the pot: the plant's box
  // anchor already holds the pot, so the anchored view alone would not show the mask).
  std::ofstream(dir / "reopen.txt") << "wait-preview\nframe 24\ntool brush\nscreenshot " << d << "r0_reopened.png\n"
                                    << "tool none\nview-mode anchored\nscreenshot " << d << "r1_anchored.png\nquit!\n";
  ASSERT_EQ(run_script(dir / "plant.cine.json", dir / "reopen.txt", dir / "reopen.log"), 0) << slurp(dir / "reopen.log");
  const cine::Image reopened = shot(dir / "r0_reopened.png");
  expect_window(reopened, "reopened");
  EXPECT_GT(brush_blue(reopened, kPot.x0 - 40, kPot.y0 - 40, kPot.x1 + 40, kPot.y1 + 40), 0.02) << "no mask after reopening";
  const cine::Image anchored = shot(dir / "r1_anchored.png");
  expect_window(anchored, "reopened, anchored view");
  auto mask_blue = [](float r, float g, float b) { return r < 0.3f && g > 0.45f && g < 0.65f && b > 0.9f; };
  EXPECT_GT(fraction(anchored, kPot.x0 - 20, kPot.y0 - 20, kPot.x1 + 20, kPot.y1 + 20, mask_blue), 0.2);
  EXPECT_GT(arrow_green(anchored, (kArrows[0].x0 + kArrows[0].x1) / 2, (kArrows[0].y0 + kArrows[0].y1) / 2), 0.03);

  // animate on the saved project, with its saved orbit camera: the editor's frames.
  const std::string cli = std::string(CINE_CLI_BINARY) + " animate " + d + "plant.cine.json --renderer cpu";
  ASSERT_EQ(run(cli + " --format png --out " + d + "cli_png", dir / "cli_png.log"), 0) << slurp(dir / "cli_png.log");
  const auto cli_png = pngs_in(dir / "cli_png");
  ASSERT_EQ(cli_png.size(), editor_png.size());
  for (size_t i = 0; i < cli_png.size(); ++i)
    EXPECT_TRUE(slurp(cli_png[i]) == slurp(editor_png[i])) << editor_png[i] << " differs from " << cli_png[i];
  // The orbit moves the camera: the first and last frames differ.
  EXPECT_NE(slurp(editor_png.front()), slurp(editor_png.back()));
  ASSERT_EQ(run(cli + " --format mp4 --out " + d + "cli.mp4", dir / "cli_mp4.log"), 0) << slurp(dir / "cli_mp4.log");
  for (const char* v : {"editor", "cli"}) {
    fs::create_directories(dir / (std::string(v) + "_mp4"));
    ASSERT_EQ(run("ffmpeg -v error -i " + d + v + ".mp4 " + d + v + "_mp4/%03d.png", dir / "ffmpeg.log"), 0) << slurp(dir / "ffmpeg.log");
  }
  fs::create_directories(dir / "editor_gif");
  ASSERT_EQ(run("ffmpeg -v error -i " + d + "editor.gif " + d + "editor_gif/%03d.png", dir / "ffmpeg.log"), 0) << slurp(dir / "ffmpeg.log");
  EXPECT_EQ(pngs_in(dir / "editor_gif").size(), 6u) << "the GIF's frames";
  const auto editor_mp4 = pngs_in(dir / "editor_mp4"), cli_mp4 = pngs_in(dir / "cli_mp4");
  ASSERT_EQ(editor_mp4.size(), 6u);
  ASSERT_EQ(cli_mp4.size(), editor_mp4.size());
  for (size_t i = 0; i < cli_mp4.size(); ++i) {
    if (slurp(cli_mp4[i]) == slurp(editor_mp4[i])) continue;
    EXPECT_GE(cine::psnr(shot(cli_mp4[i]), shot(editor_mp4[i])), 45.0) << editor_mp4[i];
  }
}

}  // namespace
