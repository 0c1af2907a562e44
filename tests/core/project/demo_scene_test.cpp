#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "cine/project/demo_scene.h"
#include "cine/io/ply.h"
#include "cine/rng.h"
#include "test_support.h"

namespace cine {
namespace {

std::string file_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(DemoScene, RegeneratingGivesTheShippedAssetBitForBit) {
  const SplatScene plant = make_demo_plant(1);
  const auto path = test::scratch_dir("demo_scene") / "plant.ply";
  ASSERT_TRUE(write_splat_ply(path, plant).ok());
  const std::string shipped = file_bytes(test::source_path("assets/plant.ply"));
  ASSERT_FALSE(shipped.empty()) << "assets/plant.ply is missing";
  EXPECT_TRUE(file_bytes(path) == shipped) << "make_demo_plant(1) no longer reproduces assets/plant.ply; "
                                              "regenerate it with cinesplat-cli demo-scene --out assets/plant.ply";
}

TEST(DemoScene, IsAPlantShapedScene) {
  const SplatScene plant = make_demo_plant(1);
  ASSERT_TRUE(plant.consistent());
  EXPECT_EQ(plant.sh_degree, 0);
  EXPECT_GE(plant.size(), 80000u);
  EXPECT_LE(plant.size(), 120000u);
  const Aabb box = plant.bounds();
  EXPECT_NEAR(box.min.z(), 0.f, 1e-3);  // the pot stands on z = 0
  EXPECT_GT(box.max.z(), 0.6f);
  EXPECT_LT(box.max.z(), 1.0f);
  // Most Gaussians are thin leaf pieces: one scale much smaller than the others, above the pot.
  size_t thin_high = 0;
  for (size_t i = 0; i < plant.size(); ++i) {
    const Vec3f s = plant.log_scale(i).array().exp();
    thin_high += s.minCoeff() < 0.15f * s.maxCoeff() && plant.positions[3 * i + 2] > 0.25f;
  }
  EXPECT_GT(thin_high, plant.size() / 2);
  // Another seed gives another plant of similar size.
  const SplatScene other = make_demo_plant(2);
  EXPECT_NE(other.positions, plant.positions);
  EXPECT_NEAR(double(other.size()), double(plant.size()), 0.1 * double(plant.size()));
}

TEST(Rng, SameSeedSameSequenceUniformInRange) {
  Pcg32 a(42), b(42), c(43);
  const uint32_t first = a.next_u32();
  EXPECT_EQ(first, b.next_u32());
  EXPECT_NE(first, c.next_u32());
  double sum = 0;
  for (int i = 0; i < 10000; ++i) {
    const float u = a.uniform();
    ASSERT_GE(u, 0.f);
    ASSERT_LT(u, 1.f);
    sum += u;
  }
  EXPECT_NEAR(sum / 10000, 0.5, 0.01);
}

}  // namespace
}  // namespace cine

namespace cine {
namespace {

TEST(DemoScene, PlantGridHoldsEveryPlantSideBySide) {
  const SplatScene one = make_demo_plant(1), grid = make_demo_plant_grid(2);
  ASSERT_TRUE(grid.consistent());
  EXPECT_EQ(grid.size(), one.size() + make_demo_plant(2).size());
  // The first plant is shifted by (-0.64, -0.16, 0) and otherwise unchanged.
  EXPECT_FLOAT_EQ(grid.positions[0], one.positions[0] - 0.64f);
  EXPECT_FLOAT_EQ(grid.positions[2], one.positions[2]);
  EXPECT_EQ(grid.sh[5], one.sh[5]);
}

}  // namespace
}  // namespace cine
