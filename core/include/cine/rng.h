#pragma once
// Seeded random numbers mapped by our own code (std distributions differ between library
// versions, so they would break bit-identical results across machines).
#include <cstdint>

namespace cine {

// SplitMix64 finaliser: a good 64-bit mix of one integer (also usable as a stateless hash).
constexpr uint64_t mix64(uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// [0, 1) from the top 53 bits.
constexpr double to_unit_double(uint64_t bits) { return double(bits >> 11) * (1.0 / 9007199254740992.0); }

struct Rng {
  uint64_t state;
  explicit Rng(uint64_t seed) : state(seed) {}
  uint64_t next() { return mix64(state += 0x9e3779b97f4a7c15ull); }
  double uniform() { return to_unit_double(next()); }                       // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
};

}  // namespace cine
