#include <gtest/gtest.h>

#include <fstream>

#include "cine/project/project.h"
#include "test_support.h"
#include "project_json.h"

namespace {

using cine::test::project_error_of;

using json = nlohmann::json;

json minimal() {
  return json::parse(R"({"format": "cinesplat-project", "version": 1, "scene": "plant.ply",
    "fields": [{"type": "wind", "strength": 0.02, "direction": [1, 0, 0]}]})");
}

TEST(PhysicsProject, BadValuesNameTheJsonPathAndTheExpectation) {
  json j = minimal();
  j["fields"][0]["strength"] = "strong";
  EXPECT_EQ(project_error_of(j), "plant.cine.json: /fields/0/strength: expected a number >= 0, found \"strong\"");
  j = minimal();
  j["fields"][0]["strength"] = -1;
  EXPECT_EQ(project_error_of(j), "plant.cine.json: /fields/0/strength: expected a number >= 0, found -1");
  j = minimal();
  j["physics"] = {{"confidence", 1.5}};
  EXPECT_EQ(project_error_of(j), "plant.cine.json: /physics/confidence: expected a number in (0, 1), found 1.5");
  j = minimal();
  j["physics"] = {{"integrator", "rk4"}};
  EXPECT_EQ(project_error_of(j),
            "plant.cine.json: /physics/integrator: expected one of \"explicit_euler\", \"semi_implicit_euler\", "
            "\"implicit_euler\", found \"rk4\"");
  j = minimal();
  j["loop"] = {{"frames", 4.5}};
  EXPECT_EQ(project_error_of(j), "plant.cine.json: /loop/frames: expected an integer in [2, 100000], found 4.5");
  j = minimal();
  j["fields"][0]["direction"] = {1, "x", 0};
  EXPECT_EQ(project_error_of(j), "plant.cine.json: /fields/0/direction/1: expected a number, found \"x\"");
  j = minimal();
  j["fields"][0]["type"] = "tornado";
  EXPECT_NE(project_error_of(j).find("/fields/0/type: expected one of \"wind\""), std::string::npos) << project_error_of(j);
  j = minimal();
  j["physics"] = {{"dtt", 0.1}};
  EXPECT_NE(project_error_of(j).find("plant.cine.json: /physics/dtt: unknown key (expected one of: dt,"), std::string::npos) << project_error_of(j);
  j = minimal();
  j["version"] = 3;
  EXPECT_EQ(project_error_of(j), "plant.cine.json: /version: expected 1 to 2 (the versions this build reads), found 3");
  j = minimal();
  j.erase("scene");
  EXPECT_EQ(project_error_of(j), "plant.cine.json: /scene: missing (expected a string)");
  j = minimal();
  j["fields"] = json::parse(R"([{"type": "painted", "arrows": [{"position": [0,0,0], "force": [1,0,0]}, {"position": [1,0,0]}]}])");
  EXPECT_EQ(project_error_of(j), "plant.cine.json: /fields/0/arrows/1/force: missing (expected an array of 3 numbers)");
  j = minimal();
  j["anchors"] = json::parse(R"([{"shape": "box", "min": [0,0,0], "max": [1,-1,1]}])");
  EXPECT_NE(project_error_of(j).find("/anchors/0/max: expected max >= min"), std::string::npos) << project_error_of(j);
  j = minimal();
  j["posing"] = {{"mode", "smooth"}};
  EXPECT_EQ(project_error_of(j), "plant.cine.json: /posing/mode: expected one of \"rigid\", \"skinned\", \"affine\", \"relaxed\", \"secondary\", found \"smooth\"");
  j = minimal();
  j["posing"] = {{"mode", "skinned"}, {"sigma_voxels", 0}};
  EXPECT_NE(project_error_of(j).find("plant.cine.json: /posing/sigma_voxels: expected a number in (0, 100]"), std::string::npos) << project_error_of(j);
}

TEST(PhysicsProject, SyntaxErrorNamesTheByte) {
  const auto dir = cine::test::scratch_dir("physics_project_syntax");
  const auto path = dir / "broken.cine.json";
  std::ofstream(path) << R"({"format": "cinesplat-project", "version": 1,, "scene": "a.ply"})";
  auto p = cine::read_project(path);
  ASSERT_FALSE(p);
  EXPECT_NE(p.message().find("broken.cine.json: byte 45: invalid JSON"), std::string::npos) << p.message();
}

TEST(PhysicsProject, WriteThenReadRoundTrips) {
  cine::Project p;
  p.scene = "scenes/plant.ply";
  p.model.physics.C_k = 0.02;
  p.model.physics.stiffness = 0.7;
  p.model.physics.integrator = cine::Integrator::semi_implicit_euler;
  p.model.physics.mass.confidence = 0.99;
  p.model.clustering.voxel_size = 0.07;
  p.model.graph = {6, cine::GraphMode::global};
  cine::FieldSpec wind;
  wind.gust = 0.4;
  wind.region.global = false;
  wind.region.center = cine::Vec3d(0.1, 0.2, 0.3);
  wind.region.radius = 0.5;
  cine::FieldSpec painted;
  painted.type = cine::FieldType::painted;
  painted.fit = cine::PaintedFit::rbf;
  painted.arrows = {{cine::Vec3d(0, 0, 1), cine::Vec3d(0.1, 0, 0)}, {cine::Vec3d(0, 1, 1), cine::Vec3d(0, 0.1, 0)}};
  cine::FieldSpec spiral;
  spiral.type = cine::FieldType::spiral;
  spiral.radial = -0.3;
  cine::FieldSpec noise;
  noise.type = cine::FieldType::noise;
  noise.temporally_coherent = false;
  noise.seed = 1234567890123ull;
  cine::FieldSpec osc;
  osc.type = cine::FieldType::oscillatory;
  osc.phase = 0.25;
  p.model.fields = {wind, painted, spiral, noise, osc};
  cine::AnchorRegion box, ball;
  box.max = cine::Vec3d(1, 1, 0.2);
  ball.shape = cine::AnchorRegion::Shape::sphere;
  ball.radius = 0.3;
  p.model.anchors = {box, ball};
  p.model.pinned_clusters = {3, 5};
  p.loop = {36, 30.0, cine::LoopMode::pingpong};
  p.posing.mode = cine::PosingMode::skinned;
  p.posing.skinning.sigma_voxels = 0.4;
  p.camera.automatic = false;
  p.render.width = 640;
  p.export_settings.path = "out/loop.gif";
  const auto dir = cine::test::scratch_dir("physics_project_roundtrip");
  ASSERT_TRUE(cine::write_project(dir / "p.cine.json", p));
  auto back = cine::read_project(dir / "p.cine.json");
  ASSERT_TRUE(back) << back.message();
  EXPECT_EQ(cine::project_to_json(*back), cine::project_to_json(p));
  EXPECT_EQ(back->model.fields[3].seed, 1234567890123ull);
  EXPECT_EQ(back->posing.mode, cine::PosingMode::skinned);
  EXPECT_EQ(back->posing.skinning.sigma_voxels, 0.4);
  EXPECT_EQ(back->model.fields[1].arrows.size(), 2u);
  EXPECT_EQ(cine::project_relative(dir / "p.cine.json", back->scene), dir / "scenes/plant.ply");
}

TEST(PhysicsProject, AFileWithoutTheCoefficientReadingKeepsAbsolute) {
  // Files written before physics.coefficients existed were simulated with k per Gaussian: they
  // read `absolute`, with or without a physics section, and say so when written back; a new
  // project (and a file naming the key) gets what it names, per_mass by default.
  auto old = cine::project_from_json(minimal(), "old.cine.json");
  ASSERT_TRUE(old) << old.message();
  EXPECT_EQ(old->model.physics.coefficients, cine::CoefficientReading::absolute);
  json j = minimal();
  j["physics"] = {{"C_k", 0.02}};
  auto old2 = cine::project_from_json(j, "old.cine.json");
  ASSERT_TRUE(old2) << old2.message();
  EXPECT_EQ(old2->model.physics.coefficients, cine::CoefficientReading::absolute);
  EXPECT_EQ(cine::project_to_json(*old2)["physics"]["coefficients"], "absolute");
  j["physics"]["coefficients"] = "per_mass";
  auto named = cine::project_from_json(j, "new.cine.json");
  ASSERT_TRUE(named) << named.message();
  EXPECT_EQ(named->model.physics.coefficients, cine::CoefficientReading::per_mass);
  const cine::Project fresh;
  EXPECT_EQ(fresh.model.physics.coefficients, cine::CoefficientReading::per_mass);
  EXPECT_EQ(cine::project_to_json(fresh)["physics"]["coefficients"], "per_mass");
  // Written and read back, a new project stays per_mass (the key is in the file).
  auto back = cine::project_from_json(cine::project_to_json(fresh), "fresh.cine.json");
  ASSERT_TRUE(back) << back.message();
  EXPECT_EQ(back->model.physics.coefficients, cine::CoefficientReading::per_mass);
}

TEST(PhysicsProject, DefaultPlantProjectIsValid) {
  const auto path = cine::test::source_path("assets/plant.cine.json");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "assets/plant.cine.json is absent";
  auto p = cine::read_project(path);
  ASSERT_TRUE(p) << p.message();
  EXPECT_FALSE(p->model.fields.empty());
  EXPECT_FALSE(p->model.anchors.empty());
}

}  // namespace

namespace {

TEST(PhysicsProject, VoxelSizeAutoAndAdaptiveRoundTrip) {
  json j = minimal();
  j["clustering"] = {{"voxel_size", "auto"}, {"auto_tolerance", 0.05}, {"adaptive", true}};
  auto p = cine::project_from_json(j, "plant.cine.json");
  ASSERT_TRUE(p) << p.message();
  EXPECT_LT(p->model.clustering.voxel_size, 0);  // "auto"
  EXPECT_EQ(p->model.clustering.auto_tolerance, 0.05);
  EXPECT_TRUE(p->model.clustering.adaptive);
  const json back = cine::project_to_json(*p);
  EXPECT_EQ(back["clustering"]["voxel_size"], "auto");
  EXPECT_EQ(back["clustering"]["auto_tolerance"], 0.05);
  EXPECT_EQ(back["clustering"]["adaptive"], true);
  j["clustering"] = {{"voxel_size", "fine"}};
  EXPECT_EQ(project_error_of(j), "plant.cine.json: /clustering/voxel_size: expected a number >= 0 or \"auto\", found \"fine\"");
  j["clustering"] = {{"voxel_size", "auto"}, {"auto_tolerance", 0}};
  EXPECT_EQ(project_error_of(j), "plant.cine.json: /clustering/auto_tolerance: expected a number in [0.001, 1], found 0");
  // A number stays a number.
  j["clustering"] = {{"voxel_size", 0.05}};
  auto q = cine::project_from_json(j, "plant.cine.json");
  ASSERT_TRUE(q);
  EXPECT_EQ(cine::project_to_json(*q)["clustering"]["voxel_size"], 0.05);
}

}  // namespace
