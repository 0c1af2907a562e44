#pragma once
// The default scene: a procedural potted plant (terracotta pot, soil, a trunk with branches and
// twigs, ~1,300 thin leaves of 60 flat Gaussians each), ~100k Gaussians, SH degree 0 with soft
// lighting baked into the colours. z is up, metres: the pot stands on z = 0 and the crown reaches
// about z = 0.8. Deterministic: the same seed gives the same bits (our own RNG, see rng.h).
#include <cstdint>

#include "cine/scene.h"

namespace cine {

SplatScene make_demo_plant(uint32_t seed = 1);

// `count` plants (seeds 1..count) on a grid of 5 per row, 0.32 m apart: a large scene with the
// plant's structure, for benchmarks (10 plants ~ 1M Gaussians).
SplatScene make_demo_plant_grid(int count);

}  // namespace cine
