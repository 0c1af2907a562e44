// The live preview's worker on a small scene: a submitted project comes back as a loop, a newer
// submission supersedes the one in flight, a parameter change re-uses the built model, and a
// setting that diverges leaves the core's message and no new loop.
#include "cine/ui/loop_preview.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "core/physics/physics_scenes.h"

namespace {

// The finished loop (a periodic loop's draft comes before it; `draft` gets the last one seen).
std::optional<cine::ui::PreviewLoop> wait_ready(cine::ui::LoopPreview& p, std::optional<cine::ui::PreviewLoop>* draft = nullptr) {
  for (int i = 0; i < 6000; ++i) {
    auto r = p.take_ready();
    if (!r && !p.status().busy) r = p.take_ready();
    if (r && r->draft) {
      if (draft) *draft = std::move(r);
      continue;
    }
    if (r || !p.status().busy) return r;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return std::nullopt;
}

// A 400-Gaussian blob and a project on it: one default field, 8 frames.
std::shared_ptr<const cine::SplatScene> blob() {
  return std::make_shared<const cine::SplatScene>(
      cine::test::blob_scene(400, 9, {-0.5f, -0.5f, 0.f}, {0.5f, 0.5f, 1.f}));
}

cine::Project blob_project() {
  cine::Project p;
  p.model.clustering.voxel_size = 0.25;
  p.model.fields = {cine::FieldSpec{}};
  p.model.fields[0].strength = 0.01;
  p.loop.frames = 8;
  return p;
}

TEST(LoopPreview, SimulatesUpdatesAndReportsDivergence) {
  auto scene = blob();
  cine::Project p = blob_project();
  cine::ui::LoopPreview preview;
  preview.submit(scene, p, "blob.cine.json", 1);
  auto first = wait_ready(preview);
  ASSERT_TRUE(first) << preview.status().error;
  EXPECT_EQ(first->change, 1u);
  EXPECT_TRUE(first->rebuilt);
  EXPECT_EQ(first->cinemagraph->loop.frames, 8);

  // Two quick submissions: only the newest comes back; a C_k change does not rebuild.
  p.model.physics.C_k = 0.02;
  preview.submit(scene, p, "blob.cine.json", 2);
  p.model.physics.C_k = 0.03;
  preview.submit(scene, p, "blob.cine.json", 3);
  auto second = wait_ready(preview);
  ASSERT_TRUE(second);
  EXPECT_EQ(second->change, 3u);
  EXPECT_FALSE(second->rebuilt);
  EXPECT_EQ(second->cinemagraph->model.params.C_k, 0.03);
  EXPECT_NE(cine::trajectory_hash(second->cinemagraph->loop), cine::trajectory_hash(first->cinemagraph->loop));

  // Explicit Euler with a huge step diverges: the core's message, no loop.
  p.model.physics.integrator = cine::Integrator::explicit_euler;
  p.model.physics.C_k = 1e6;
  p.model.physics.stiffness = 1e9;
  preview.submit(scene, p, "blob.cine.json", 4);
  EXPECT_FALSE(wait_ready(preview));
  const auto st = preview.status();
  EXPECT_FALSE(st.error.empty());
  EXPECT_EQ(st.error_change, 4u);
}

}  // namespace

namespace {

cine::FieldSpec mlp_field(int iterations) {
  cine::FieldSpec f;
  f.type = cine::FieldType::painted;
  f.fit = cine::PaintedFit::mlp;
  f.mlp_iterations = iterations;
  f.strength = 0.01;
  for (int i = 0; i < 12; ++i)
    f.arrows.push_back({cine::Vec3d(-0.4 + 0.07 * i, 0.1 * std::sin(i), 0.5), cine::Vec3d(0, 1, 0.1 * i)});
  return f;
}

// The painted field's fit runs on the worker, shows as `fitting`, is cancelled by a newer
// submission, and is not redone when only the strength changes (the loop takes the old fit).
TEST(LoopPreview, FitsThePaintedFieldInTheBackgroundAndCancelsIt) {
  auto scene = std::make_shared<const cine::SplatScene>(
      cine::test::blob_scene(400, 9, {-0.5f, -0.5f, 0.f}, {0.5f, 0.5f, 1.f}));
  cine::Project p;
  p.model.clustering.voxel_size = 0.25;
  p.model.fields = {mlp_field(200)};
  p.loop.frames = 4;
  cine::ui::LoopPreview preview;
  preview.submit(scene, p, "blob.cine.json", 1);
  auto first = wait_ready(preview);
  ASSERT_TRUE(first) << preview.status().error;
  ASSERT_EQ(first->cinemagraph->model.fields.fields.size(), 1u);
  const auto net = first->cinemagraph->model.fields.fields[0].mlp;
  ASSERT_TRUE(net);

  // A long fit (new arrows) is under way and says so; a newer submission cancels it.
  p.model.fields = {mlp_field(100000)};
  preview.submit(scene, p, "blob.cine.json", 2);
  // Polled against a deadline, not a count of sleeps: under a sanitizer on a loaded machine the
  // model's set-up before the fit takes seconds. The 100000-iteration fit outlasts any deadline here.
  bool seen_fitting = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!seen_fitting && std::chrono::steady_clock::now() < deadline) {
    seen_fitting = preview.status().fitting;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_TRUE(seen_fitting);
  p.model.fields = {mlp_field(200)};
  p.model.fields[0].strength = 0.02;  // the first fit's arrows again, only stronger
  preview.submit(scene, p, "blob.cine.json", 3);
  auto third = wait_ready(preview);
  ASSERT_TRUE(third) << preview.status().error;
  EXPECT_EQ(third->change, 3u);
  EXPECT_FALSE(preview.status().fitting);
  // The cancelled fit left the first model as the base: its net is taken over, not fitted again.
  ASSERT_EQ(third->cinemagraph->model.fields.fields.size(), 1u);
  EXPECT_EQ(third->cinemagraph->model.fields.fields[0].mlp, net);
  EXPECT_EQ(third->cinemagraph->model.fields.fields[0].spec.strength, 0.02);
}

// A periodic loop comes first as a draft (the ping-pong of the first half cycle, its change's,
// from rest), then as the finished loop: the one cine::simulate gives the same project, bit for bit.
TEST(LoopPreview, APeriodicLoopShowsADraftFirstThenTheCliLoop) {
  auto scene = blob();
  cine::Project p = blob_project();
  p.loop.mode = cine::LoopMode::periodic;
  cine::ui::LoopPreview preview;
  for (uint64_t change : {1u, 2u}) {  // a build, then an update
    p.model.physics.C_k = change == 1 ? 0.02 : 0.03;
    preview.submit(scene, p, "blob.cine.json", change);
    std::optional<cine::ui::PreviewLoop> draft;
    auto done = wait_ready(preview, &draft);
    ASSERT_TRUE(done) << preview.status().error;
    ASSERT_TRUE(draft) << "no draft before the periodic loop";
    EXPECT_EQ(draft->change, change);
    EXPECT_FALSE(done->draft);
    EXPECT_EQ(done->change, change);
    EXPECT_NE(draft->cinemagraph, done->cinemagraph);  // the UI's draft is never written again
    EXPECT_LE(draft->latency_s, done->latency_s);
    ASSERT_EQ(draft->cinemagraph->loop.frames, 8);
    EXPECT_NE(cine::trajectory_hash(draft->cinemagraph->loop), cine::trajectory_hash(done->cinemagraph->loop));
    cine::Cinemagraph c;
    c.project = p, c.project_path = "blob.cine.json", c.scene = *scene;
    ASSERT_TRUE(cine::build_model(c));
    ASSERT_TRUE(cine::simulate(c));
    EXPECT_EQ(cine::trajectory_hash(done->cinemagraph->loop), cine::trajectory_hash(c.loop)) << change;
  }
}

// Posing "secondary": the preview simulates the offsets after the loop as cine::simulate does (the
// CLI's bits, through a rebuild and a live update), and a periodic loop's draft plays rigid.
TEST(LoopPreview, SecondaryPosingPlaysTheCliOffsets) {
  auto scene = blob();
  cine::Project p = blob_project();
  p.model.fields[0].strength = 0.05;
  p.model.fields[0].gust = 0.8;
  p.loop.mode = cine::LoopMode::periodic;
  p.posing.mode = cine::PosingMode::secondary;
  p.posing.secondary.sweeps = 4;
  cine::ui::LoopPreview preview;
  for (uint64_t change : {1u, 2u}) {  // a build, then an update (C_k: no rebuild)
    p.model.physics.C_k = change == 1 ? 0.02 : 0.03;
    preview.submit(scene, p, "blob.cine.json", change);
    std::optional<cine::ui::PreviewLoop> draft;
    auto done = wait_ready(preview, &draft);
    ASSERT_TRUE(done) << preview.status().error;
    EXPECT_EQ(done->rebuilt, change == 1);
    ASSERT_TRUE(draft);
    EXPECT_TRUE(draft->cinemagraph->secondary_motion.offset.empty()) << "a draft plays rigid";
    cine::Cinemagraph c;
    c.project = p, c.project_path = "blob.cine.json", c.scene = *scene;
    ASSERT_TRUE(cine::build_model(c));
    ASSERT_TRUE(cine::simulate(c));
    const auto& got = done->cinemagraph->secondary_motion.offset;
    ASSERT_EQ(got.size(), c.secondary_motion.offset.size());
    ASSERT_EQ(got.size(), size_t(p.loop.frames) + 1);
    for (size_t f = 0; f < got.size(); ++f) ASSERT_EQ(got[f], c.secondary_motion.offset[f]) << change << " frame " << f;
  }
}

}  // namespace
