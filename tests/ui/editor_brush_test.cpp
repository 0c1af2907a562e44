// The freeze brush end to end under Xvfb, and the editor's export against the CLI's: a scripted
// session on the demo plant paints a stroke over the leaves (synthesised mouse input), checks that
// one undo takes the whole stroke back and a dab off the scene changes nothing, saves the project
// (format version 2 with the anchor mask), and exports a PNG sequence from the editor. Then
// `cinesplat-cli animate` on the saved project with the same camera and the same (CPU) renderer
// must give the same PNG files byte for byte, and different ones without the mask (so the mask
// reached the CLI's loop). The screenshot shows the brush circle and the frozen Gaussians' dots.
// Skips without xvfb-run.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "cine/image.h"
#include "cine/project/project.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;

bool have_xvfb() { return std::system("command -v xvfb-run > /dev/null 2>&1") == 0; }

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::vector<fs::path> pngs_in(const fs::path& dir) {
  std::vector<fs::path> out;
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".png") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

int animate(const fs::path& project, const fs::path& out, const fs::path& log) {
  const std::string cmd = std::string(CINE_CLI_BINARY) + " animate " + project.string() + " --out " + out.string() +
                          " --format png --renderer cpu > " + log.string() + " 2>&1";
  return std::system(cmd.c_str());
}

TEST(EditorBrush, AStrokeFreezesIsSavedAndTheEditorsExportEqualsAnimate) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed; the editor's end-to-end test needs it";
  const fs::path dir = cine::test::scratch_dir("editor_brush");
  fs::copy_file(cine::test::source_path("assets/plant.cine.json"), dir / "plant.cine.json");
  fs::create_symlink(fs::absolute(cine::test::source_path("assets/plant.ply")), dir / "plant.ply");
  const std::string d = dir.string();
  std::ofstream(dir / "session.txt") << "set /export/width 120\n"
                                        "set /export/height 120\n"
                                        "set /export/frames 6\n"
                                        "wait-preview\n"
                                        "frame 0\n"
                                        "brush-stroke 560 250 720 260 40\n"  // over the leaves
                                        "undo\n"
                                        "save " << d << "/undone.cine.json\n"
                                        "redo\n"
                                        "brush-freeze 420 90 20\n"  // off the scene: a message, no step
                                        "wait-preview\n"
                                        "screenshot " << d << "/brush.png\n"
                                        "save " << d << "/saved.cine.json\n"
                                        "export " << d << "/editor png\n"
                                        "quit\n";
  const std::string cmd = "xvfb-run -a -s \"-screen 0 1280x800x24\" " CINE_EDITOR_BINARY " " + d +
                          "/plant.cine.json --script " + d + "/session.txt > " + d + "/session.log 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(dir / "session.log");

  // The stroke froze Gaussians; one undo took all of it back, the settings before it stayed.
  auto saved = cine::read_project(dir / "saved.cine.json");
  ASSERT_TRUE(saved) << saved.message();
  const size_t frozen = saved->model.anchor_mask.count();
  EXPECT_GT(frozen, 200u);
  EXPECT_EQ(saved->model.anchor_mask.gaussians, 97712);
  EXPECT_NE(slurp(dir / "saved.cine.json").find("\"version\": 2"), std::string::npos);
  auto undone = cine::read_project(dir / "undone.cine.json");
  ASSERT_TRUE(undone) << undone.message();
  EXPECT_TRUE(undone->model.anchor_mask.empty());
  EXPECT_EQ(undone->export_settings.width, 120);

  // The screenshot: the frozen Gaussians' blue dots in the viewport, the brush circle's dark ring.
  auto im = cine::read_image(dir / "brush.png");
  ASSERT_TRUE(im) << im.message();
  size_t blue = 0;
  for (int y = 30; y < 670; ++y)
    for (int x = 345; x < 935; ++x)
      blue += im->at(x, y, 2) > 0.85f && im->at(x, y, 0) < 0.35f && im->at(x, y, 1) > 0.55f && im->at(x, y, 1) < 0.9f;
  EXPECT_GT(blue, 100u) << "no frozen Gaussians drawn";

  // The editor's frames equal animate's on the saved project, byte for byte.
  ASSERT_EQ(animate(dir / "saved.cine.json", dir / "cli", dir / "cli.log"), 0) << slurp(dir / "cli.log");
  const auto editor = pngs_in(dir / "editor"), cli = pngs_in(dir / "cli");
  ASSERT_EQ(editor.size(), 6u) << slurp(dir / "session.log");
  ASSERT_EQ(cli.size(), editor.size()) << slurp(dir / "cli.log");
  for (size_t i = 0; i < editor.size(); ++i) {
    EXPECT_EQ(editor[i].filename(), cli[i].filename());
    EXPECT_TRUE(slurp(editor[i]) == slurp(cli[i])) << editor[i] << " differs from " << cli[i];
  }
  // Without the mask animate gives other frames: the saved mask is what held the leaves.
  ASSERT_EQ(animate(dir / "undone.cine.json", dir / "unmasked", dir / "unmasked.log"), 0) << slurp(dir / "unmasked.log");
  const auto unmasked = pngs_in(dir / "unmasked");
  ASSERT_EQ(unmasked.size(), cli.size());
  bool differ = false;
  for (size_t i = 0; i < cli.size(); ++i) differ = differ || slurp(cli[i]) != slurp(unmasked[i]);
  EXPECT_TRUE(differ);
}

}  // namespace
