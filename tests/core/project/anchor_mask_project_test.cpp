// Project format version 2: the anchor mask (the freeze brush's Gaussians) round-trips through
// write_project / read_project in its compact form, version-1 files are still read (and may not
// carry a mask), a mask out of range or out of order is refused with its JSON path, and a saved
// mask holds its Gaussians still in the loop that run_project (what `animate` runs) makes.
#include <gtest/gtest.h>

#include <fstream>

#include "cine/io/ply.h"
#include "cine/project/cinemagraph.h"
#include "cine/project/project.h"
#include "core/physics/physics_scenes.h"
#include "test_support.h"
#include "project_json.h"

namespace {

using cine::test::project_error_of;

using json = nlohmann::json;

json version(int v) {
  return {{"format", "cinesplat-project"}, {"version", v}, {"scene", "plant.ply"}};
}

TEST(AnchorMaskProject, RoundTripsCompactly) {
  cine::Project p;
  p.scene = "plant.ply";
  p.model.anchor_mask = {100, {{0, 10}, {20, 21}, {50, 100}}};
  const auto path = cine::test::scratch_dir("anchor_mask_project") / "p.cine.json";
  ASSERT_TRUE(cine::write_project(path, p));
  const json written = json::parse(std::ifstream(path));
  EXPECT_EQ(written["version"], 2);
  EXPECT_EQ(written["anchor_mask"], json::parse(R"({"gaussians": 100, "ranges": [[0, 10], 20, [50, 100]]})"));
  auto q = cine::read_project(path);
  ASSERT_TRUE(q) << q.message();
  EXPECT_EQ(q->model.anchor_mask, p.model.anchor_mask);
  // No mask: no key (a project without brush strokes looks as before, bar its version).
  p.model.anchor_mask = {};
  EXPECT_FALSE(cine::project_to_json(p).contains("anchor_mask"));
  // Touching ranges in a hand-written file are joined into one run.
  json j = version(2);
  j["anchor_mask"] = json::parse(R"({"gaussians": 30, "ranges": [[0, 4], 4, [5, 9], 20]})");
  auto r = cine::project_from_json(j, "t");
  ASSERT_TRUE(r) << r.message();
  EXPECT_EQ(r->model.anchor_mask.ranges, (std::vector<cine::IndexRange>{{0, 9}, {20, 21}}));
}

// The file's text is the same JSON, with arrays of numbers on lines of at most 100 columns: a
// scattered mask costs a few bytes per run, not a line per number.
TEST(AnchorMaskProject, TheFileTextIsCompactAndTheSameJson) {
  cine::Project p;
  p.scene = "plant.ply";
  cine::FieldSpec painted;
  painted.type = cine::FieldType::painted;
  painted.arrows = {{{0, 0, 1}, {0.5, 0, 0}}, {{1, 0, 1}, {0, 0.5, 0}}};
  p.model.fields = {painted};
  std::vector<uint32_t> scattered;
  for (uint32_t i = 0; i < 3000; ++i)
    if (i % 7 == 0 || i % 11 == 0) scattered.push_back(i);
  p.model.anchor_mask = cine::with_indices({}, 5000, scattered, false);
  const std::string text = cine::project_text(p);
  EXPECT_EQ(json::parse(text), cine::project_to_json(p));
  size_t longest = 0, start = 0;
  for (size_t nl; (nl = text.find('\n', start)) != std::string::npos; start = nl + 1) longest = std::max(longest, nl - start);
  EXPECT_LE(longest, 100u);
  const size_t runs = p.model.anchor_mask.ranges.size();
  const size_t mask_bytes = text.size() - cine::project_text(cine::Project{p.version, p.scene, [&] {
                                                                 auto m = p.model;
                                                                 m.anchor_mask = {};
                                                                 return m;
                                                               }()}).size();
  EXPECT_LT(double(mask_bytes) / double(runs), 9.0) << mask_bytes << " bytes for " << runs << " runs";
  EXPECT_NE(text.find("\"eye\": [3.0, 3.0, 2.0]"), std::string::npos) << text.substr(0, 400);
}

TEST(AnchorMaskProject, VersionOneIsStillRead) {
  auto p = cine::project_from_json(version(1), "plant.cine.json");
  ASSERT_TRUE(p) << p.message();
  EXPECT_TRUE(p->model.anchor_mask.empty());
  EXPECT_EQ(cine::project_to_json(*p)["version"], 2);  // saved as the current version
  // The demo project is a version-1 file.
  auto demo = cine::read_project(cine::test::source_path("assets/plant.cine.json"));
  ASSERT_TRUE(demo) << demo.message();
  json j = version(1);
  j["anchor_mask"] = json::parse(R"({"gaussians": 10, "ranges": []})");
  EXPECT_EQ(project_error_of(j), "plant.cine.json: /anchor_mask: expected no anchor_mask in a version 1 file (new in version 2), found 1");
  EXPECT_EQ(project_error_of(version(3)), "plant.cine.json: /version: expected 1 to 2 (the versions this build reads), found 3");
}

TEST(AnchorMaskProject, BadMasksNameTheirJsonPath) {
  auto with_mask = [](const char* mask) {
    json j = version(2);
    j["anchor_mask"] = json::parse(mask);
    return project_error_of(j);
  };
  EXPECT_EQ(with_mask(R"({"gaussians": 100, "ranges": [[90, 101]]})"),
            "plant.cine.json: /anchor_mask/ranges/0/1: expected an end <= 100 (anchor_mask/gaussians), found 101");
  EXPECT_EQ(with_mask(R"({"gaussians": 100, "ranges": [3, 100]})"),
            "plant.cine.json: /anchor_mask/ranges/1: expected an index < 100 (anchor_mask/gaussians), found 100");
  EXPECT_EQ(with_mask(R"({"gaussians": 100, "ranges": [[10, 20], [15, 30]]})"),
            "plant.cine.json: /anchor_mask/ranges/1/0: expected an index >= 20 (ranges sorted and disjoint), found 15");
  EXPECT_EQ(with_mask(R"({"gaussians": 100, "ranges": [[10, 10]]})"),
            "plant.cine.json: /anchor_mask/ranges/0/1: expected end > begin 10, found 10");
  EXPECT_EQ(with_mask(R"({"gaussians": 100, "ranges": [-1]})"),
            "plant.cine.json: /anchor_mask/ranges/0: expected an index >= 0 (ranges sorted and disjoint), found -1");
  EXPECT_EQ(with_mask(R"({"gaussians": 100, "ranges": ["a"]})"),
            "plant.cine.json: /anchor_mask/ranges/0: expected an index or a [begin, end) pair of integers, found \"a\"");
  EXPECT_EQ(with_mask(R"({"ranges": []})"),
            "plant.cine.json: /anchor_mask/gaussians: missing (expected an integer in [1, 2147483647])");
  EXPECT_EQ(with_mask(R"({"gaussians": 100})"),
            "plant.cine.json: /anchor_mask/ranges: expected an array of [begin, end) index pairs and single indices, found null");
  EXPECT_EQ(with_mask(R"({"gaussians": 100, "ranges": [], "extra": 1})"),
            "plant.cine.json: /anchor_mask/extra: unknown key (expected one of: gaussians, ranges)");
}

// The loop run_project makes from a saved version-2 project (what `cinesplat-cli animate`
// renders) holds the masked Gaussians at rest in every frame, while the wind moves the others.
TEST(AnchorMaskProject, TheLoopOfASavedMaskHoldsItsGaussiansStill) {
  const auto dir = cine::test::scratch_dir("anchor_mask_loop");
  const auto scene = cine::test::blob_scene(600, 7, {-0.5f, -0.5f, 0.f}, {0.5f, 0.5f, 1.f});
  ASSERT_TRUE(cine::write_splat_ply(dir / "scene.ply", scene));
  cine::Project p;
  p.scene = "scene.ply";
  p.model.clustering.voxel_size = 0.25;
  cine::FieldSpec wind;
  wind.strength = 0.05;
  p.model.fields = {wind};
  p.loop.frames = 8;
  std::vector<uint32_t> frozen;
  for (uint32_t i = 0; i < 600; ++i)
    if (scene.positions[3 * i] < 0.f) frozen.push_back(i);  // the half at x < 0
  p.model.anchor_mask = cine::with_indices({}, 600, frozen, false);
  ASSERT_TRUE(cine::write_project(dir / "p.cine.json", p));
  auto c = cine::run_project(dir / "p.cine.json");
  ASSERT_TRUE(c) << c.message();
  cine::SplatScene posed = c->playback;
  double still = 0, moving = 0;
  for (int f = 0; f < c->loop.frames; ++f) {
    cine::pose_frame(*c, f, posed);
    for (size_t j = 0; j < posed.size(); ++j) {
      const uint32_t i = c->order.source[j];  // playback order -> file order
      const double d = (posed.position(j) - scene.position(i)).norm();
      (scene.positions[3 * i] < 0.f ? still : moving) = std::max(scene.positions[3 * i] < 0.f ? still : moving, d);
    }
  }
  EXPECT_EQ(still, 0.0);
  EXPECT_GT(moving, 1e-4);
}

}  // namespace
