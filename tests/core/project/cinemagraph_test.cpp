// The shared pipeline (cine/project/cinemagraph.h) on a small real project file and scene file:
// the stages compose to run_project, the loop is deterministic, cancel stops it, and the
// trajectory file round-trips and refuses a header that does not match the file.
#include "cine/project/cinemagraph.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <fstream>
#include <iterator>

#include "cine/io/ply.h"
#include "cine/project/trajectory_file.h"
#include "core/physics/physics_scenes.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;

// A 600-Gaussian blob under wind, 12 loop frames, saved as scene.ply + p.cine.json in `dir`.
fs::path write_small_project(const fs::path& dir) {
  const auto scene = cine::test::blob_scene(600, 7, {-0.5f, -0.5f, 0.f}, {0.5f, 0.5f, 1.f});
  EXPECT_TRUE(cine::write_splat_ply(dir / "scene.ply", scene));
  cine::Project p;
  p.scene = "scene.ply";
  p.model.clustering.voxel_size = 0.25;
  p.model.fields = {cine::FieldSpec{}};  // wind
  p.loop.frames = 12;
  EXPECT_TRUE(cine::write_project(dir / "p.cine.json", p));
  return dir / "p.cine.json";
}

TEST(Cinemagraph, StagesComposeAndAreDeterministic) {
  const auto path = write_small_project(cine::test::scratch_dir("cinemagraph_stages"));
  auto c = cine::load_cinemagraph(path);
  ASSERT_TRUE(c) << c.message();
  EXPECT_EQ(c->scene.size(), 600u);
  ASSERT_TRUE(cine::build_model(*c));
  EXPECT_GT(c->model.cluster_count(), 1u);
  EXPECT_EQ(c->playback.size(), c->scene.size());
  int last_done = 0;
  ASSERT_TRUE(cine::simulate(*c, [&](int done, int) { last_done = done; }));
  EXPECT_GT(last_done, 0);
  ASSERT_EQ(c->loop.frames, 12);
  auto whole = cine::run_project(path);
  ASSERT_TRUE(whole) << whole.message();
  EXPECT_EQ(cine::trajectory_hash(whole->loop), cine::trajectory_hash(c->loop));

  // A posed interior frame moves some Gaussian off its rest position.
  cine::SplatScene posed = c->playback;
  cine::pose_frame(*c, 6, posed);
  double moved = 0;
  for (size_t i = 0; i < posed.positions.size(); ++i)
    moved = std::max(moved, double(std::abs(posed.positions[i] - c->playback.positions[i])));
  EXPECT_GT(moved, 0.0);
  EXPECT_NE(cine::describe_model(*c).find("600 Gaussians in"), std::string::npos);
}

// Relaxed posing in the playback order (the regrouped scene) is the file order's relaxation, gathered.
TEST(Cinemagraph, RelaxedPosingInPlaybackOrderMatchesTheFileOrder) {
  const auto path = write_small_project(cine::test::scratch_dir("cinemagraph_relaxed"));
  auto c = cine::load_cinemagraph(path);
  ASSERT_TRUE(c) << c.message();
  c->project.posing.mode = cine::PosingMode::relaxed;
  c->project.posing.skinning.sigma_voxels = 0.5;
  ASSERT_TRUE(cine::build_model(*c));
  ASSERT_TRUE(cine::simulate(*c));
  ASSERT_EQ(c->relax.gaussian_count, c->scene.size());
  cine::SplatScene posed = c->playback;
  cine::pose_frame(*c, 6, posed);

  auto skin = cine::skinning_weights(c->scene, c->model, c->project.posing.skinning);
  ASSERT_TRUE(skin) << skin.message();
  auto fit = cine::relax_fit(c->scene, c->model, c->project.posing.relax);
  ASSERT_TRUE(fit) << fit.message();
  const size_t n = c->scene.size();
  std::vector<float> pos(3 * n), rot(4 * n), skinned(3 * n);
  const auto& poses = c->loop.poses[6];
  cine::apply_relaxed_poses(*fit, c->scene.positions.data(), c->scene.rotations.data(), &*skin, poses.data(), pos.data(), rot.data());
  cine::apply_skinned_poses(n, c->scene.positions.data(), c->scene.rotations.data(), *skin, poses.data(), skinned.data(), rot.data());
  double worst = 0, relaxed_vs_skinned = 0, motion = 0;
  for (size_t j = 0; j < n; ++j)
    for (int a = 0; a < 3; ++a) {
      const size_t i = c->order.source[j];
      worst = std::max(worst, double(std::abs(posed.positions[3 * j + a] - pos[3 * i + a])));
      relaxed_vs_skinned = std::max(relaxed_vs_skinned, double(std::abs(pos[3 * i + a] - skinned[3 * i + a])));
      motion = std::max(motion, double(std::abs(pos[3 * i + a] - c->scene.positions[3 * i + a])));
    }
  ASSERT_GT(motion, 0.0);
  EXPECT_LT(worst, 1e-4 * motion);  // the neighbours' summation order may differ
  EXPECT_GT(relaxed_vs_skinned, 1e-3 * motion) << "the sweeps should move the skinned blend";
}

TEST(Cinemagraph, FramesOverrideAndCancel) {
  const auto path = write_small_project(cine::test::scratch_dir("cinemagraph_cancel"));
  auto c = cine::run_project(path, 8);
  ASSERT_TRUE(c) << c.message();
  EXPECT_EQ(c->loop.frames, 8);
  const uint64_t before = cine::trajectory_hash(c->loop);
  std::atomic<bool> cancel{true};
  auto st = cine::simulate(*c, {}, &cancel);
  ASSERT_FALSE(st);
  EXPECT_NE(st.message().find("cancelled"), std::string::npos) << st.message();
  EXPECT_EQ(cine::trajectory_hash(c->loop), before) << "a cancelled run must keep the last loop";
}

TEST(Cinemagraph, MissingSceneNamesTheFile) {
  const auto dir = cine::test::scratch_dir("cinemagraph_missing");
  cine::Project p;
  p.scene = "nowhere.ply";
  ASSERT_TRUE(cine::write_project(dir / "p.cine.json", p));
  auto c = cine::load_cinemagraph(dir / "p.cine.json");
  ASSERT_FALSE(c);
  EXPECT_NE(c.message().find("nowhere.ply"), std::string::npos) << c.message();
}

TEST(TrajectoryFile, RoundTripsAndRefusesAWrongSize) {
  const auto dir = cine::test::scratch_dir("trajectory_file");
  cine::TrajectoryHeader h;
  h.gaussians = 5;
  h.frames = 3;
  h.fps = 30.f;
  h.dt = 0.1f;
  auto source = [](uint32_t f, std::vector<float>& pos, std::vector<float>& rot) {
    for (size_t i = 0; i < pos.size(); ++i) pos[i] = float(f * 100 + i);
    for (size_t i = 0; i < rot.size(); ++i) rot[i] = float(f) - float(i);
  };
  ASSERT_TRUE(cine::write_trajectory(dir / "t.bin", h, source));
  EXPECT_EQ(fs::file_size(dir / "t.bin"), 40u + 3u * 5u * 28u);
  auto t = cine::read_trajectory(dir / "t.bin");
  ASSERT_TRUE(t) << t.message();
  EXPECT_EQ(t->header.gaussians, 5u);
  EXPECT_EQ(t->header.frames, 3u);
  EXPECT_EQ(t->header.fps, 30.f);
  EXPECT_EQ(t->positions[2][4], 204.f);
  EXPECT_EQ(t->rotations[1][3], -2.f);

  // One byte short: refused with the sizes, before reading frames.
  fs::resize_file(dir / "t.bin", fs::file_size(dir / "t.bin") - 1);
  auto short_file = cine::read_trajectory(dir / "t.bin");
  ASSERT_FALSE(short_file);
  EXPECT_NE(short_file.message().find("t.bin"), std::string::npos) << short_file.message();

  // A header claiming 2^40 Gaussians is refused without allocating them.
  ASSERT_TRUE(cine::write_trajectory(dir / "huge.bin", h, source));
  std::fstream f(dir / "huge.bin", std::ios::in | std::ios::out | std::ios::binary);
  const uint64_t gaussians = uint64_t(1) << 40;
  f.seekp(16);
  f.write(reinterpret_cast<const char*>(&gaussians), 8);
  f.close();
  auto huge = cine::read_trajectory(dir / "huge.bin");
  ASSERT_FALSE(huge);
  EXPECT_NE(huge.message().find("1099511627776 Gaussians"), std::string::npos) << huge.message();

  std::ofstream(dir / "bad.bin") << "NOTATRAJ and some more bytes to pass the header length check....";
  auto bad = cine::read_trajectory(dir / "bad.bin");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.message().find("CINETRAJ"), std::string::npos) << bad.message();
}

TEST(TrajectoryFile, CancelledWriteKeepsTheOldFileAndRemovesTheTemporary) {
  const auto dir = cine::test::scratch_dir("trajectory_cancel");
  std::ofstream(dir / "t.bin") << "the old trajectory";
  cine::TrajectoryHeader h;
  h.gaussians = 5;
  h.frames = 10;
  std::atomic<bool> cancel{false};
  int frames_made = 0;
  auto source = [&](uint32_t f, std::vector<float>& pos, std::vector<float>& rot) {
    std::fill(pos.begin(), pos.end(), float(f));
    std::fill(rot.begin(), rot.end(), 1.f);
    if (++frames_made == 4) cancel = true;  // Ctrl-C while frame 3 is made
  };
  auto st = cine::write_trajectory(dir / "t.bin", h, source, {}, &cancel);
  ASSERT_FALSE(st);
  EXPECT_NE(st.message().find("cancelled at frame 4 of 10"), std::string::npos) << st.message();
  EXPECT_EQ(frames_made, 4);
  std::ifstream in(dir / "t.bin");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "the old trajectory");
  for (const auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path().filename(), "t.bin");
}

}  // namespace
