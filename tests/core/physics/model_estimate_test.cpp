// clustering.voxel_size "auto" and clustering.adaptive (cine/physics/model_estimate.h,
// cine/physics/adaptive_clustering.h): the estimate's parts behave as the integrator and the
// clusters say, "auto" meets its tolerance against the per-Gaussian small-step reference, and the
// adaptive clusters are finer where the motion strains at the uniform count.
#include <gtest/gtest.h>

#include <cmath>

#include "cine/physics/adaptive_clustering.h"
#include "cine/physics/loop.h"
#include "cine/physics/model_estimate.h"
#include "cine/physics/pose_update.h"
#include "physics_scenes.h"

namespace {

using cine::test::blob_scene;

// A slab held along x < 0.15, in a gusty wind travelling across it: the free end bends.
cine::ModelInputs cantilever_inputs() {
  cine::ModelInputs in;
  in.clustering.voxel_size = 0.2;
  cine::FieldSpec f;
  f.type = cine::FieldType::wind;
  f.direction = Eigen::Vector3d(0, 0, 1);
  f.strength = 0.02;
  f.gust = 0.8;
  f.gust_frequency = 0.5;
  f.gust_wavelength = 0.5;
  in.fields = {f};
  cine::AnchorRegion hold;
  hold.min = Eigen::Vector3d(-1, -1, -1);
  hold.max = Eigen::Vector3d(0.15, 2, 2);
  in.anchors = {hold};
  return in;
}

const cine::SplatScene& slab() {
  static const cine::SplatScene s = blob_scene(1500, 5, {0, 0, 0}, {1.5f, 0.4f, 0.1f});
  return s;
}

// RMS position error of model a (posed rigidly) against model b over 48 forward frames, over b's RMS motion.
double measured_error(const cine::PhysicsModel& a, const cine::PhysicsModel& b) {
  const cine::LoopParams forward{48, 24.0, cine::LoopMode::forward};
  auto ta = cine::simulate_loop(a, forward), tb = cine::simulate_loop(b, forward);
  EXPECT_TRUE(ta && tb);
  const cine::SplatScene& s = slab();
  const size_t n = s.size();
  std::vector<float> pa(3 * n), pb(3 * n), q(4 * n);
  double err = 0, motion = 0;
  for (size_t f = 0; f < tb->poses.size(); ++f) {
    cine::apply_cluster_poses_reference(n, s.positions.data(), s.rotations.data(), a.clustering.label.data(),
                                        ta->poses[f].data(), pa.data(), q.data());
    cine::apply_cluster_poses_reference(n, s.positions.data(), s.rotations.data(), b.clustering.label.data(),
                                        tb->poses[f].data(), pb.data(), q.data());
    for (size_t i = 0; i < 3 * n; ++i) {
      err += double(pa[i] - pb[i]) * (pa[i] - pb[i]);
      motion += double(pb[i] - s.positions[i]) * (pb[i] - s.positions[i]);
    }
  }
  return std::sqrt(err / motion);
}

TEST(ModelEstimate, TimePartFallsWithTheStepAndResolutionPartGrowsWithTheVoxel) {
  const cine::ModelInputs in = cantilever_inputs();
  auto pilot = cine::make_model_pilot(slab(), in);
  ASSERT_TRUE(pilot) << pilot.message();
  EXPECT_GT(pilot->motion, 0);
  EXPECT_GT(pilot->time_error, 0);
  cine::ModelInputs coarse = in, fine = in;
  coarse.clustering.voxel_size = 0.4;
  fine.clustering.voxel_size = 0.1;
  auto ec = cine::estimate_error(*pilot, coarse, 1), ef = cine::estimate_error(*pilot, fine, 2);
  ASSERT_TRUE(ec && ef);
  EXPECT_GT(ec->resolution, ef->resolution);
  // First order against the reference's 10 sub-steps: E(s) ~ 1/s - 1/10.
  EXPECT_NEAR(ef->time / ec->time, (1.0 / 2 - 0.1) / (1.0 - 0.1), 1e-12);
  EXPECT_EQ(cine::time_error_at(*pilot, 10), 0.0);
  EXPECT_NEAR(ec->total(), std::hypot(ec->resolution, ec->time), 1e-15);
  cine::ModelInputs per = in;
  per.per_gaussian = true;
  auto ep = cine::estimate_error(*pilot, per, 1);
  ASSERT_TRUE(ep);
  EXPECT_EQ(ep->resolution, 0.0);
}

TEST(ModelEstimate, AutoMeetsItsToleranceAgainstThePerGaussianReference) {
  cine::ModelInputs in = cantilever_inputs();
  cine::ModelInputs ref_in = in;
  ref_in.per_gaussian = true;
  ref_in.physics.steps_per_frame = 10;
  auto ref = cine::build_physics_model(slab(), ref_in);
  ASSERT_TRUE(ref) << ref.message();
  size_t previous_cost = 0;
  for (double tol : {0.2, 0.08}) {
    in.clustering.voxel_size = -1;  // "auto"
    in.clustering.auto_tolerance = tol;
    auto m = cine::build_physics_model(slab(), in);
    ASSERT_TRUE(m) << m.message();
    ASSERT_TRUE(m->sizing.automatic);
    EXPECT_GE(m->sizing.steps_per_frame, 1);
    EXPECT_EQ(m->params.steps_per_frame, m->sizing.steps_per_frame);
    EXPECT_LE(m->sizing.estimated_error, tol);
    EXPECT_LE(measured_error(*m, *ref), tol) << "tolerance " << tol << ": " << m->cluster_count() << " clusters, "
                                             << m->sizing.steps_per_frame << " sub-steps";
    const size_t cost = m->cluster_count() * size_t(m->sizing.steps_per_frame);
    EXPECT_GE(cost, previous_cost) << "a tighter tolerance never picks a cheaper model";
    previous_cost = cost;
  }
}

TEST(ModelEstimate, AutoChoosesTheCheapestCandidateUnderTheBound) {
  const cine::ModelInputs in = cantilever_inputs();
  auto pilot = cine::make_model_pilot(slab(), in);
  ASSERT_TRUE(pilot);
  cine::EstimateParams ep;
  auto choice = cine::choose_auto_model(slab(), in, *pilot, ep);
  ASSERT_TRUE(choice) << choice.message();
  ASSERT_GE(choice->candidates.size(), 3u);
  EXPECT_TRUE(choice->candidates.back().per_gaussian);
  for (const auto& c : choice->candidates) {
    if (c.steps == 0) continue;
    EXPECT_LE(c.estimate.total(), ep.margin * in.clustering.auto_tolerance * (1 + 1e-9));
    EXPECT_GE(c.cost, choice->chosen.cost);
  }
}

TEST(AdaptiveClustering, FinerWhereTheMotionStrainsAtTheUniformCount) {
  cine::ModelInputs in = cantilever_inputs();
  in.clustering.voxel_size = 0.15;
  // Both readings of the coefficients: per_mass (the default) and absolute give the slab different
  // strain fields, hence different level maps, and the count must balance under each.
  for (cine::CoefficientReading reading : {cine::CoefficientReading::per_mass, cine::CoefficientReading::absolute}) {
    SCOPED_TRACE(reading == cine::CoefficientReading::per_mass ? "per_mass" : "absolute");
    in.physics.coefficients = reading;
    in.clustering.adaptive = false;
    auto uniform = cine::build_physics_model(slab(), in);
    ASSERT_TRUE(uniform);
    in.clustering.adaptive = true;
    auto adaptive = cine::build_physics_model(slab(), in);
    ASSERT_TRUE(adaptive) << adaptive.message();
    const double ku = double(uniform->cluster_count()), ka = double(adaptive->cluster_count());
    EXPECT_NEAR(ka / ku, 1.0, 0.06) << ku << " uniform, " << ka << " adaptive";
    // Where nothing moves (the held end) clusters are coarser than the uniform ones; determinism.
    auto mean_size = [&](const cine::PhysicsModel& m, bool held) {
      double members = 0, clusters = 0;
      for (size_t k = 0; k < m.cluster_count(); ++k)
        if (bool(m.pinned[k]) == held) members += double(m.clustering.size_of(int(k))), clusters += 1;
      return members / std::max(1.0, clusters);
    };
    EXPECT_GT(mean_size(*adaptive, true), mean_size(*uniform, true));
    auto again = cine::build_physics_model(slab(), in);
    ASSERT_TRUE(again);
    EXPECT_EQ(again->clustering.label, adaptive->clustering.label);
  }
  // A strain of the wrong length is an error naming it.
  in.adaptive_strain = {1.f, 2.f};
  auto bad = cine::build_physics_model(slab(), in);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.message().find("adaptive"), std::string::npos) << bad.message();
}

}  // namespace
