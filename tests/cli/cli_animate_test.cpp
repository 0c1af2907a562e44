// cinesplat-cli animate end to end (the built binary, real EGL, real physics, real encoder): the
// demo plant project exported as a PNG sequence holds exactly N frames, the sway is visible,
// and the GPU frames match the CPU reference frames of the same posed scene. The project is run
// in blend mode, which starts at rest: a 6-frame (0.6 s) periodic loop, the default, hardly moves
// (its gusts snap to one cycle in 0.6 s, 1.7 Hz, faster than the overdamped plant follows).
#include <gtest/gtest.h>

#include "cine/gpu/child_process.h"
#include "cine/image.h"
#include "cine/project/project.h"
#include "test_support.h"

namespace {
namespace fs = std::filesystem;

fs::path cli_binary() { return fs::path(CINE_TEST_TMP_DIR).parent_path() / "app" / "cinesplat-cli"; }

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
  if (cpu) args.push_back("--cpu");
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

}  // namespace
