// The project file's `export` section: size, frames and the export camera (mode, degrees, dolly,
// an optional view) round-trip through write_project / read_project, version-1 files without them
// read with the defaults, and bad values name their JSON path.
#include <gtest/gtest.h>

#include <fstream>

#include "cine/project/project.h"
#include "test_support.h"
#include "project_json.h"

namespace {

using cine::test::project_error_of;

using json = nlohmann::json;

json minimal() { return json::parse(R"({"format": "cinesplat-project", "version": 1, "scene": "plant.ply"})"); }

TEST(ExportProject, CameraAndSizeRoundTrip) {
  cine::Project p;
  p.scene = "plant.ply";
  p.export_settings.path = "out/plant.gif";
  p.export_settings.width = 450;
  p.export_settings.height = 300;
  p.export_settings.frames = 96;
  auto& c = p.export_settings.camera;
  c.mode = cine::ExportCameraSettings::Mode::orbit;
  c.orbit_degrees = 30;
  c.dolly = 0.35;
  c.has_view = true;
  c.eye = {1.5f, -2.f, 0.75f};
  c.target = {0.f, 0.f, 0.4f};
  c.up = {0.f, 0.f, 1.f};
  c.fov_y_deg = 33.f;
  const auto path = cine::test::scratch_dir("export_project") / "p.cine.json";
  ASSERT_TRUE(cine::write_project(path, p).ok());
  auto q = cine::read_project(path);
  ASSERT_TRUE(q.ok()) << q.message();
  EXPECT_EQ(q->export_settings.path, "out/plant.gif");
  EXPECT_EQ(q->export_settings.width, 450);
  EXPECT_EQ(q->export_settings.height, 300);
  EXPECT_EQ(q->export_settings.frames, 96);
  const auto& d = q->export_settings.camera;
  EXPECT_EQ(d.mode, cine::ExportCameraSettings::Mode::orbit);
  EXPECT_DOUBLE_EQ(d.orbit_degrees, 30);
  EXPECT_DOUBLE_EQ(d.dolly, 0.35);
  EXPECT_TRUE(d.has_view);
  EXPECT_EQ(d.eye, c.eye);
  EXPECT_EQ(d.target, c.target);
  EXPECT_FLOAT_EQ(d.fov_y_deg, 33.f);
  // Without a view the file has none, and reads back without one.
  p.export_settings.camera.has_view = false;
  ASSERT_TRUE(cine::write_project(path, p).ok());
  const json written = json::parse(std::ifstream(path));
  EXPECT_FALSE(written["export"]["camera"].contains("view"));
  EXPECT_EQ(written["export"]["camera"]["mode"], "orbit");
  EXPECT_FALSE(cine::read_project(path)->export_settings.camera.has_view);
}

TEST(ExportProject, VersionOneFilesWithoutTheKeysReadTheDefaults) {
  json j = minimal();
  j["export"] = {{"path", "plant.mp4"}, {"crf", 20}};
  auto p = cine::project_from_json(j, "plant.cine.json");
  ASSERT_TRUE(p.ok()) << p.message();
  EXPECT_EQ(p->export_settings.crf, 20);
  EXPECT_EQ(p->export_settings.width, 0);
  EXPECT_EQ(p->export_settings.frames, 0);
  EXPECT_EQ(p->export_settings.camera.mode, cine::ExportCameraSettings::Mode::project);
  EXPECT_FALSE(p->export_settings.camera.has_view);
}

TEST(ExportProject, BadValuesNameTheirPath) {
  json j = minimal();
  j["export"] = json::parse(R"({"camera": {"mode": "spin"}})");
  EXPECT_EQ(project_error_of(j), "plant.cine.json: /export/camera/mode: expected one of \"project\", \"view\", \"orbit\", "
                         "\"dolly\", found \"spin\"");
  j["export"] = json::parse(R"({"camera": {"mode": "dolly", "dolly": 1.5}})");
  EXPECT_EQ(project_error_of(j), "plant.cine.json: /export/camera/dolly: expected a number in (0, 0.9], found 1.5");
  j["export"] = json::parse(R"({"camera": {"mode": "view"}})");
  EXPECT_NE(project_error_of(j).find("/export/camera/mode: \"view\" needs a \"view\" object"), std::string::npos) << project_error_of(j);
  j["export"] = json::parse(R"({"camera": {"mode": "view", "view": {"eye": [1, 2, 3]}}})");
  EXPECT_NE(project_error_of(j).find("/export/camera/view/target: missing"), std::string::npos) << project_error_of(j);
  j["export"] = json::parse(R"({"camera": {"view": {"eye": [1, 2, 3], "target": [1, 2, 3]}}})");
  EXPECT_NE(project_error_of(j).find("/export/camera/view/eye: expected a point other than the target"), std::string::npos)
      << project_error_of(j);
  j["export"] = json::parse(R"({"camera": {"degrees": 0}})");
  EXPECT_NE(project_error_of(j).find("/export/camera/degrees: expected a number in (0, 3600]"), std::string::npos) << project_error_of(j);
  j["export"] = json::parse(R"({"frames": -1})");
  EXPECT_NE(project_error_of(j).find("/export/frames"), std::string::npos) << project_error_of(j);
  j["export"] = json::parse(R"({"camera": {"orbit": true}})");
  EXPECT_NE(project_error_of(j).find("/export/camera/orbit: unknown key"), std::string::npos) << project_error_of(j);
}

}  // namespace
