// The editor's force scales (cine/physics/force_scale.h): a new field's strength deflects the scene
// by kNewFieldDeflection of its size, and a painted arrow's by kArrowDeflectionPerLength of its
// length, under either coefficient reading and at any density (a fixed strength, the editor's old
// 0.003, is right for one of them only: it deflected the per_mass plant ~1,750x further).
#include "cine/physics/force_scale.h"

#include <gtest/gtest.h>

#include "cine/physics/mass.h"
#include "physics_scenes.h"

namespace {

using cine::Vec3d;

// The static deflection of a scene under a uniform wind of `strength`, simulated to rest (one
// cluster: the pull to rest alone holds it).
double simulated_deflection(const cine::SplatScene& scene, const cine::PhysicsParams& physics, double strength) {
  cine::ModelInputs in;
  in.physics = physics;
  in.clustering.voxel_size = 10.0;  // one cluster
  in.clustering.min_cluster_size = 1;
  cine::FieldSpec wind;
  wind.type = cine::FieldType::wind;
  wind.strength = strength;
  in.fields = {wind};
  auto m = cine::build_physics_model(scene, in);
  EXPECT_TRUE(m) << m.message();
  if (!m) return 0;
  EXPECT_EQ(m->cluster_count(), 1u);
  auto run = cine::run_frames(*m, cine::rest_state(*m), 300);
  EXPECT_TRUE(run.ok) << run.message;
  return (run.states.back().position[0] - m->bodies.com[0]).x();
}

TEST(ForceScale, ANewFieldDeflectsTheSceneByAFewPercentOfItsSizeInEitherReadingAndDensity) {
  const auto scene = cine::test::blob_scene(200, 5, {0, 0, 0}, {0.4f, 0.3f, 0.6f}, -4.f);
  const double extent = Vec3d(0.4, 0.3, 0.6).norm();
  std::vector<double> strengths;
  for (auto reading : {cine::CoefficientReading::absolute, cine::CoefficientReading::per_mass})
    for (double density : {1000.0, 10000.0}) {
      cine::PhysicsParams p;
      p.coefficients = reading;
      p.mass.density = density;
      p.C_k = 0.5, p.C_zeta = 0.3;
      const double mean_mass = cine::mean_gaussian_mass(scene, p.mass);
      const double strength = cine::new_field_strength(p, mean_mass, extent);
      strengths.push_back(strength);
      const double dx = simulated_deflection(scene, p, strength);
      // Exact for per_mass (the cluster's pull is k sum m); absolute: the pull is k n, up to the
      // small torque of a uniform force about a mass-weighted centre.
      EXPECT_NEAR(dx / extent, cine::kNewFieldDeflection, 0.02 * cine::kNewFieldDeflection)
          << (reading == cine::CoefficientReading::per_mass ? "per_mass" : "absolute") << " rho " << density;
      // A painted arrow of length L: the same rule per unit length.
      const double arrow = 0.1;
      const double da = simulated_deflection(scene, p, cine::painted_arrow_strength(p, mean_mass) * arrow);
      EXPECT_NEAR(da / arrow, cine::kArrowDeflectionPerLength, 0.02 * cine::kArrowDeflectionPerLength);
    }
  // The strengths differ where the pull does: by the mean mass between the readings and by the
  // density under per_mass; absolute does not depend on rho.
  EXPECT_DOUBLE_EQ(strengths[0], strengths[1]);
  EXPECT_NEAR(strengths[3] / strengths[2], 10.0, 1e-9);
  const double m1000 = cine::mean_gaussian_mass(scene, cine::MassParams{});
  EXPECT_NEAR(strengths[2] / strengths[0], m1000, 1e-9 * m1000);
  EXPECT_NE(m1000, 1.0);
}

TEST(ForceScale, TheMeanMassIsEq12sMeanAndThePullFollowsTheReading) {
  const auto scene = cine::test::blob_scene(50, 2, {0, 0, 0}, {1, 1, 1}, -3.f);
  cine::MassParams mass;
  const auto masses = cine::gaussian_masses(scene, mass);
  double sum = 0;
  for (double m : masses) sum += m;
  EXPECT_NEAR(cine::mean_gaussian_mass(scene, mass), sum / 50, 1e-12 * sum);
  EXPECT_EQ(cine::mean_gaussian_mass(cine::SplatScene{}, mass), 0.0);
  cine::PhysicsParams p;  // the paper's C at dt 0.1: k = 0.1
  EXPECT_EQ(p.coefficients, cine::CoefficientReading::per_mass);  // the default reading
  EXPECT_NEAR(cine::pull_per_gaussian(p, 2e-3), 0.1 * 2e-3, 1e-15);
  p.coefficients = cine::CoefficientReading::absolute;
  EXPECT_NEAR(cine::pull_per_gaussian(p, 2e-3), 0.1, 1e-15);
}

}  // namespace
