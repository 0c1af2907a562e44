// Nothing is lost when the process dies mid-write (tests/support/kill_during_writes.h): PLY, .splat,
// the project file, the trajectory file and the generic atomic write that checkpoints and PNGs use,
// each SIGKILLed at 20+ random moments, is afterwards exactly the old or the new file.
#include <gtest/gtest.h>

#include "cine/atomic_file.h"
#include "cine/io/dot_splat.h"
#include "cine/io/ply.h"
#include "cine/project/project.h"
#include "cine/project/trajectory_file.h"
#include "io/ply_fixture.h"
#include "kill_during_writes.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;
using cine::test::kill_during_writes;

TEST(KillDuringWrite, PlyWriteLeavesTheOldOrTheNewFile) {
  const cine::SplatScene scenes[2] = {cine::test::random_scene(40000, 1, 1), cine::test::random_scene(40000, 1, 2)};
  kill_during_writes("ply", "scene.ply", [&](const fs::path& p, int v) { return cine::write_splat_ply(p, scenes[v]); });
}

TEST(KillDuringWrite, DotSplatWriteLeavesTheOldOrTheNewFile) {
  const cine::SplatScene scenes[2] = {cine::test::random_scene(200000, 0, 3), cine::test::random_scene(200000, 0, 4)};
  kill_during_writes("splat", "scene.splat", [&](const fs::path& p, int v) { return cine::write_dot_splat(p, scenes[v]); });
}

TEST(KillDuringWrite, ProjectSaveLeavesTheOldOrTheNewFile) {
  auto base = cine::read_project(cine::test::source_path("assets/plant.cine.json"));
  ASSERT_TRUE(base) << base.message();
  cine::Project projects[2] = {*base, *base};
  projects[1].loop.frames = 96;
  projects[1].scene = std::string(200000, 'x') + ".ply";  // long enough that a write takes a while
  // write_project makes its text with the temporary already open and writes it in chunks, so most
  // kills find a temporary: at least 10 must (under ASan none did while the text was made first).
  kill_during_writes("project", "plant.cine.json", [&](const fs::path& p, int v) { return cine::write_project(p, projects[v]); },
                     {.min_mid_write = 10});
}

TEST(KillDuringWrite, TrajectoryWriteLeavesTheOldOrTheNewFile) {
  const cine::TrajectoryHeader header{.gaussians = 50000, .frames = 4, .fps = 24.f, .dt = 0.1f};
  kill_during_writes("trajectory", "loop.traj", [&](const fs::path& p, int v) {
    return cine::write_trajectory(p, header, [&](uint32_t frame, std::vector<float>& pos, std::vector<float>& rot) {
      for (size_t i = 0; i < pos.size(); ++i) pos[i] = float(i % 97) * 0.01f + float(frame) + float(v);
      for (size_t i = 0; i < rot.size(); ++i) rot[i] = i % 4 == 0 ? 1.f : 0.f;
    });
  });
}

TEST(KillDuringWrite, GenericAtomicWriteLeavesTheOldOrTheNewFile) {
  // The path every other writer (checkpoints, evaluation JSON, PNG frames) goes through.
  const std::string contents[2] = {std::string(4 << 20, 'a'), std::string(3 << 20, 'b')};
  kill_during_writes("atomic", "checkpoint.bin", [&](const fs::path& p, int v) { return cine::write_file_atomic(p, contents[v]); });
}

}  // namespace
