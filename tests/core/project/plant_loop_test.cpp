// The demo project's loop (assets/plant.cine.json, gusty wind): the periodic mode meets the seam
// targets of issue 11 (both ratios <= 1.2), where eq. 16's blend bounces at the wrap.
#include <gtest/gtest.h>

#include "cine/io/splat_io.h"
#include "cine/physics/loop_seam.h"
#include "cine/project/project.h"
#include "test_support.h"

namespace {

TEST(PlantLoop, PeriodicIsSeamlessWhereTheBlendBounces) {
  const auto path = cine::test::source_path("assets/plant.cine.json");
  auto project = cine::read_project(path);
  ASSERT_TRUE(project) << project.message();
  auto scene = cine::read_splat_file(cine::project_relative(path, project->scene));
  ASSERT_TRUE(scene) << scene.message();
  auto model = cine::build_physics_model(*scene, project->model);
  ASSERT_TRUE(model) << model.message();
  cine::LoopParams lp = project->loop;
  lp.mode = cine::LoopMode::blend;
  auto blend = cine::simulate_loop(*model, lp);
  lp.mode = cine::LoopMode::periodic;
  auto periodic = cine::simulate_loop(*model, lp);
  ASSERT_TRUE(blend && periodic);
  const cine::LoopSeam b = cine::measure_loop_seam(*model, *blend), p = cine::measure_loop_seam(*model, *periodic);
  EXPECT_GT(b.accel_ratio, 5.0) << "blend " << b.describe();
  EXPECT_LE(p.step_ratio, 1.2) << "periodic " << p.describe();
  EXPECT_LE(p.accel_ratio, 1.2) << "periodic " << p.describe();
  EXPECT_LE(p.worst_accel_ratio, 3.0) << "periodic " << p.describe();
  EXPECT_GT(p.median_step, 0.2 * b.median_step) << "the periodic loop should move about as much as the blend";
}

}  // namespace
