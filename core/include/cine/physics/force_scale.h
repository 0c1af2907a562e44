#pragma once
// Force scales for the fields an artist adds in the editor (a new wind, spiral, ..., painted
// arrows). Fields are forces per Gaussian (eq. 7's F_ext,i) while the pull to rest on a Gaussian
// is k w (w = its mass m under `coefficients: per_mass`, 1 under `absolute`), so the same force
// deflects a scene by F / (k w): a fixed strength is right for one reading, density and C_k only
// (0.003 per Gaussian, tuned for `absolute` at the paper's C, deflected the per_mass plant ~1,750x
// further and tore it apart). These scales follow the project's reading, coefficients and scene.
#include "cine/physics/sim.h"
#include "cine/scene.h"

namespace cine {

// The mean of eq. 12's masses over the scene's Gaussians at `mass` (rho, lambda).
double mean_gaussian_mass(const SplatScene& scene, const MassParams& mass);

// The pull to rest on a mean Gaussian per unit of displacement: k (absolute) or k m (per_mass).
double pull_per_gaussian(const PhysicsParams& physics, double mean_mass);

// Static deflection (pull to rest alone, the graph springs ignored) that a new field's strength
// aims at, as a fraction of the scene's size: visible, and small enough that clusters do not
// tear apart (the demo plant's own wind deflects its canopy by ~1-5%).
inline constexpr double kNewFieldDeflection = 0.03;
// A painted arrow deflects the scene around it by this fraction of the arrow's length (static):
// a longer arrow pushes further, in proportion, whatever the reading or density.
inline constexpr double kArrowDeflectionPerLength = 0.2;

// Strength (force per Gaussian) of a new field over a scene of size `extent` (its bounds'
// diagonal): kNewFieldDeflection * extent * pull_per_gaussian.
double new_field_strength(const PhysicsParams& physics, double mean_mass, double extent);
// Strength of a new painted field (force per Gaussian per scene unit of arrow):
// kArrowDeflectionPerLength * pull_per_gaussian.
double painted_arrow_strength(const PhysicsParams& physics, double mean_mass);

}  // namespace cine
