#include "cine/physics/secondary_motion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "cine/parallel.h"
#include "cine/physics/graph.h"
#include "cine/physics/loop_seam.h"
#include "core/physics/physics_scenes.h"
#include "physics_model.h"

namespace {

using cine::test::built_model;

using cine::test::blob_scene;

// A gusty wind over a blob whose bottom is anchored; per_mass (the plant's reading) unless told.
cine::ModelInputs wind_inputs(double gust, cine::CoefficientReading reading = cine::CoefficientReading::per_mass) {
  cine::ModelInputs in;
  in.physics.C_k = 0.5;
  in.physics.C_zeta = 0.3;
  in.physics.coefficients = reading;
  in.clustering.voxel_size = 0.25;
  cine::FieldSpec wind;
  wind.type = cine::FieldType::wind;
  wind.direction = {1, 0.3, 0};
  wind.strength = 0.05;
  wind.gust = gust;
  wind.gust_frequency = 0.5;
  wind.gust_wavelength = gust > 0 ? 0.4 : 0.0;
  in.fields = {wind};
  return in;
}

cine::LoopTrajectory loop_of(const cine::PhysicsModel& m, const cine::LoopParams& lp) {
  auto t = cine::simulate_loop(m, lp);
  EXPECT_TRUE(t) << t.message();
  return t ? std::move(*t) : cine::LoopTrajectory{};
}

cine::SecondaryMotion motion_of(const cine::SplatScene& s, const cine::PhysicsModel& m, const cine::LoopParams& lp,
                                const cine::LoopTrajectory& loop, int sweeps = 2, int steps_per_frame = 1) {
  cine::SecondaryParams p;
  p.sweeps = sweeps;
  p.steps_per_frame = steps_per_frame;
  auto fit = cine::secondary_fit(s, m, p);
  EXPECT_TRUE(fit) << fit.message();
  if (!fit) return {};
  auto motion = cine::simulate_secondary(*fit, m, lp, loop);
  EXPECT_TRUE(motion) << motion.message();
  return motion ? std::move(*motion) : cine::SecondaryMotion{};
}

// Posed positions of every frame (offsets added when `motion` is given).
std::vector<std::vector<float>> positions_of(const cine::SplatScene& s, const cine::PhysicsModel& m,
                                             const cine::LoopTrajectory& loop, const cine::SecondaryMotion* motion) {
  std::vector<std::vector<float>> out;
  std::vector<float> rot(4 * s.size());
  for (size_t f = 0; f < loop.poses.size(); ++f) {
    std::vector<float> p(3 * s.size());
    if (motion)
      cine::apply_cluster_poses_offset(s.size(), s.positions.data(), s.rotations.data(), m.clustering.label.data(),
                                       loop.poses[f].data(), motion->offset[f].data(), p.data(), rot.data());
    else
      cine::apply_cluster_poses(s.size(), s.positions.data(), s.rotations.data(), m.clustering.label.data(),
                                loop.poses[f].data(), p.data(), rot.data());
    out.push_back(std::move(p));
  }
  return out;
}

double rms(const std::vector<std::vector<float>>& frames) {
  double s = 0;
  size_t n = 0;
  for (const auto& f : frames)
    for (float v : f) s += double(v) * v, ++n;
  return std::sqrt(s / double(std::max<size_t>(1, n)));
}

// RMS over frames and kNN pairs of the pair-vector error against the reference, over the
// reference's RMS change of those vectors (the lab's local error).
double local_error(const cine::SplatScene& s, const std::vector<std::vector<float>>& a,
                   const std::vector<std::vector<float>>& ref) {
  const cine::Graph pairs = cine::knn_graph(s.positions, s.size(), 3, 8);
  double e = 0, motion = 0;
  for (size_t f = 0; f < std::min(a.size(), ref.size()); ++f)
    for (const cine::GraphEdge& g : pairs.edges)
      for (size_t c = 0; c < 3; ++c) {
        const size_t i = 3 * g.a + c, j = 3 * g.b + c;
        const double da = double(a[f][i]) - a[f][j], db = double(ref[f][i]) - ref[f][j];
        const double d0 = double(s.positions[i]) - s.positions[j];
        e += (da - db) * (da - db), motion += (db - d0) * (db - d0);
      }
  return std::sqrt(e / motion);
}

const cine::LoopParams kForward{24, 24.0, cine::LoopMode::forward};

TEST(SecondaryMotion, OffsetsVanishForAUniformFieldOnEqualMasses) {
  cine::SplatScene s = blob_scene(300, 7, {0, 0, 0}, {1, 1, 1});
  for (float& v : s.log_scales) v = -4.f;  // every Gaussian the same mass
  for (auto reading : {cine::CoefficientReading::per_mass, cine::CoefficientReading::absolute}) {
    const cine::ModelInputs in = wind_inputs(0.0, reading);
    const cine::PhysicsModel m = built_model(s, in);
    const cine::LoopTrajectory loop = loop_of(m, kForward);
    const cine::SecondaryMotion motion = motion_of(s, m, kForward, loop);
    ASSERT_EQ(motion.offset.size(), loop.poses.size());
    std::vector<std::vector<float>> moved = positions_of(s, m, loop, nullptr);
    for (auto& f : moved)
      for (size_t i = 0; i < f.size(); ++i) f[i] -= s.positions[i];
    // Every cluster translates alike and every Gaussian feels what its cluster does: nothing left
    // for the layer (the cluster solve's tolerance, 1e-7, is what remains).
    EXPECT_GT(rms(moved), 1e-3);
    EXPECT_LT(rms(motion.offset), 1e-4 * rms(moved));
  }
  // Unequal masses under per_mass: light Gaussians are pushed further (F / (m k)) and the layer moves them.
  const cine::SplatScene varied = blob_scene(300, 7, {0, 0, 0}, {1, 1, 1});
  const cine::PhysicsModel m = built_model(varied, wind_inputs(0.0));
  const cine::LoopTrajectory loop = loop_of(m, kForward);
  const cine::SecondaryMotion motion = motion_of(varied, m, kForward, loop);
  std::vector<std::vector<float>> moved = positions_of(varied, m, loop, nullptr);
  for (auto& f : moved)
    for (size_t i = 0; i < f.size(); ++i) f[i] -= varied.positions[i];
  EXPECT_GT(rms(motion.offset), 0.05 * rms(moved));
}

TEST(SecondaryMotion, FollowsThePerGaussianModelBetweenNeighbours) {
  // Mass scatter (per_mass) and gusts that travel across the clusters, the bottom anchored.
  const cine::SplatScene s = blob_scene(600, 3, {0, 0, 0}, {1, 1, 1});
  cine::ModelInputs in = wind_inputs(0.8);
  cine::AnchorRegion a;
  a.min = {-1, -1, -1};
  a.max = {2, 2, 0.1};
  in.anchors = {a};
  const cine::PhysicsModel m = built_model(s, in);
  cine::ModelInputs ri = in;
  ri.per_gaussian = true;
  ri.physics.sampling = cine::ForceSampling::per_gaussian;
  const cine::PhysicsModel ref_model = built_model(s, ri);
  const cine::LoopTrajectory loop = loop_of(m, kForward), ref = loop_of(ref_model, kForward);
  const cine::SecondaryMotion motion = motion_of(s, m, kForward, loop);
  const auto rigid = positions_of(s, m, loop, nullptr), layered = positions_of(s, m, loop, &motion);
  const auto reference = positions_of(s, ref_model, ref, nullptr);
  const double rigid_local = local_error(s, rigid, reference), layered_local = local_error(s, layered, reference);
  EXPECT_GT(rigid_local, 0.5);                // rigid clusters miss the scatter between neighbours
  EXPECT_LT(layered_local, 0.7 * rigid_local);  // the layer puts much of it back
}

// Converged, the layer is the per-Gaussian model's own implicit step whatever the clusters do: its
// springs are central and linearised where the Gaussians are (a stiff wind bends the blob over its
// anchored base, so clusters turn; springs linearised at rest would read the turn as a stretch),
// and with sub-steps it is that model's sub-stepped run.
TEST(SecondaryMotion, ConvergedItIsThePerGaussianModelAtTheSameStep) {
  const cine::SplatScene s = blob_scene(400, 3, {0, 0, 0}, {1, 1, 1});
  cine::ModelInputs in = wind_inputs(0.8);
  in.fields[0].strength = 0.4;
  cine::AnchorRegion a;
  a.min = {-1, -1, -1};
  a.max = {2, 2, 0.1};
  in.anchors = {a};
  for (int steps : {1, 3}) {
    in.physics.steps_per_frame = 1;
    const cine::PhysicsModel m = built_model(s, in);
    cine::ModelInputs ri = in;
    ri.per_gaussian = true;
    ri.physics.sampling = cine::ForceSampling::per_gaussian;
    ri.physics.steps_per_frame = steps;
    const cine::PhysicsModel ref_model = built_model(s, ri);
    const cine::LoopTrajectory loop = loop_of(m, kForward), ref = loop_of(ref_model, kForward);
    const cine::SecondaryMotion motion = motion_of(s, m, kForward, loop, 100, steps);
    const auto rigid = positions_of(s, m, loop, nullptr), layered = positions_of(s, m, loop, &motion);
    const auto reference = positions_of(s, ref_model, ref, nullptr);
    EXPECT_GT(local_error(s, rigid, reference), 0.5) << steps << " steps";
    EXPECT_LT(local_error(s, layered, reference), 0.01) << steps << " steps";
  }
}

TEST(SecondaryMotion, SameBitsAtOneAndTwoThreads) {
  // Enough Gaussians for several parallel blocks (2048 a block), one step and two sub-steps a frame.
  const cine::SplatScene s = blob_scene(6000, 5, {0, 0, 0}, {1, 1, 1});
  const cine::PhysicsModel m = built_model(s, wind_inputs(0.8));
  const cine::LoopTrajectory loop = loop_of(m, kForward);
  const int before = cine::thread_count();
  for (int steps : {1, 2}) {
    cine::set_thread_count(1);
    const cine::SecondaryMotion one = motion_of(s, m, kForward, loop, 2, steps);
    cine::set_thread_count(2);
    const cine::SecondaryMotion two = motion_of(s, m, kForward, loop, 2, steps);
    ASSERT_EQ(one.offset.size(), two.offset.size());
    for (size_t f = 0; f < one.offset.size(); ++f)
      ASSERT_EQ(0, std::memcmp(one.offset[f].data(), two.offset[f].data(), one.offset[f].size() * sizeof(float)))
          << steps << " steps, frame " << f;
  }
  cine::set_thread_count(before);
}

TEST(SecondaryMotion, PeriodicLoopStaysSeamless) {
  const cine::SplatScene s = blob_scene(400, 9, {0, 0, 0}, {1, 1, 1});
  const cine::PhysicsModel m = built_model(s, wind_inputs(0.8));
  cine::LoopParams lp;
  lp.frames = 24;
  lp.mode = cine::LoopMode::periodic;
  const cine::LoopTrajectory loop = loop_of(m, lp);
  const cine::SecondaryMotion motion = motion_of(s, m, lp, loop);
  ASSERT_EQ(motion.offset.size(), size_t(lp.frames) + 1);
  EXPECT_EQ(motion.offset.front(), motion.offset.back());
  EXPECT_GE(motion.cycles, 2);
  const auto layered = positions_of(s, m, loop, &motion);
  const cine::LoopSeam seam = cine::measure_loop_seam(lp.frames, layered);
  EXPECT_LT(seam.step_ratio, 1.5) << seam.describe();
  EXPECT_LT(seam.accel_ratio, 1.5) << seam.describe();
  EXPECT_GT(rms(motion.offset), 0.0);
}

TEST(SecondaryMotion, PoseUpdateAddsTheOffsets) {
  const cine::SplatScene s = blob_scene(5000, 2, {0, 0, 0}, {1, 1, 1});
  const cine::PhysicsModel m = built_model(s, wind_inputs(0.0));
  const cine::LoopTrajectory loop = loop_of(m, kForward);
  std::vector<float> offsets(3 * s.size());
  for (size_t i = 0; i < offsets.size(); ++i) offsets[i] = 1e-3f * float(i % 7);
  std::vector<float> p(3 * s.size()), q(4 * s.size()), p2(3 * s.size()), q2(4 * s.size());
  cine::apply_cluster_poses(s.size(), s.positions.data(), s.rotations.data(), m.clustering.label.data(),
                            loop.poses.back().data(), p.data(), q.data());
  cine::apply_cluster_poses_offset(s.size(), s.positions.data(), s.rotations.data(), m.clustering.label.data(),
                                   loop.poses.back().data(), offsets.data(), p2.data(), q2.data());
  for (size_t i = 0; i < p.size(); ++i) ASSERT_EQ(p2[i], p[i] + offsets[i]) << i;
  EXPECT_EQ(q, q2);
}

TEST(SecondaryMotion, RejectsBadParametersAndForeignModels) {
  const cine::SplatScene s = blob_scene(50, 1, {0, 0, 0}, {1, 1, 1});
  const cine::PhysicsModel m = built_model(s, wind_inputs(0.0));
  cine::SecondaryParams p;
  p.sweeps = 0;
  EXPECT_FALSE(cine::secondary_fit(s, m, p));
  p.sweeps = 2;
  p.neighbours = 0;
  EXPECT_FALSE(cine::secondary_fit(s, m, p));
  p.neighbours = 8;
  p.steps_per_frame = 0;
  EXPECT_FALSE(cine::secondary_fit(s, m, p));
  EXPECT_FALSE(cine::secondary_fit(blob_scene(10, 1, {0, 0, 0}, {1, 1, 1}), m));
}

}  // namespace
