// A polite kill (SIGTERM, what `kill PID`, systemd and CI runners send) stops a long cinesplat-cli
// job the way Ctrl-C (SIGINT) does: the built `animate`, killed mid-export, and `simulate`, killed
// mid-simulation, exit with 128 + the signal (143, 130), leave the file that was there before
// untouched and remove their temporary files. Skips if the CLI is not built.
#include <signal.h>

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <iterator>
#include <thread>

#include "cine/gpu/child_process.h"
#include "test_support.h"

namespace {
namespace fs = std::filesystem;

using cine::test::cli_binary;

std::string contents(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(CliSignal, SigtermDuringAnimateKeepsTheOldVideoAndRemovesTheTemporary) {
  if (!fs::exists(cli_binary())) GTEST_SKIP() << cli_binary() << " is not built";
  const fs::path dir = cine::test::scratch_dir("cli_sigterm_animate");
  const fs::path out = dir / "loop.mp4";
  const std::string old_video = "the video of an earlier export";
  std::ofstream(out, std::ios::binary) << old_video;
  cine::gpu::ChildProcess cli;
  // 100,000 video frames: still exporting whenever the signal comes.
  ASSERT_TRUE(cli.start({cli_binary().string(), "animate", cine::test::source_path("assets/plant.cine.json").string(),
                         "--frames", "6", "--video-frames", "100000", "--size", "64x64", "--renderer", "cpu",
                         "--out", out.string()},
                        dir / "cli.log")
                  .ok());
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  auto exporting = [&] {
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().filename().string().rfind("loop.mp4.tmp-", 0) == 0) return true;
    return false;
  };
  while (!exporting() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(exporting()) << "the export never started: " << cine::gpu::tail_of_file(dir / "cli.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // some frames into the encoder
  cli.send_signal(SIGTERM);
  EXPECT_EQ(cli.close_and_wait(), 128 + SIGTERM) << cine::gpu::tail_of_file(dir / "cli.log");
  EXPECT_EQ(contents(out), old_video);
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  EXPECT_NE(cine::gpu::tail_of_file(dir / "cli.log").find("cancelled"), std::string::npos);
}

bool log_has(const fs::path& log, const std::string& text) { return contents(log).find(text) != std::string::npos; }

// `simulate` of a 100,000-frame loop, sent `signal_number` once its model is built and the
// simulation runs: it stops at the next frame, keeps the old trajectory and leaves no temporary.
void signal_during_simulate(int signal_number, const std::string& name) {
  if (!fs::exists(cli_binary())) GTEST_SKIP() << cli_binary() << " is not built";
  const fs::path dir = cine::test::scratch_dir(name);
  const fs::path out = dir / "loop.traj";
  const std::string old_trajectory = "the trajectory of an earlier run";
  std::ofstream(out, std::ios::binary) << old_trajectory;
  const fs::path log = dir / "cli.log";
  cine::gpu::ChildProcess cli;
  ASSERT_TRUE(cli.start({cli_binary().string(), "simulate", cine::test::source_path("assets/plant.cine.json").string(),
                         "--frames", "100000", "--out", out.string()},
                        log)
                  .ok());
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  while (!log_has(log, "model built") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(log_has(log, "model built")) << "the simulation never started: " << cine::gpu::tail_of_file(log);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // some frames into the simulation
  cli.send_signal(signal_number);
  EXPECT_EQ(cli.close_and_wait(), 128 + signal_number) << cine::gpu::tail_of_file(log);
  EXPECT_EQ(contents(out), old_trajectory);
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  EXPECT_TRUE(log_has(log, "simulate cancelled")) << cine::gpu::tail_of_file(log);
  EXPECT_FALSE(log_has(log, "simulated ")) << "it went on after the signal: " << cine::gpu::tail_of_file(log);
}

TEST(CliSignal, SigtermDuringSimulateKeepsTheOldTrajectoryAndRemovesTheTemporary) {
  signal_during_simulate(SIGTERM, "cli_sigterm_simulate");
}

TEST(CliSignal, SigintDuringSimulateKeepsTheOldTrajectoryAndRemovesTheTemporary) {
  signal_during_simulate(SIGINT, "cli_sigint_simulate");
}

}  // namespace
