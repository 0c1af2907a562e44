// Loop seams (cine/physics/loop_seam.h), eq. 16's blend at interior frames and its palindrome for
// fields constant in time, periodic fields and the periodic loop mode.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "cine/parallel.h"
#include "cine/physics/loop.h"
#include "cine/physics/loop_draft.h"
#include "cine/physics/loop_seam.h"
#include "cine/physics/pose_update.h"
#include "cine/physics/sim.h"
#include "core/physics/physics_scenes.h"

namespace {

using cine::Vec3d;
using cine::test::blob_scene;

cine::FieldSpec gusty_wind(double strength) {
  cine::FieldSpec f;
  f.type = cine::FieldType::wind;
  f.direction = Vec3d(1, 0, 0.3);
  f.strength = strength;
  f.gust = 0.6;
  f.gust_frequency = 0.5;
  f.gust_wavelength = 0.4;
  return f;
}

cine::PhysicsModel small_model(const cine::SplatScene& scene, std::vector<cine::FieldSpec> fields,
                               double density = 1000.0) {
  cine::ModelInputs in;
  in.clustering.voxel_size = 0.2;
  in.physics.mass.density = density;
  // The winds below are tuned for k and zeta per Gaussian (a deflection of F / k); what the loop
  // modes do does not depend on the reading.
  in.physics.coefficients = cine::CoefficientReading::absolute;
  in.fields = std::move(fields);
  auto m = cine::build_physics_model(scene, in);
  EXPECT_TRUE(m) << m.message();
  return std::move(*m);
}

// Per-Gaussian RMS of sum_j w_j p_j, posing every Gaussian with the double-precision reference.
double rms_by_gaussians(const cine::PhysicsModel& m, const cine::SplatScene& scene,
                        const std::vector<const std::vector<cine::ClusterPose>*>& poses, const std::vector<double>& w) {
  const size_t n = scene.size();
  std::vector<double> acc(3 * n, 0.0);
  std::vector<float> p(3 * n), q(4 * n);
  for (size_t j = 0; j < poses.size(); ++j) {
    cine::apply_cluster_poses_reference(n, scene.positions.data(), scene.rotations.data(), m.clustering.label.data(),
                                        poses[j]->data(), p.data(), q.data());
    // Positions are p0 + (D p0 + t): subtract p0 so the float rounding of p0 + small does not dominate.
    for (size_t i = 0; i < 3 * n; ++i) acc[i] += w[j] * (double(p[i]) - double(scene.positions[i]));
  }
  double s = 0;
  for (double a : acc) s += a * a;
  return std::sqrt(s / double(n));
}

TEST(LoopSeam, ClosedFormRmsMatchesPosingEveryGaussian) {
  const auto scene = blob_scene(2000, 21, {0, 0, 0}, {1, 1, 0.4f});
  const auto m = small_model(scene, {gusty_wind(0.05)});
  auto loop = cine::simulate_loop(m, {12, 24.0, cine::LoopMode::forward});
  ASSERT_TRUE(loop) << loop.message();
  const auto &a = loop->poses[9], &b = loop->poses[10], &c = loop->poses[11];
  const double step = cine::pose_combination_rms(m, {&c, &b}, {1.0, -1.0});
  const double accel = cine::pose_combination_rms(m, {&c, &b, &a}, {1.0, -2.0, 1.0});
  ASSERT_GT(step, 1e-5);
  EXPECT_NEAR(step, rms_by_gaussians(m, scene, {&c, &b}, {1.0, -1.0}), 1e-3 * step);
  EXPECT_NEAR(accel, rms_by_gaussians(m, scene, {&c, &b, &a}, {1.0, -2.0, 1.0}), 2e-2 * accel + 1e-7);
  const double disp = cine::pose_combination_rms(m, {&c, &loop->poses[0]}, {1.0, -1.0});
  EXPECT_NEAR(disp, rms_by_gaussians(m, scene, {&c, &loop->poses[0]}, {1.0, -1.0}), 1e-3 * disp);
}

TEST(LoopSeam, BlendIsTheEq16MixOfForwardAndTimeReversedRunsAtInteriorFrames) {
  const auto scene = blob_scene(2000, 22, {0, 0, 0}, {1, 1, 0.4f});
  const auto m = small_model(scene, {gusty_wind(0.05)});
  const int T = 12;
  auto loop = cine::simulate_loop(m, {T, 24.0, cine::LoopMode::blend});
  ASSERT_TRUE(loop) << loop.message();
  const auto rest = cine::rest_state(m);
  const auto fwd = cine::run_frames(m, rest, T);
  cine::StepOptions rev;
  rev.field_time_offset = T * m.params.dt;
  rev.field_time_scale = -1.0;
  const auto bwd = cine::run_frames(m, rest, T, rev);
  for (int f : {3, 6, 8}) {
    const double beta = 1.0 - double(f) / T;
    const auto& P = loop->poses[f];
    for (size_t k = 0; k < m.cluster_count(); ++k) {
      // eq. 16 on the centre of mass: beta x_f(f) + (1 - beta) x_b(T - f).
      const Vec3d c = beta * fwd.states[f].position[k] + (1 - beta) * bwd.states[T - f].position[k];
      const Vec3d com = m.bodies.com[k];
      Vec3d posed = com;
      for (int r = 0; r < 3; ++r) {
        posed[r] += P[k].t[r];
        for (int cc = 0; cc < 3; ++cc) posed[r] += P[k].d[3 * r + cc] * com[cc];
      }
      ASSERT_NEAR((posed - c).norm(), 0.0, 1e-5) << "frame " << f << " cluster " << k;
    }
  }
  // The two runs differ (gusts vary in time), so the blend is not one of them.
  double diff = 0;
  for (size_t k = 0; k < m.cluster_count(); ++k)
    diff = std::max(diff, (fwd.states[6].position[k] - bwd.states[6].position[k]).norm());
  EXPECT_GT(diff, 1e-4);
}

TEST(LoopSeam, BlendOfAFieldConstantInTimeIsAPalindromeThatBouncesAtTheSeam) {
  const auto scene = blob_scene(2000, 23, {0, 0, 0}, {1, 1, 0.4f});
  auto wind = gusty_wind(0.05);
  wind.gust = 0;  // constant in time: the backward run is the forward run
  const auto m = small_model(scene, {wind});
  const int T = 16;
  auto loop = cine::simulate_loop(m, {T, 24.0, cine::LoopMode::blend});
  ASSERT_TRUE(loop) << loop.message();
  for (int f = 1; f < T / 2; ++f) {
    const double d = cine::pose_combination_rms(m, {&loop->poses[f], &loop->poses[T - f]}, {1.0, -1.0});
    const double moved = cine::pose_combination_rms(m, {&loop->poses[f], &loop->poses[0]}, {1.0, -1.0});
    EXPECT_LT(d, 1e-6 * moved + 1e-9) << "frame " << f << " and " << T - f << " should be the same pose";
    EXPECT_GT(moved, 1e-4);
  }
  const cine::LoopSeam s = cine::measure_loop_seam(m, *loop);
  EXPECT_GT(s.accel_ratio, 5.0) << s.describe();  // out and back: the velocity flips at the seam
}

TEST(LoopSeam, ForwardAndPingPongHaveVisibleSeams) {
  const auto scene = blob_scene(2000, 24, {0, 0, 0}, {1, 1, 0.4f});
  const auto m = small_model(scene, {gusty_wind(0.05)});
  auto fwd = cine::simulate_loop(m, {16, 24.0, cine::LoopMode::forward});
  auto pp = cine::simulate_loop(m, {16, 24.0, cine::LoopMode::pingpong});
  ASSERT_TRUE(fwd && pp);
  // Forward jumps from the end back to rest; ping-pong turns around (the step is fine, the
  // velocity flips).
  EXPECT_GT(cine::measure_loop_seam(m, *fwd).step_ratio, 3.0);
  const cine::LoopSeam s = cine::measure_loop_seam(m, *pp);
  EXPECT_LT(s.step_ratio, 1.5) << s.describe();
  EXPECT_GT(s.accel_ratio, 1.5) << s.describe();
  EXPECT_GT(s.worst_accel_ratio, 5.0) << s.describe();  // and turns around at T/2
  EXPECT_EQ(s.worst_accel_frame, 8);
}

TEST(PeriodicFields, FrequenciesSnapToTheLoopAndEveryFieldRepeats) {
  std::vector<cine::FieldSpec> specs;
  specs.push_back(gusty_wind(1.0));
  cine::FieldSpec osc;
  osc.type = cine::FieldType::oscillatory;
  osc.frequency = 0.7;
  osc.wavelength = 0.3;
  specs.push_back(osc);
  cine::FieldSpec noise;
  noise.type = cine::FieldType::noise;
  noise.frequency = 1.3;
  noise.noise_scale = 0.2;
  specs.push_back(noise);
  noise.temporally_coherent = false;
  noise.frequency = 2.5;  // already 12 cycles in 4.8 s: not moved
  specs.push_back(noise);
  for (size_t i = 0; i < specs.size(); ++i) specs[i].seed = 3 + i;
  auto set = cine::compile_fields(specs);
  ASSERT_TRUE(set) << set.message();
  const double T = 4.8;
  // Before: not periodic in T.
  EXPECT_FALSE(cine::fields_periodic(*set, T));
  const Vec3d p(0.31, 0.12, 0.4);
  double before = 0;
  for (const auto& f : set->fields)
    before = std::max(before, (f.eval(p, 1.1) - f.eval(p, 1.1 + T)).norm());
  EXPECT_GT(before, 1e-2);
  const auto notices = cine::make_fields_periodic(*set, T);
  ASSERT_EQ(notices.size(), 3u);
  EXPECT_NE(notices[0].find("fields/0: gust_frequency 0.5 Hz -> 0.4167 Hz (2 cycles"), std::string::npos) << notices[0];
  EXPECT_NE(notices[1].find("fields/1: frequency 0.7 Hz -> 0.625 Hz"), std::string::npos) << notices[1];
  EXPECT_NE(notices[2].find("fields/2: frequency 1.3 Hz -> 1.25 Hz"), std::string::npos) << notices[2];
  EXPECT_DOUBLE_EQ(set->fields[3].spec.frequency, 2.5);
  EXPECT_TRUE(cine::fields_periodic(*set, T));
  for (const auto& f : set->fields)
    for (double t : {0.0, 0.37, 1.1, 3.9, 4.7}) {
      const Vec3d a = f.eval(p, t), b = f.eval(p, t + T), c = f.eval(p, t + 3 * T), d = f.eval(p, t - T);
      EXPECT_LT((a - b).norm(), 1e-9) << cine::field_type_name(f.spec.type) << " t=" << t;
      EXPECT_LT((a - c).norm(), 1e-9) << cine::field_type_name(f.spec.type) << " t=" << t;
      EXPECT_LT((a - d).norm(), 1e-9) << cine::field_type_name(f.spec.type) << " t=" << t;
    }
  // Still smooth across the wrap of the lattice (no jump at t = T).
  const auto& gust = set->fields[0];
  EXPECT_LT((gust.eval(p, T - 1e-4) - gust.eval(p, T + 1e-4)).norm(), 1e-3);
}

TEST(PeriodicLoop, IsSeamlessInPositionAndVelocityAndDeterministic) {
  const auto scene = blob_scene(2500, 25, {0, 0, 0}, {1, 1, 0.4f});
  // Light Gaussians (density 1, masses ~5e-4) as on the plant: overdamped, the transient decays
  // with zeta / k = 1 s. (At density 1000 these Gaussians weigh ~0.5 and ring with a 14 s period
  // that decays over ~10 s: many more cycles.) Static deflection F / k: 5% of the scene.
  auto wind = gusty_wind(0.005);
  wind.gust_frequency = 1.0;  // 2.4 cycles in the 2.4 s loop: snapped to 2 cycles, 0.8333 Hz
  const int T = 24;
  uint64_t hash[2];
  for (int threads : {1, 3}) {
    cine::set_thread_count(threads);
    const auto m = small_model(scene, {wind}, 1.0);
    auto loop = cine::simulate_loop(m, {T, 24.0, cine::LoopMode::periodic});
    ASSERT_TRUE(loop) << loop.message();
    hash[threads == 1 ? 0 : 1] = cine::trajectory_hash(*loop);
    ASSERT_EQ(loop->poses.size(), size_t(T) + 1);
    EXPECT_EQ(std::memcmp(loop->poses[0].data(), loop->poses[T].data(), loop->poses[0].size() * sizeof(cine::ClusterPose)), 0);
    EXPECT_GE(loop->cycles, 2);
    EXPECT_LE(loop->residual, 0.02);
    ASSERT_FALSE(loop->notices.empty());
    EXPECT_NE(loop->notices[0].find("gust_frequency 1 Hz -> 0.8333 Hz (2 cycles"), std::string::npos) << loop->notices[0];
    const cine::LoopSeam s = cine::measure_loop_seam(m, *loop);
    EXPECT_LE(s.step_ratio, 1.2) << s.describe();
    EXPECT_LE(s.accel_ratio, 1.2) << s.describe();
    // Frame 0 is not the rest pose: the loop starts mid-motion.
    EXPECT_GT(cine::pose_combination_rms(m, {&loop->poses[0], &loop->poses[1]}, {1.0, -1.0}), 0.0);
    // The blend on the same model bounces at the seam.
    auto blend = cine::simulate_loop(m, {T, 24.0, cine::LoopMode::blend});
    ASSERT_TRUE(blend);
    EXPECT_GT(cine::measure_loop_seam(m, *blend).accel_ratio, 1.2 * s.accel_ratio);
  }
  cine::set_thread_count(2);
  EXPECT_EQ(hash[0], hash[1]);
}

TEST(PeriodicLoop, DraftIsThePingPongOfTheFirstHalfCycleAndLeavesTheLoopsBits) {
  // The editor's first look (LoopDraft): called once, before the loop is done, and the loop after
  // it is the loop without a draft, bit for bit (the export must equal the CLI's).
  const auto scene = blob_scene(2500, 25, {0, 0, 0}, {1, 1, 0.4f});
  auto wind = gusty_wind(0.005);
  const int T = 24;
  const auto m = small_model(scene, {wind}, 1.0);
  const cine::LoopParams params{T, 24.0, cine::LoopMode::periodic};
  auto plain = cine::simulate_loop(m, params);
  ASSERT_TRUE(plain) << plain.message();
  int drafts = 0, progress_at_draft = -1, last_progress = 0;
  cine::LoopTrajectory draft;
  auto with_draft = cine::simulate_loop(
      m, params, [&](int done, int) { last_progress = done; }, nullptr,
      [&](cine::LoopTrajectory&& d) { ++drafts, draft = std::move(d), progress_at_draft = last_progress; });
  ASSERT_TRUE(with_draft) << with_draft.message();
  EXPECT_EQ(cine::trajectory_hash(*with_draft), cine::trajectory_hash(*plain));
  EXPECT_EQ(with_draft->cycles, plain->cycles);
  ASSERT_EQ(drafts, 1);
  EXPECT_EQ(progress_at_draft, T / 2);  // half a cycle in, long before the warm-up ends
  EXPECT_GE(plain->cycles, 2);
  ASSERT_EQ(draft.poses.size(), size_t(T) + 1);
  EXPECT_EQ(draft.frames, T);
  // Out and back from rest: frame f and T - f the same, frame 0 at rest, the middle moved.
  const auto rest = cine::poses_of_state(m, cine::rest_state(m));
  const size_t bytes = rest.size() * sizeof(cine::ClusterPose);
  EXPECT_EQ(std::memcmp(draft.poses[0].data(), rest.data(), bytes), 0);
  for (int f = 1; f < T; ++f) EXPECT_EQ(std::memcmp(draft.poses[f].data(), draft.poses[T - f].data(), bytes), 0) << f;
  EXPECT_GT(cine::pose_combination_rms(m, {&draft.poses[T / 2], &rest}, {1.0, -1.0}), 0.0);
  // The other modes are one cycle or less: no draft.
  drafts = 0;
  ASSERT_TRUE(cine::simulate_loop(m, {T, 24.0, cine::LoopMode::blend}, {}, nullptr,
                                  [&](cine::LoopTrajectory&&) { ++drafts; }));
  EXPECT_EQ(drafts, 0);
}

}  // namespace
