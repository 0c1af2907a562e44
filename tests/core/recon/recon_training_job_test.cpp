// The editor's background reconstruction (cine/recon/training_job.h) on the real lego capture at
// 50x50: it runs to the end publishing progress and scenes, cancel stops it and still saves the
// scene, and a bad dataset fails with its path named and nothing written.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "cine/io/ply.h"
#include "cine/recon/training_job.h"
#include "test_support.h"

namespace {

namespace r = cine::recon;
using Stage = r::TrainingProgress::Stage;

r::ReconstructOptions lego_options(const std::filesystem::path& lego, int iterations) {
  r::ReconstructOptions o;
  o.dataset = lego;
  o.dataset_options.downscale = 16;
  o.init_points = 2000;
  o.config.iterations = iterations;
  o.config.sh_degree = 1;
  return o;
}

// Polls until the job finishes (or ten minutes pass: the sanitizer builds and a loaded machine are
// many times slower; a hang is still caught); counts the snapshots taken meanwhile.
r::TrainingProgress wait(r::TrainingJob& job, int& snapshots, int stop_at_iteration = -1) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(10);
  r::TrainingProgress p;
  while (std::chrono::steady_clock::now() < deadline) {
    p = job.progress();
    if (job.take_snapshot()) ++snapshots;
    if (p.finished()) break;
    if (stop_at_iteration >= 0 && p.iteration >= stop_at_iteration) job.cancel();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (job.take_snapshot()) ++snapshots;
  return p;
}

TEST(ReconTrainingJob, RunsToTheEndPublishingScenesAndSaves) {
  CINE_REQUIRE_SHARED(lego, "nerf_synthetic/lego");
  const auto out = cine::test::scratch_dir("training_job") / "done.ply";
  r::TrainingJob job(lego_options(lego, 120), out, 40);
  int snapshots = 0;
  const r::TrainingProgress p = wait(job, snapshots);
  ASSERT_EQ(p.stage, Stage::done) << p.message;
  EXPECT_EQ(p.iteration, 120);
  EXPECT_DOUBLE_EQ(p.fraction, 1.0);
  EXPECT_NEAR(p.remaining_seconds, 0.0, 1e-6);
  EXPECT_GE(snapshots, 1);
  EXPECT_GT(p.held_out_psnr, 12.0);
  EXPECT_NE(p.message.find("done.ply"), std::string::npos) << p.message;
  auto saved = cine::read_splat_ply(out);
  ASSERT_TRUE(saved.ok()) << saved.message();
  EXPECT_EQ(saved->size(), p.gaussians);
}

TEST(ReconTrainingJob, TimedRunReportsTheTimeLeftAndEndsOnTime) {
  CINE_REQUIRE_SHARED(lego, "nerf_synthetic/lego");
  const auto out = cine::test::scratch_dir("training_job_timed") / "timed.ply";
  // The budget covers loading too, which an instrumented build or a loaded machine can spend it
  // all on: so it is sized from a measured one-iteration run (loading, one step, saving) here and
  // now, twice that plus one second of a Release build for training.
  const auto start = std::chrono::steady_clock::now();
  {
    r::TrainingJob probe(lego_options(lego, 1), out, 40);
    int ignored = 0;
    ASSERT_EQ(wait(probe, ignored).stage, Stage::done);
  }
  const double probe_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double budget = 2 * probe_seconds + 1.0 * cine::test::build_slowdown();
  r::ReconstructOptions o = lego_options(lego, 0);
  o.config.time_budget_seconds = budget;
  r::TrainingJob job(o, out, 40);
  // While training, the time left falls from the budget towards 0 as the fraction rises.
  double first_left = -1, last_left = -1, last_fraction = 0;
  for (auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(2 * budget + 60);
       std::chrono::steady_clock::now() < deadline;) {
    const r::TrainingProgress p = job.progress();
    if (p.finished()) break;
    if (p.stage == Stage::training && p.iteration > 0) {
      if (first_left < 0) first_left = p.remaining_seconds;
      EXPECT_GE(p.fraction, last_fraction);
      last_left = p.remaining_seconds, last_fraction = p.fraction;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  int snapshots = 0;
  const r::TrainingProgress p = wait(job, snapshots);
  ASSERT_EQ(p.stage, Stage::done) << p.message;
  EXPECT_DOUBLE_EQ(p.time_budget_seconds, budget);
  EXPECT_EQ(p.iterations, 0);  // no iteration count: the clock ends the run
  EXPECT_GT(p.iteration, 0);
  EXPECT_DOUBLE_EQ(p.fraction, 1.0);
  EXPECT_LE(first_left, budget);
  EXPECT_GT(first_left, last_left);
  EXPECT_GE(last_left, 0.0);
}

TEST(ReconTrainingJob, CancelStopsAndKeepsTheSceneSoFar) {
  CINE_REQUIRE_SHARED(lego, "nerf_synthetic/lego");
  const auto out = cine::test::scratch_dir("training_job") / "cancelled.ply";
  r::TrainingJob job(lego_options(lego, 1000000), out, 10);
  int snapshots = 0;
  const r::TrainingProgress p = wait(job, snapshots, 15);
  ASSERT_EQ(p.stage, Stage::cancelled) << p.message;
  EXPECT_GE(p.iteration, 15);
  EXPECT_LT(p.iteration, 1000000);
  EXPECT_TRUE(cine::read_splat_ply(out).ok());
}

TEST(ReconTrainingJob, BadDatasetFailsNamingItAndWritesNothing) {
  const auto dir = cine::test::scratch_dir("training_job");
  r::TrainingJob job(lego_options(dir / "no-such-dataset", 10), dir / "never.ply");
  int snapshots = 0;
  const r::TrainingProgress p = wait(job, snapshots);
  ASSERT_EQ(p.stage, Stage::failed);
  EXPECT_NE(p.message.find("no-such-dataset"), std::string::npos) << p.message;
  EXPECT_EQ(snapshots, 0);
  EXPECT_FALSE(std::filesystem::exists(dir / "never.ply"));
}

}  // namespace
