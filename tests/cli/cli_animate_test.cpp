// cinesplat-cli animate end to end (the built binary, real EGL, real physics, real encoder): the
// demo plant project exported as a PNG sequence holds exactly N frames, the sway is visible, the
// GPU frames match the CPU reference frames of the same posed scene, and an orbit export's frames
// are byte for byte those of the export engine (cine/gpu/export_loop.h) the editor uses. The
// project is run in blend mode, which starts at rest: a 6-frame (0.6 s) periodic loop, the
// default, hardly moves (its gusts snap to one cycle in 0.6 s, 1.7 Hz, faster than the
// overdamped plant follows).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "cine/gpu/child_process.h"
#include "cine/gpu/export_loop.h"
#include "cine/image.h"
#include "cine/project/project.h"
#include "test_support.h"

namespace {
namespace fs = std::filesystem;

using cine::test::cli_binary;

// The demo project with the eq. 16 blend loop, written beside the scratch folder.
fs::path blend_project(const std::string& name) {
  const fs::path shipped = cine::test::source_path("assets/plant.cine.json");
  auto p = cine::read_project(shipped);
  EXPECT_TRUE(p.ok()) << p.message();
  if (!p.ok()) return shipped;
  p->scene = fs::absolute(cine::project_relative(shipped, p->scene)).string();
  p->loop.mode = cine::LoopMode::blend;
  const fs::path path = cine::test::scratch_dir(name) / "plant_blend.cine.json";
  EXPECT_TRUE(cine::write_project(path, *p).ok());
  return path;
}

fs::path animate(const std::string& name, bool cpu) {
  const fs::path out = cine::test::scratch_dir(name) / "frames";
  std::vector<std::string> args = {cli_binary().string(), "-q", "animate", blend_project(name).string(),
                                   "--size", "96x96", "--frames", "6", "--out", out.string()};
  // Explicit: on a software GL driver `auto` would pick the CPU for both.
  args.insert(args.end(), {"--renderer", cpu ? "cpu" : "gpu"});
  auto run = cine::gpu::run_and_capture(args);
  EXPECT_TRUE(run.ok()) << run.message();
  return out;
}

cine::Image frame(const fs::path& dir, int i) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05d.png", i);
  auto img = cine::read_image(dir / name);
  EXPECT_TRUE(img.ok()) << img.message();
  return img.ok() ? *img : cine::Image(96, 96, 3);
}

TEST(CliAnimate, GpuLoopMatchesCpuReferenceFrameByFrame) {
  if (!fs::exists(cli_binary())) GTEST_SKIP() << cli_binary() << " is not built";
  const fs::path gpu = animate("cli_animate_gpu", false), cpu = animate("cli_animate_cpu", true);
  int count = 0;
  for (const auto& e : fs::directory_iterator(gpu)) count += e.path().extension() == ".png";
  EXPECT_EQ(count, 6);
  for (int i = 0; i < 6; ++i) EXPECT_GE(cine::psnr(frame(gpu, i), frame(cpu, i)), 40.0) << "frame " << i;
  // The wind moves the plant: mid-loop differs visibly from the rest pose at frame 0.
  EXPECT_LT(cine::psnr(frame(cpu, 0), frame(cpu, 3)), 45.0);
}

// The engine's frames (CPU reference) for a project and a request adjusted by `adjust`, compared
// byte for byte with the PNGs in `dir`.
template <class Adjust>
void expect_engine_frames(const fs::path& project, int frames, const fs::path& dir, Adjust adjust) {
  auto c = cine::run_project(project, 4);
  ASSERT_TRUE(c.ok()) << c.message();
  cine::gpu::ExportRequest r = cine::gpu::export_request(*c);
  adjust(r);
  ASSERT_EQ(r.frames, frames);
  auto renderer = cine::gpu::FrameRenderer::create_cpu();
  cine::SplatScene posed = c->playback;
  ASSERT_TRUE(renderer->set_scene(posed).ok());
  const cine::ExportCameraPath path = cine::export_camera_path(r.camera, c->project.camera, c->scene);
  for (int f = 0; f < frames; ++f) {
    auto engine = cine::gpu::render_export_frame(*c, r, path, *renderer, f, posed);
    ASSERT_TRUE(engine.ok()) << engine.message();
    EXPECT_EQ(cine::to_rgb8(frame(dir, f)), cine::to_rgb8(engine->color)) << "frame " << f;
  }
  EXPECT_NE(cine::to_rgb8(frame(dir, 1)), cine::to_rgb8(frame(dir, 0)));
}

TEST(CliAnimate, OrbitExportEqualsTheEnginesFramesByteForByte) {
  if (!fs::exists(cli_binary())) GTEST_SKIP() << cli_binary() << " is not built";
  const fs::path project = cine::test::source_path("assets/plant.cine.json");
  const fs::path out = cine::test::scratch_dir("cli_animate_orbit") / "frames";
  auto run = cine::gpu::run_and_capture({cli_binary().string(), "-q", "animate", project.string(), "--size", "64x48",
                                         "--frames", "4", "--video-frames", "6", "--camera", "orbit",
                                         "--orbit-degrees", "60", "--renderer", "cpu", "--out", out.string()});
  ASSERT_TRUE(run.ok()) << run.message();
  expect_engine_frames(project, 6, out, [](cine::gpu::ExportRequest& r) {
    r.width = 64;
    r.height = 48;
    r.frames = 6;
    r.camera.mode = cine::ExportCameraSettings::Mode::orbit;
    r.camera.orbit_degrees = 60;
  });
}

TEST(CliAnimate, RepeatsTheExportSavedInTheProject) {
  // What the editor saves after an export (size, length, a dolly from a given view), animated by
  // the CLI with no options: the engine's frames for the saved project.
  if (!fs::exists(cli_binary())) GTEST_SKIP() << cli_binary() << " is not built";
  auto p = cine::read_project(cine::test::source_path("assets/plant.cine.json"));
  ASSERT_TRUE(p.ok()) << p.message();
  const fs::path dir = cine::test::scratch_dir("cli_animate_saved");
  p->scene = cine::test::source_path("assets/plant.ply").string();
  p->loop.frames = 4;
  p->export_settings.path = "frames";
  p->export_settings.width = 48;
  p->export_settings.height = 40;
  p->export_settings.frames = 5;
  auto& cam = p->export_settings.camera;
  cam.mode = cine::ExportCameraSettings::Mode::dolly;
  cam.dolly = 0.3;
  cam.has_view = true;
  cam.eye = {0.9f, -0.9f, 0.7f};
  cam.target = {0.f, 0.f, 0.4f};
  cam.fov_y_deg = 35.f;
  const fs::path project = dir / "saved.cine.json";
  ASSERT_TRUE(cine::write_project(project, *p).ok());
  auto run = cine::gpu::run_and_capture({cli_binary().string(), "-q", "animate", project.string(), "--renderer", "cpu"});
  ASSERT_TRUE(run.ok()) << run.message();
  expect_engine_frames(project, 5, dir / "frames", [](cine::gpu::ExportRequest&) {});
}

}  // namespace

namespace {

// The saturation-weighted mean direction of a flow colour wheel image (hue = direction).
Eigen::Vector2d mean_flow_direction(const cine::Image& im) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const float r = im.at(x, y, 0), g = im.at(x, y, 1), b = im.at(x, y, 2);
      const float hi = std::max({r, g, b}), lo = std::min({r, g, b}), c = hi - lo;
      if (c < 0.05f) continue;
      float h = hi == r ? std::fmod((g - b) / c + 6.f, 6.f) : hi == g ? (b - r) / c + 2.f : (r - g) / c + 4.f;
      const double angle = double(h) / 6.0 * 2.0 * M_PI;
      sum += double(c) * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    }
  return sum;
}

TEST(CliAnimate, FlowFramesWriteThePerFrameMotionOneImageAFrame) {
  // The blend loop starts and ends at rest and swings out and back: its per-frame flow points one
  // way in the first half and the other way in the second, and moves more mid-swing than at rest.
  if (!fs::exists(cli_binary())) GTEST_SKIP() << cli_binary() << " is not built";
  const fs::path out = cine::test::scratch_dir("cli_animate_flow") / "flow";
  auto run = cine::gpu::run_and_capture({cli_binary().string(), "-q", "animate", blend_project("cli_animate_flow").string(),
                                         "--size", "64x64", "--frames", "8", "--flow-frames", out.string()});
  ASSERT_TRUE(run.ok()) << run.message();
  int count = 0;
  for (const auto& e : fs::directory_iterator(out)) count += e.path().extension() == ".png";
  ASSERT_EQ(count, 8);
  std::vector<Eigen::Vector2d> dir;
  for (int f = 0; f < 8; ++f) dir.push_back(mean_flow_direction(frame(out, f)));
  EXPECT_GT(dir[2].norm(), 0.0);
  EXPECT_LT(dir[2].dot(dir[6]), 0.0) << "out (frame 2) and back (frame 6)";
  EXPECT_GT(dir[2].dot(dir[1]), 0.0) << "frames 1 and 2 both swing out";
  // A wrong path is refused with its name.
  auto bad = cine::gpu::run_and_capture({cli_binary().string(), "-q", "animate", blend_project("cli_animate_flow").string(),
                                         "--frames", "4", "--flow-frames", (out.parent_path() / "x.avi").string()});
  EXPECT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("x.avi"), std::string::npos) << bad.message();
}

}  // namespace
