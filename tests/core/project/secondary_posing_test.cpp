// posing.mode "secondary" as a project option (docs/project.md): the file reads and writes it and
// refuses bad sweeps by JSON path, and the shared pipeline (cine/project/cinemagraph.h, what the
// CLI, the editor's preview and both exports play) simulates the per-Gaussian offsets after the
// loop and adds them in pose_frame: the same bits on every run and at 1 and 2 threads, not rigid's.
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>

#include "cine/io/ply.h"
#include "cine/parallel.h"
#include "cine/project/cinemagraph.h"
#include "core/physics/physics_scenes.h"
#include "test_support.h"
#include "project_json.h"

namespace {

using cine::test::project_error_of;

namespace fs = std::filesystem;

// A 600-Gaussian blob in a gusty wind, periodic 12-frame loop, with the given posing.
fs::path write_project(const fs::path& dir, cine::PosingMode mode, int sweeps = 8) {
  const auto scene = cine::test::blob_scene(600, 7, {-0.5f, -0.5f, 0.f}, {0.5f, 0.5f, 1.f});
  EXPECT_TRUE(cine::write_splat_ply(dir / "scene.ply", scene));
  cine::Project p;
  p.scene = "scene.ply";
  p.model.clustering.voxel_size = 0.25;
  cine::FieldSpec wind;
  wind.strength = 0.05;
  wind.gust = 0.8;
  wind.gust_frequency = 0.5;
  wind.gust_wavelength = 0.4;
  p.model.fields = {wind};
  p.loop.frames = 12;
  p.posing.mode = mode;
  p.posing.secondary.sweeps = sweeps;
  EXPECT_TRUE(cine::write_project(dir / "p.cine.json", p));
  return dir / "p.cine.json";
}

// Every frame's posed positions and rotations, in playback order.
std::vector<std::vector<float>> posed_frames(const cine::Cinemagraph& c) {
  std::vector<std::vector<float>> out;
  cine::SplatScene posed = c.playback;
  for (int f = 0; f < c.loop.frames; ++f) {
    cine::pose_frame(c, f, posed);
    out.push_back(posed.positions);
    out.back().insert(out.back().end(), posed.rotations.begin(), posed.rotations.end());
  }
  return out;
}

cine::Cinemagraph played(const fs::path& path) {
  auto c = cine::run_project(path);
  EXPECT_TRUE(c) << c.message();
  return c ? std::move(*c) : cine::Cinemagraph{};
}

TEST(SecondaryPosing, ProjectFormatReadsWritesAndRefusesBadSweeps) {
  cine::Project p;
  p.scene = "plant.ply";
  EXPECT_EQ(p.posing.secondary.sweeps, 8) << "the project's default: the sweeps that meet the local goal on every lab scene (docs/lab.md)";
  EXPECT_EQ(cine::project_to_json(p)["posing"]["sweeps"], 8);
  p.posing.mode = cine::PosingMode::secondary;
  p.posing.secondary.sweeps = 3;
  auto back = cine::project_from_json(cine::project_to_json(p), "p.cine.json");
  ASSERT_TRUE(back) << back.message();
  EXPECT_EQ(back->posing.mode, cine::PosingMode::secondary);
  EXPECT_EQ(back->posing.secondary.sweeps, 3);
  EXPECT_FALSE(back->posing.blended()) << "secondary poses rigidly plus its offsets: no skinning weights";
  EXPECT_EQ(cine::project_to_json(p)["posing"]["mode"], "secondary");

  for (const nlohmann::json& bad : {nlohmann::json(0), nlohmann::json(101), nlohmann::json(2.5), nlohmann::json("eight")}) {
    nlohmann::json j = cine::project_to_json(p);
    j["posing"]["sweeps"] = bad;
    const std::string e = project_error_of(j, "p.cine.json");
    EXPECT_EQ(e.rfind("p.cine.json: /posing/sweeps: expected", 0), 0u) << bad << ": " << e;
    EXPECT_NE(e.find("[1, 100]"), std::string::npos) << bad << ": " << e;
  }
  nlohmann::json j = cine::project_to_json(p);
  j["posing"]["mode"] = "secondry";
  EXPECT_NE(project_error_of(j, "p.cine.json").find("/posing/mode: expected one of \"rigid\", \"skinned\", \"affine\", \"relaxed\", \"secondary\""),
            std::string::npos)
      << project_error_of(j, "p.cine.json");
}

TEST(SecondaryPosing, PlaysTheSameBitsEveryRunAndThreadCountAndDiffersFromRigid) {
  const auto dir = cine::test::scratch_dir("secondary_posing_plays");
  const auto path = write_project(dir, cine::PosingMode::secondary);
  const int before = cine::thread_count();
  cine::set_thread_count(1);
  const cine::Cinemagraph one = played(path);
  cine::set_thread_count(2);
  const cine::Cinemagraph two = played(path), again = played(path);
  cine::set_thread_count(before);
  ASSERT_EQ(one.loop.frames, 12);
  ASSERT_EQ(one.secondary_motion.offset.size(), one.loop.poses.size()) << "simulate ran the layer over the loop";
  EXPECT_EQ(one.secondary_motion.offset.front(), one.secondary_motion.offset.back()) << "periodic: seamless";
  EXPECT_EQ(one.secondary.sweeps, 8);
  const auto a = posed_frames(one), b = posed_frames(two), c = posed_frames(again);
  ASSERT_EQ(a.size(), b.size());
  for (size_t f = 0; f < a.size(); ++f) {
    ASSERT_EQ(0, std::memcmp(a[f].data(), b[f].data(), a[f].size() * sizeof(float))) << "1 vs 2 threads, frame " << f;
    ASSERT_EQ(0, std::memcmp(b[f].data(), c[f].data(), b[f].size() * sizeof(float))) << "run vs run, frame " << f;
  }

  // Rigid on the same project: the same cluster loop, other positions (the offsets), same rotations.
  const cine::Cinemagraph rigid = played(write_project(cine::test::scratch_dir("secondary_posing_rigid"), cine::PosingMode::rigid));
  EXPECT_EQ(cine::trajectory_hash(rigid.loop), cine::trajectory_hash(one.loop)) << "the layer does not act on the clusters";
  EXPECT_TRUE(rigid.secondary_motion.offset.empty());
  const auto r = posed_frames(rigid);
  const size_t n = one.playback.size();
  double most = 0, motion = 0;
  for (size_t f = 0; f < a.size(); ++f) {
    for (size_t i = 0; i < 3 * n; ++i) {
      most = std::max(most, double(std::abs(a[f][i] - r[f][i])));
      motion = std::max(motion, double(std::abs(r[f][i] - one.playback.positions[i])));
    }
    EXPECT_TRUE(std::equal(a[f].begin() + 3 * n, a[f].end(), r[f].begin() + 3 * n)) << "rotations stay the clusters', frame " << f;
  }
  EXPECT_GT(motion, 0.0);
  EXPECT_GT(most, 1e-3 * motion) << "secondary must move the Gaussians off their rigid positions";

  // The sweeps are the project's: one sweep gives other offsets than eight.
  const cine::Cinemagraph coarse =
      played(write_project(cine::test::scratch_dir("secondary_posing_one_sweep"), cine::PosingMode::secondary, 1));
  EXPECT_EQ(coarse.secondary.sweeps, 1);
  EXPECT_NE(coarse.secondary_motion.offset[6], one.secondary_motion.offset[6]);
}

TEST(SecondaryPosing, ACancelledRunKeepsTheLastLoopAndItsOffsets) {
  const auto path = write_project(cine::test::scratch_dir("secondary_posing_cancel"), cine::PosingMode::secondary);
  cine::Cinemagraph c = played(path);
  const uint64_t loop_before = cine::trajectory_hash(c.loop);
  const std::vector<float> offsets_before = c.secondary_motion.offset[5];
  std::atomic<bool> cancel{true};
  auto st = cine::simulate(c, {}, &cancel);
  ASSERT_FALSE(st);
  EXPECT_NE(st.message().find("cancelled"), std::string::npos) << st.message();
  EXPECT_EQ(cine::trajectory_hash(c.loop), loop_before);
  ASSERT_EQ(c.secondary_motion.offset.size(), c.loop.poses.size());
  EXPECT_EQ(c.secondary_motion.offset[5], offsets_before);
  // The layer itself stops at its next frame when told (the editor cancels it mid-run).
  auto motion = cine::simulate_secondary(c.secondary, c.model, c.project.loop, c.loop, &cancel);
  ASSERT_FALSE(motion);
  EXPECT_NE(motion.message().find("cancelled"), std::string::npos) << motion.message();
}

}  // namespace
