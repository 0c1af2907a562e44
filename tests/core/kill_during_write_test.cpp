// Nothing is lost when the process dies mid-write: a child process writes a file over and over,
// alternating between two contents, and is SIGKILLed at a random moment, 20 times per writer (more
// until 5 kills have landed inside a write, at most 600).
// Afterwards the file must be exactly one of the two complete contents, never truncated or mixed,
// and the temporary the killed writer left must be removed by the next process that writes there.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>
#include <thread>

#include "cine/atomic_file.h"
#include "cine/io/dot_splat.h"
#include "cine/io/ply.h"
#include "cine/project/project.h"
#include "cine/project/trajectory_file.h"
#include "io/ply_fixture.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;
using Writer = std::function<cine::Status(const fs::path&, int version)>;  // version 0 or 1

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

size_t temporaries_in(const fs::path& dir) {
  size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp-") != std::string::npos) ++n;
  return n;
}

// Runs `body` in a child process and waits for it; returns its exit status.
int in_child(const std::function<void()>& body) {
  const pid_t pid = fork();
  if (pid == 0) {
    body();
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

void kill_during_writes(const std::string& name, const std::string& file_name, const Writer& write) {
  const fs::path root = cine::test::scratch_dir("kill_" + name);
  // The two complete contents, as the writer makes them.
  std::string contents[2];
  for (int v = 0; v < 2; ++v) {
    ASSERT_TRUE(write(root / ("reference" + std::to_string(v) + "-" + file_name), v));
    contents[v] = slurp(root / ("reference" + std::to_string(v) + "-" + file_name));
  }
  ASSERT_NE(contents[0], contents[1]);
  std::mt19937 rng(20261216);
  int killed_mid_write = 0;
  // 20 rounds, and more (up to 600) until 5 kills have landed inside a write: a small file's write
  // is a small part of the writer's loop, and on a loaded machine the kills land mid-write rarely
  // (3 of 200 once for the project file); the extra rounds run only while hits are missing.
  int round = 0;
  for (; round < 600 && (round < 20 || killed_mid_write < 5); ++round) {
    const fs::path dir = root / ("round" + std::to_string(round));
    fs::create_directories(dir);
    const fs::path path = dir / file_name;
    // The old file, copied: this process must not write into the folder itself, or the children it
    // forks would inherit "folder already cleaned" and the cleanup below would show nothing.
    fs::copy_file(root / ("reference0-" + file_name), path);
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      for (int v = 1;; v ^= 1) (void)write(path, v);  // until killed
    }
    std::this_thread::sleep_for(std::chrono::microseconds(std::uniform_int_distribution<int>(0, 30000)(rng)));
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status));
    const std::string now = slurp(path);
    EXPECT_TRUE(now == contents[0] || now == contents[1])
        << name << " round " << round << ": " << path << " is " << now.size() << " bytes, neither complete content ("
        << contents[0].size() << " or " << contents[1].size() << " bytes)";
    if (temporaries_in(dir) > 0) ++killed_mid_write;
    // The next process to write into the folder removes the dead writer's temporary.
    EXPECT_EQ(in_child([&] { _exit(write(path, 0).ok() ? 0 : 1); }), 0);
    EXPECT_EQ(temporaries_in(dir), 0u) << name << " round " << round;
    EXPECT_EQ(slurp(path), contents[0]);
  }
  // The kills must really land inside writes, or the test shows nothing.
  EXPECT_GE(killed_mid_write, 5) << name << ": only " << killed_mid_write << " of " << round << " kills interrupted a write";
}

TEST(KillDuringWrite, PlyWriteLeavesTheOldOrTheNewFile) {
  const cine::SplatScene scenes[2] = {cine::test::random_scene(40000, 1, 1), cine::test::random_scene(40000, 1, 2)};
  kill_during_writes("ply", "scene.ply", [&](const fs::path& p, int v) { return cine::write_splat_ply(p, scenes[v]); });
}

TEST(KillDuringWrite, DotSplatWriteLeavesTheOldOrTheNewFile) {
  const cine::SplatScene scenes[2] = {cine::test::random_scene(200000, 0, 3), cine::test::random_scene(200000, 0, 4)};
  kill_during_writes("splat", "scene.splat", [&](const fs::path& p, int v) { return cine::write_dot_splat(p, scenes[v]); });
}

TEST(KillDuringWrite, ProjectSaveLeavesTheOldOrTheNewFile) {
  auto base = cine::read_project(cine::test::source_path("assets/plant.cine.json"));
  ASSERT_TRUE(base) << base.message();
  cine::Project projects[2] = {*base, *base};
  projects[1].loop.frames = 96;
  projects[1].scene = std::string(200000, 'x') + ".ply";  // long enough that a write takes a while
  kill_during_writes("project", "plant.cine.json", [&](const fs::path& p, int v) { return cine::write_project(p, projects[v]); });
}

TEST(KillDuringWrite, TrajectoryWriteLeavesTheOldOrTheNewFile) {
  const cine::TrajectoryHeader header{.gaussians = 50000, .frames = 4, .fps = 24.f, .dt = 0.1f};
  kill_during_writes("trajectory", "loop.traj", [&](const fs::path& p, int v) {
    return cine::write_trajectory(p, header, [&](uint32_t frame, std::vector<float>& pos, std::vector<float>& rot) {
      for (size_t i = 0; i < pos.size(); ++i) pos[i] = float(i % 97) * 0.01f + float(frame) + float(v);
      for (size_t i = 0; i < rot.size(); ++i) rot[i] = i % 4 == 0 ? 1.f : 0.f;
    });
  });
}

TEST(KillDuringWrite, GenericAtomicWriteLeavesTheOldOrTheNewFile) {
  // The path every other writer (checkpoints, evaluation JSON, PNG frames) goes through.
  const std::string contents[2] = {std::string(4 << 20, 'a'), std::string(3 << 20, 'b')};
  kill_during_writes("atomic", "checkpoint.bin", [&](const fs::path& p, int v) { return cine::write_file_atomic(p, contents[v]); });
}

}  // namespace
