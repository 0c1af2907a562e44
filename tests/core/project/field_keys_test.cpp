// The project file's keys for wind shear and the noise distribution (paper §4.3): read, written
// back, and a bad name rejected with its JSON path.
#include <gtest/gtest.h>

#include "cine/project/project.h"

namespace {

using cine::Vec3d;

TEST(ProjectFieldKeys, ShearAndNoiseDistributionRoundTrip) {
  const nlohmann::json j = {{"format", "cinesplat-project"}, {"version", 1}, {"scene", "a.ply"},
                            {"fields", {{{"type", "wind"}, {"shear", 0.25}, {"shear_height", -1.0}, {"up", {0, 1, 0}}},
                                        {{"type", "noise"}, {"distribution", "gaussian"}}}}};
  auto p = cine::project_from_json(j, "t.cine.json");
  ASSERT_TRUE(p) << p.message();
  ASSERT_EQ(p->model.fields.size(), 2u);
  EXPECT_EQ(p->model.fields[0].shear, 0.25);
  EXPECT_EQ(p->model.fields[0].shear_height, -1.0);
  EXPECT_EQ(p->model.fields[0].up, Vec3d(0, 1, 0));
  EXPECT_EQ(p->model.fields[1].distribution, cine::NoiseDistribution::gaussian);
  const nlohmann::json back = cine::project_to_json(*p);
  EXPECT_EQ(back["fields"][1]["distribution"], "gaussian");
  EXPECT_EQ(back["fields"][0]["shear"], 0.25);
  nlohmann::json bad = j;
  bad["fields"][1]["distribution"] = "poisson";
  auto q = cine::project_from_json(bad, "t.cine.json");
  ASSERT_FALSE(q);
  EXPECT_NE(q.message().find("/fields/1/distribution"), std::string::npos) << q.message();
}

}  // namespace
