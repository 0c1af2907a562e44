#pragma once
// Nothing is lost when the process dies mid-write: a child process writes a file over and over,
// alternating between two contents, and is SIGKILLed at a random moment, 20 times per writer (more,
// up to 600, until enough kills have landed inside a write). Afterwards the file must be exactly one
// of the two complete contents, never truncated or mixed, and the temporaries the killed writer left
// must be removed by the next process that writes there. Used by tests/core (PLY, .splat, project,
// trajectory, checkpoints), tests/gpu (video export) and tests/ui (autosave).
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>
#include <string>
#include <thread>

#include "cine/result.h"
#include "test_support.h"

namespace cine::test {

using KillWriter = std::function<cine::Status(const std::filesystem::path&, int version)>;  // version 0 or 1

struct KillPlan {
  int min_mid_write = 5;        // kills that must find a temporary beside the file
  int max_delay_us = 30000;     // each kill comes 0 .. max_delay_us after the writer starts
};

inline std::string file_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline size_t temporaries_in(const std::filesystem::path& dir) {
  size_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp-") != std::string::npos) ++n;
  return n;
}

// Runs `body` in a child process and waits for it; returns its exit status.
inline int in_child(const std::function<void()>& body) {
  const pid_t pid = fork();
  if (pid == 0) {
    body();
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

// Waits for every process orphaned by a killed writer (ffmpeg, which goes on to the end of its
// input once the writer dies): this process is their subreaper while kill_during_writes runs, so
// nothing is still writing when the folder is looked at.
inline void reap_orphans() {
  while (waitpid(-1, nullptr, 0) > 0 || errno == EINTR) {
  }
}

inline void kill_during_writes(const std::string& name, const std::string& file_name, const KillWriter& write,
                               KillPlan plan = {}) {
  namespace fs = std::filesystem;
  const fs::path root = scratch_dir("kill_" + name);
  // The two complete contents, as the writer makes them.
  std::string contents[2];
  for (int v = 0; v < 2; ++v) {
    const fs::path reference = root / ("reference" + std::to_string(v)) / file_name;
    fs::create_directories(reference.parent_path());
    // In a child: this process must not write into any folder itself, or the children it forks would
    // inherit "folder already cleaned" and the cleanup checked below would show nothing.
    ASSERT_EQ(in_child([&] { _exit(write(reference, v).ok() ? 0 : 1); }), 0) << name << ": writing " << reference;
    contents[v] = file_bytes(reference);
  }
  ASSERT_NE(contents[0], contents[1]);
  ASSERT_EQ(prctl(PR_SET_CHILD_SUBREAPER, 1), 0);
  std::mt19937 rng(20261216);
  int killed_mid_write = 0;
  // 20 rounds, and more (up to 600) until enough kills have landed inside a write: a small file's
  // write is a small part of the writer's loop, and on a loaded machine the kills land mid-write
  // rarely; the extra rounds run only while hits are missing.
  int round = 0;
  for (; round < 600 && (round < 20 || killed_mid_write < plan.min_mid_write); ++round) {
    const fs::path dir = root / ("round" + std::to_string(round));
    fs::create_directories(dir);
    const fs::path path = dir / file_name;
    fs::copy_file(root / "reference0" / file_name, path);  // the old file
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      for (int v = 1;; v ^= 1) (void)write(path, v);  // until killed
    }
    std::this_thread::sleep_for(
        std::chrono::microseconds(std::uniform_int_distribution<int>(0, plan.max_delay_us)(rng)));
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status));
    reap_orphans();
    const std::string now = file_bytes(path);
    EXPECT_TRUE(now == contents[0] || now == contents[1])
        << name << " round " << round << ": " << path << " is " << now.size() << " bytes, neither complete content ("
        << contents[0].size() << " or " << contents[1].size() << " bytes)";
    if (temporaries_in(dir) > 0) ++killed_mid_write;
    // The next process to write into the folder removes the dead writer's temporaries.
    EXPECT_EQ(in_child([&] { _exit(write(path, 0).ok() ? 0 : 1); }), 0);
    EXPECT_EQ(temporaries_in(dir), 0u) << name << " round " << round;
    EXPECT_EQ(file_bytes(path), contents[0]);
  }
  prctl(PR_SET_CHILD_SUBREAPER, 0);
  // The kills must really land inside writes, or the test shows nothing.
  EXPECT_GE(killed_mid_write, plan.min_mid_write)
      << name << ": only " << killed_mid_write << " of " << round << " kills interrupted a write";
  std::printf("%s: %d of %d kills landed inside a write\n", name.c_str(), killed_mid_write, round);
}

}  // namespace cine::test
