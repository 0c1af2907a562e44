// Replays every fuzzer seed (tests/fuzz/corpus/<target>/) and every input that once crashed a
// fuzzer (tests/data/fuzz/<target>/) through the same reader calls as the fuzzers
// (tests/fuzz/fuzz_targets.h), in the ordinary suite and, in CI, under ASan+UBSan. An input that
// crashes kills the test process, which fails the test.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "fuzz/fuzz_targets.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;

// Runs every file of the target's seed and regression folders; returns how many ran.
size_t replay(const cine::fuzz::NamedTarget& target) {
  size_t ran = 0;
  for (const fs::path& dir : {cine::test::source_path(std::string("tests/fuzz/corpus/") + target.name),
                             cine::test::source_path(std::string("tests/data/fuzz/") + target.name)}) {
    if (!fs::is_directory(dir)) continue;
    for (const auto& entry : fs::directory_iterator(dir)) {
      std::ifstream in(entry.path(), std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      SCOPED_TRACE(entry.path().string());
      target.run(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
      ++ran;
    }
  }
  return ran;
}

TEST(FuzzRegression, EveryTargetHasSeedsAndReplaysThemWithoutCrashing) {
  for (const auto& target : cine::fuzz::targets()) {
    SCOPED_TRACE(target.name);
    EXPECT_GE(replay(target), 1u) << "no seeds in tests/fuzz/corpus/" << target.name;
  }
}

}  // namespace
