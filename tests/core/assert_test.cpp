// CINE_ASSERT stays on in the Release builds the tests use: a broken invariant aborts with the
// file, the line and the condition instead of passing silently.
#include <gtest/gtest.h>

#include "cine/assert.h"
#include "cine/image.h"
#include "cine/result.h"

namespace {

TEST(CineAssertDeathTest, AViolatedInvariantAbortsNamingFileLineAndCondition) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const int two = 2;
  EXPECT_DEATH(CINE_ASSERT(two + 2 == 5), "assert_test\\.cpp:[0-9]+: CINE_ASSERT failed: two \\+ 2 == 5");
  CINE_ASSERT(two + 2 == 4);  // a holding invariant costs nothing else
}

TEST(CineAssertDeathTest, ReadingTheValueOfAnErrorResultAborts) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const cine::Result<int> r = cine::fail("scene.ply: byte 3: expected float");
  EXPECT_DEATH((void)r.value(), "result\\.h:[0-9]+: CINE_ASSERT failed: ok\\(\\)");
  const cine::Result<int> good = 7;
  EXPECT_DEATH((void)good.error(), "CINE_ASSERT failed: !ok\\(\\)");
}

}  // namespace
