// cinesplat-cli orbit end to end (the built binary, real EGL, real ffmpeg): a loop of N frames holds
// N frames, and Ctrl-C (SIGINT) leaves nothing under the output name. Skips if the CLI is not built.
#include <signal.h>

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "cine/gpu/child_process.h"
#include "test_support.h"

namespace {
namespace fs = std::filesystem;

using cine::test::cli_binary;

TEST(CliOrbit, WritesALoopOfExactlyNFrames) {
  CINE_REQUIRE_SHARED(scene, "ply/train-1000.ply");
  if (!fs::exists(cli_binary())) GTEST_SKIP() << cli_binary() << " is not built";
  const fs::path dir = cine::test::scratch_dir("cli_orbit");
  const fs::path out = dir / "orbit.gif";
  auto run = cine::gpu::run_and_capture({cli_binary().string(), "-q", "orbit", scene.string(), "--frames", "10",
                                         "--size", "48x40", "--fps", "20", "--up", "0,-1,0", "--out", out.string()});
  ASSERT_TRUE(run.ok()) << run.message();
  auto probe = cine::gpu::run_and_capture({"ffprobe", "-v", "error", "-count_frames", "-show_entries",
                                           "stream=nb_read_frames,width,height", "-of", "csv=p=0", out.string()});
  ASSERT_TRUE(probe.ok()) << probe.message();
  EXPECT_EQ(*probe, "48,40,10\n");
}

TEST(CliOrbit, CtrlCLeavesNoFile) {
  CINE_REQUIRE_SHARED(scene, "ply/train-1000.ply");
  if (!fs::exists(cli_binary())) GTEST_SKIP() << cli_binary() << " is not built";
  const fs::path dir = cine::test::scratch_dir("cli_orbit_cancel");
  const fs::path out = dir / "orbit.mp4";
  cine::gpu::ChildProcess cli;
  ASSERT_TRUE(cli.start({cli_binary().string(), "orbit", scene.string(), "--frames", "100000", "--size", "64x64",
                         "--out", out.string()},
                        dir / "cli.log")
                  .ok());
  // Wait until the export is under way (its temporary file exists), then press "Ctrl-C".
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  auto exporting = [&] {
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().filename().string().rfind("orbit.mp4.tmp-", 0) == 0) return true;
    return false;
  };
  while (!exporting() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(exporting()) << "the export never started: " << cine::gpu::tail_of_file(dir / "cli.log");
  cli.send_signal(SIGINT);
  EXPECT_EQ(cli.close_and_wait(), 130) << cine::gpu::tail_of_file(dir / "cli.log");
  EXPECT_FALSE(fs::exists(out));
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  EXPECT_NE(cine::gpu::tail_of_file(dir / "cli.log").find("cancelled"), std::string::npos);
}

}  // namespace
