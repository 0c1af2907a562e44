#pragma once
// Helpers shared by tests and benchmarks: where the real data is, a scratch folder, timing.
#include <filesystem>
#include <string>
#include <vector>

namespace cine::test {

// ../shared/data/<relative>, next to the project root. Empty path if ../shared/data is absent.
std::filesystem::path shared_data(const std::string& relative);

// A path inside the repository (assets/, tests/data/ ...).
std::filesystem::path source_path(const std::string& relative);

// A fresh, empty scratch folder for one test, under the build tree (test-tmp/<name>.<pid>;
// ./test.sh empties test-tmp before each run).
std::filesystem::path scratch_dir(const std::string& name);

// The cinesplat-cli of this build tree (what the CLI tests run).
std::filesystem::path cli_binary();

// Median of a list of timings (seconds); the list is copied.
double median(std::vector<double> values);

// How many times slower than Release this build runs: 1, or more in the sanitizer builds, which
// instrument every memory access. The few tests that give a run a wall-clock budget multiply it by
// this, so they check the behaviour of the budget, not the speed of the build.
double build_slowdown();

}  // namespace cine::test

// Skips the current test with a message naming the missing file when the shared data is absent.
#define CINE_REQUIRE_SHARED(path_var, relative)                                              \
  const std::filesystem::path path_var = ::cine::test::shared_data(relative);                \
  if (path_var.empty()) GTEST_SKIP() << "../shared/data/" << (relative)                       \
                                     << " is absent; this test needs the shared real data"
