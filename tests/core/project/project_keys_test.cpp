#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "cine/project/project_keys.h"
#include "test_support.h"

namespace {

using json = nlohmann::json;

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(ProjectKeys, DocsMatchTheTables) {
  const std::string doc = read_text(cine::test::source_path("docs/project.md"));
  const size_t begin = doc.find(cine::kProjectKeysBegin), end = doc.find(cine::kProjectKeysEnd);
  ASSERT_NE(begin, std::string::npos) << "docs/project.md lacks the project-keys markers";
  ASSERT_NE(end, std::string::npos);
  const size_t body = begin + std::string(cine::kProjectKeysBegin).size();
  std::string expected = "\n";
  expected.append(cine::project_keys_markdown()).append("\n");
  EXPECT_EQ(doc.substr(body, end - body), expected)
      << "docs/project.md is out of date: run `cinesplat-cli project-keys --write docs/project.md`";
}

// The file reader and the API check take their ranges from one row: a value the file rejects the
// API rejects too, with the same expectation.
TEST(ProjectKeys, FileAndApiAgreeOnEveryRange) {
  auto from_file = [](const char* section, const char* key, const json& value) {
    json j = {{"format", "cinesplat-project"}, {"version", 1}, {"scene", "a.ply"}};
    j[section][key] = value;
    auto p = cine::project_from_json(j, "t.cine.json");
    return p ? std::string() : p.message();
  };
  // dt above the cap: the JSON reader always rejected it; the API now does too.
  EXPECT_EQ(from_file("physics", "dt", 11), "t.cine.json: /physics/dt: expected a number in (0, 10], found 11");
  cine::PhysicsParams ph;
  ph.dt = 11;
  EXPECT_EQ(cine::check_physics_params(ph).message(), "physics dt: expected a number in (0, 10], found 11.000000");
  ph = {};
  ph.stiffness = -1;  // "not set": eq. 24 decides
  EXPECT_TRUE(cine::check_physics_params(ph));
  ph.stiffness = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(cine::check_physics_params(ph));
  cine::LoopParams loop;
  loop.frames = 100001;
  EXPECT_EQ(cine::check_loop_params(loop).message(), "loop frames: expected an integer in [2, 100000], found 100001");
  EXPECT_EQ(from_file("loop", "frames", 100001), "t.cine.json: /loop/frames: expected an integer in [2, 100000], found 100001");
  cine::GraphParams graph;
  graph.k = 65;
  EXPECT_EQ(cine::check_graph_params(graph).message(), "graph k: expected an integer in [0, 64], found 65");
  cine::ClusterParams cl;
  cl.connect_cell = 0.05;
  EXPECT_EQ(cine::check_cluster_params(cl).message(), "clustering connect_cell: expected a number in (0.05, 4], found 0.050000");
  // Every default passes its own table's check.
  EXPECT_TRUE(cine::check_physics_params({}));
  EXPECT_TRUE(cine::check_params(cine::camera_keys(), cine::CameraSettings{}, ""));
  EXPECT_TRUE(cine::check_params(cine::render_keys(), cine::RenderSettings{}, ""));
  EXPECT_TRUE(cine::check_params(cine::field_keys(), cine::FieldSpec{}, ""));
}

// The writer writes exactly the keys the reader accepts, section by section.
TEST(ProjectKeys, WriterWritesEveryKeyOfEveryTable) {
  const json j = cine::project_to_json(cine::Project{});
  auto keys_of = [](const auto& table) {
    std::vector<std::string> k;
    for (const auto& row : table) k.push_back(row.info.key);
    std::sort(k.begin(), k.end());
    return k;
  };
  auto written = [&](const char* section) {
    std::vector<std::string> k;
    for (auto it = j.at(section).begin(); it != j.at(section).end(); ++it) k.push_back(it.key());
    return k;  // nlohmann::json objects iterate in key order
  };
  EXPECT_EQ(written("physics"), keys_of(cine::physics_keys()));
  EXPECT_EQ(written("clustering"), keys_of(cine::clustering_keys()));
  EXPECT_EQ(written("graph"), keys_of(cine::graph_keys()));
  EXPECT_EQ(written("loop"), keys_of(cine::loop_keys()));
  EXPECT_EQ(written("posing"), keys_of(cine::posing_keys()));
  EXPECT_EQ(written("camera"), keys_of(cine::camera_keys()));
  EXPECT_EQ(written("render"), keys_of(cine::render_keys()));
  EXPECT_EQ(written("export"), keys_of(cine::export_keys()));
}

}  // namespace
