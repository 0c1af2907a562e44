// The editor's export end to end under Xvfb: a scripted session on the demo plant chooses the orbit
// camera and a small size in the project's export section, runs `export` (the dialog's Start: the
// export job on its worker thread), and saves. ffprobe counts the video's frames; the saved project
// keeps the camera choice. Skips without xvfb-run or ffprobe.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>

#include "cine/project/project.h"
#include "editor_run.h"

namespace {

namespace fs = std::filesystem;

using cine::test::have_tool;
using cine::test::slurp;

std::string run_output(const std::string& cmd) {
  std::string out;
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  std::array<char, 256> buf{};
  while (pipe && fgets(buf.data(), buf.size(), pipe.get())) out += buf.data();
  return out;
}

TEST(EditorExport, ScriptedExportWritesTheFramesAskedForAndSavesTheCamera) {
  if (!have_tool("xvfb-run")) GTEST_SKIP() << "xvfb-run is not installed; the editor's export test needs it";
  if (!have_tool("ffprobe")) GTEST_SKIP() << "ffprobe is not installed; it counts the exported frames";
  const fs::path dir = cine::test::plant_dir("editor_export");
  const std::string d = dir.string();
  std::ofstream(dir / "session.txt") << "set /export/camera/mode \"orbit\"\n"
                                        "set /export/width 96\n"
                                        "set /export/height 96\n"
                                        "set /export/frames 13\n"
                                        "wait-preview\n"
                                        "export " << d << "/out.mp4\n"
                                        "export " << d << "/frames png\n"
                                        "save " << d << "/saved.cine.json\n"
                                        "quit\n";
  ASSERT_EQ(cine::test::run_editor(d + "/plant.cine.json --script " + d + "/session.txt", dir / "session.log"), 0)
      << slurp(dir / "session.log");

  ASSERT_TRUE(fs::exists(dir / "out.mp4")) << slurp(dir / "session.log");
  const std::string probe = run_output("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                                       "stream=nb_read_frames,width,height -of csv=p=0 " + d + "/out.mp4");
  EXPECT_EQ(probe, "96,96,13\n");
  size_t pngs = 0;
  for (const auto& e : fs::directory_iterator(dir / "frames")) pngs += e.path().extension() == ".png";
  EXPECT_EQ(pngs, 13u);

  auto saved = cine::read_project(dir / "saved.cine.json");
  ASSERT_TRUE(saved) << saved.message();
  EXPECT_EQ(saved->export_settings.camera.mode, cine::ExportCameraSettings::Mode::orbit);
  EXPECT_EQ(saved->export_settings.frames, 13);
}

}  // namespace
