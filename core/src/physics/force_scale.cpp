#include "cine/physics/force_scale.h"

#include "cine/physics/mass.h"

namespace cine {

double mean_gaussian_mass(const SplatScene& scene, const MassParams& mass) {
  if (scene.size() == 0) return 0.0;
  double sum = 0;
  for (double m : gaussian_masses(scene, mass)) sum += m;
  return sum / double(scene.size());
}

double pull_per_gaussian(const PhysicsParams& physics, double mean_mass) {
  return physics.k() * (physics.coefficients == CoefficientReading::per_mass ? mean_mass : 1.0);
}

double new_field_strength(const PhysicsParams& physics, double mean_mass, double extent) {
  return kNewFieldDeflection * extent * pull_per_gaussian(physics, mean_mass);
}

double painted_arrow_strength(const PhysicsParams& physics, double mean_mass) {
  return kArrowDeflectionPerLength * pull_per_gaussian(physics, mean_mass);
}

}  // namespace cine
