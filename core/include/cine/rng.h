#pragma once
// Seeded random numbers whose outputs are the same on every platform, mapped to numbers by our own
// code (std distributions are implementation-defined and differ between standard libraries, so
// they would break bit-identical results across machines).
#include <cmath>
#include <cstdint>

namespace cine {

// SplitMix64 finaliser: a good 64-bit mix of one integer (also usable as a stateless hash).
constexpr uint64_t mix64(uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// The SplitMix64 generator step: returns the next value and advances state.
inline uint64_t splitmix64(uint64_t& state) {
  const uint64_t out = mix64(state);
  state += 0x9e3779b97f4a7c15ull;
  return out;
}

// [0, 1) from the top 53 bits.
constexpr double to_unit_double(uint64_t bits) { return double(bits >> 11) * (1.0 / 9007199254740992.0); }

// SplitMix64 as a double generator (physics: noise fields, MLP initialisation; reconstruction:
// initial points, view order). The state is one integer, so checkpoints can save and restore it.
class Rng {
 public:
  explicit Rng(uint64_t seed = 1) : state_(seed) {}
  uint64_t next() { return splitmix64(state_); }
  double uniform() { return to_unit_double(next()); }                       // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [0, n), n >= 1 (modulo; bias below 2^-40 for our sizes).
  uint64_t below(uint64_t n) { return next() % n; }
  // Standard normal by Box-Muller, one value per call.
  double normal() {
    const double u1 = 1.0 - uniform(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  uint64_t state() const { return state_; }
  void set_state(uint64_t s) { state_ = s; }

 private:
  uint64_t state_;
};

// PCG32 (O'Neill 2014, XSH-RR) seeded through SplitMix64: a fast float generator (procedural scenes).
class Pcg32 {
 public:
  explicit Pcg32(uint64_t seed, uint64_t stream = 0) {
    uint64_t s = seed;
    state_ = splitmix64(s);
    inc_ = (splitmix64(s) ^ stream) | 1u;
    next_u32();
  }
  uint32_t next_u32() {
    const uint64_t old = state_;
    state_ = old * 6364136223846793005ull + inc_;
    const uint32_t xorshifted = uint32_t(((old >> 18u) ^ old) >> 27u);
    const uint32_t rot = uint32_t(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
  }
  // Uniform in [0, 1): the top 24 bits, exactly representable as float.
  float uniform() { return float(next_u32() >> 8) * (1.0f / 16777216.0f); }
  float uniform(float lo, float hi) { return lo + (hi - lo) * uniform(); }
  // Approximately standard normal: sum of 4 uniforms (Irwin-Hall), rescaled; no libm, bounded at
  // +-3.46, which is what procedural jitter wants.
  float normalish() { return (uniform() + uniform() + uniform() + uniform() - 2.0f) * 1.7320508f; }

 private:
  uint64_t state_ = 0, inc_ = 1;
};

}  // namespace cine
