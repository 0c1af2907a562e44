// Inputs fuzz_ply found (tests/data/fuzz/ply/), each read as the CLI and the editor read a file.
#include <gtest/gtest.h>

#include "cine/io/ply.h"
#include "test_support.h"

// A 3DGS header with 0 vertices and SH properties: mapping the properties offset the empty arrays'
// null data() (undefined behaviour under UBSan). It reads as an empty scene.
TEST(PlyFuzzRegression, ZeroVerticesWithShPropertiesReadAsAnEmptyScene) {
  const auto path = cine::test::source_path("tests/data/fuzz/ply/zero_vertices_with_sh.ply");
  auto scene = cine::read_splat_ply(path);
  ASSERT_TRUE(scene) << scene.message();
  EXPECT_EQ(scene->size(), 0u);
}
