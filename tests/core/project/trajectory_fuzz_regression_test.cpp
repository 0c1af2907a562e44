// Inputs the fuzzers found that once broke the trajectory reader (tests/data/fuzz/trajectory/).
#include <gtest/gtest.h>

#include "cine/project/trajectory_file.h"
#include "test_support.h"

// A 40-byte header declaring 0 Gaussians in 150,995,023 frames passed the size check (every frame
// is 0 bytes) and then allocated 3.6 GB of empty frames. Now refused from the header.
TEST(TrajectoryFuzzRegression, ZeroGaussiansInManyFramesIsRefusedBeforeAllocating) {
  const auto path = cine::test::source_path("tests/data/fuzz/trajectory/zero_gaussians_150m_frames.traj");
  auto t = cine::read_trajectory(path);
  ASSERT_FALSE(t);
  EXPECT_NE(t.message().find(path.string()), std::string::npos) << t.message();
  EXPECT_NE(t.message().find("0 Gaussians in 150995023 frames"), std::string::npos) << t.message();
}
