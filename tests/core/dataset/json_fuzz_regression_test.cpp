// Inputs the fuzzers found that once broke the JSON readers (tests/data/fuzz/transforms/ and
// tests/data/fuzz/project/).
#include <gtest/gtest.h>

#include "cine/dataset/dataset.h"
#include "cine/project/project.h"
#include "test_support.h"

// `"camera_angle_x": 0.691111207008E3618`: nlohmann's parser throws out_of_range (406, number
// overflow), not parse_error, for a number past a double's range, and only parse_error was caught,
// so the exception ended the process. Now both readers refuse the file, naming it.
TEST(JsonFuzzRegression, ANumberPastADoublesRangeIsRefusedNamingTheFile) {
  const auto transforms = cine::test::source_path("tests/data/fuzz/transforms/number_past_double_range.json");
  auto dataset = cine::load_dataset(transforms, {});
  ASSERT_FALSE(dataset);
  EXPECT_NE(dataset.message().find("number_past_double_range.json"), std::string::npos) << dataset.message();
  EXPECT_NE(dataset.message().find("number overflow"), std::string::npos) << dataset.message();

  const auto project = cine::test::source_path("tests/data/fuzz/project/number_past_double_range.cine.json");
  auto p = cine::read_project(project);
  ASSERT_FALSE(p);
  EXPECT_NE(p.message().find("number_past_double_range.cine.json"), std::string::npos) << p.message();
  EXPECT_NE(p.message().find("number overflow"), std::string::npos) << p.message();
}
