// The editor stopped politely mid-export (SIGTERM, as `kill PID` or a logout sends): the built
// editor under Xvfb, exporting a 100,000-frame video from a scripted session with unsaved changes,
// exits with 143, leaves the video that was there before untouched, removes the export's
// temporaries and keeps the unsaved changes in the autosave side file, which the next session offers.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "cine/project/project.h"
#include "cine/ui/document.h"
#include "editor_run.h"

namespace {
namespace fs = std::filesystem;
using cine::test::slurp;

bool has_temporary(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp-") != std::string::npos) return true;
  return false;
}

// The editor process xvfb-run started (its child named cinesplat), or 0.
pid_t editor_under(pid_t xvfb_run) {
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(e.path() / "stat");
    std::string pid, comm, state;
    pid_t parent = 0;
    if (stat >> pid >> comm >> state >> parent && parent == xvfb_run && comm == "(cinesplat)") return std::stoi(pid);
  }
  return 0;
}

TEST(EditorSignal, SigtermDuringExportKeepsTheOldVideoAndTheUnsavedChanges) {
  if (!cine::test::have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed; the editor's signal test needs it";
  const fs::path dir = cine::test::plant_dir("editor_sigterm");
  const std::string d = dir.string();
  const std::string old_video = "the video of an earlier export";
  std::ofstream(dir / "out.mp4", std::ios::binary) << old_video;
  std::ofstream(dir / "session.txt") << "set /physics/C_k 0.02\n"
                                        "set /export/width 64\n"
                                        "set /export/height 64\n"
                                        "set /export/frames 100000\n"
                                        "wait-preview\n"
                                        "export " << d << "/out.mp4\n"
                                        "quit\n";
  const fs::path log = dir / "session.log";
  const pid_t xvfb_run = fork();
  ASSERT_GE(xvfb_run, 0);
  if (xvfb_run == 0) {
    const std::string project = d + "/plant.cine.json", script = d + "/session.txt";
    FILE* out = std::freopen(log.c_str(), "w", stdout);
    if (!out || dup2(fileno(stdout), STDERR_FILENO) < 0) _exit(126);
    execlp("xvfb-run", "xvfb-run", "-a", "-s", "-screen 0 1280x800x24", CINE_EDITOR_BINARY, project.c_str(),
           "--script", script.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Until the export is under way (its temporary beside out.mp4) and some frames are in.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  // An editor that dies on start ends xvfb-run: that fails at once instead of at the deadline.
  bool ended = false;
  while (!has_temporary(dir) && !ended && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    ended = waitpid(xvfb_run, nullptr, WNOHANG) == xvfb_run;
  }
  if (ended) FAIL() << "the editor ended before its export started: " << slurp(log);
  const pid_t editor = editor_under(xvfb_run);
  if (!has_temporary(dir) || editor == 0) {
    kill(xvfb_run, SIGKILL);
    if (editor) kill(editor, SIGKILL);
    waitpid(xvfb_run, nullptr, 0);
    FAIL() << "the export never started (editor pid " << editor << "): " << slurp(log);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ASSERT_EQ(kill(editor, SIGTERM), 0);
  int status = 0;
  waitpid(xvfb_run, &status, 0);  // xvfb-run ends with the editor's exit status
  ASSERT_TRUE(WIFEXITED(status)) << slurp(log);
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM) << slurp(log);
  EXPECT_EQ(slurp(dir / "out.mp4"), old_video);
  EXPECT_FALSE(has_temporary(dir)) << slurp(log);
  EXPECT_NE(slurp(log).find("the export was cancelled"), std::string::npos) << slurp(log);
  // The unsaved change is in the side file the next session offers to recover.
  const auto side = cine::ui::recovery_file(dir / "plant.cine.json");
  ASSERT_TRUE(side) << slurp(log);
  auto kept = cine::read_project(*side);
  ASSERT_TRUE(kept) << kept.message();
  EXPECT_EQ(kept->model.physics.C_k, 0.02);
  EXPECT_EQ(kept->export_settings.frames, 100000);
}

}  // namespace
