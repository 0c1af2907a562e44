#pragma once
// The noise fields' lattices (paper §4.3): value noise (uniform lattice values) and Gaussian noise
// (normal lattice values, renormalised interpolation), per point or over a box of lattice cells
// hashed once (NoiseBox: a cluster's Gaussians share a few cells, so summing a cluster per Gaussian
// hashes each corner once instead of 16 times per point). Both give the same bits.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <vector>

namespace cine {

inline double fade(double x) { return x * x * x * (x * (x * 6.0 - 15.0) + 10.0); }  // quintic, C2

// Hash of a lattice cell (x, y, z, t), the seed and a channel; `salt` keeps the lattices of
// different noise kinds independent.
uint64_t lattice_hash(int64_t x, int64_t y, int64_t z, int64_t t, uint64_t seed, uint64_t salt, int channel);
// Lattice time index wrapped to [0, cells) when cells > 0 (a lattice that repeats in time).
inline int64_t wrap_cell(int64_t t, int64_t cells) {
  if (cells <= 0) return t;
  const int64_t r = t % cells;
  return r < 0 ? r + cells : r;
}
// The number of temporal lattice cells in one period of a field at `frequency` (0: no wrap).
inline int64_t period_cells(double period, double frequency) {
  return period > 0 ? int64_t(std::llround(period * frequency)) : 0;
}

// Value noise, zero mean (lattice values symmetric in [-1, 1]), smooth in space and, if
// `smooth_time`, in time; else constant within each unit time interval. The time lattice wraps
// after `cells` cells when cells > 0. Lattice coordinates (p and t in cells).
double value_noise(const Eigen::Vector3d& p, double t, uint64_t seed, int channel, bool smooth_time, int64_t cells);
// Gaussian noise: the same quintic-weighted interpolation of i.i.d. N(0, 1) lattice values as
// value_noise, divided by sqrt(sum of squared weights), so the value at every point and time is
// exactly N(0, 1).
double gaussian_noise(const Eigen::Vector3d& p, double t, uint64_t seed, int channel, bool smooth_time, int64_t cells);

// The lattice values of channels 0-2 on the corners of a box of cells at the (one or two) time
// cells of time t: eval(q) is the three channels' value_noise (or gaussian_noise) at q, bit for bit,
// for q inside the box.
struct NoiseBox {
  bool gaussian = false, smooth_time = true;
  int64_t x0 = 0, y0 = 0, z0 = 0, it = 0;
  int nx = 0, ny = 0, nz = 0;  // corners per axis
  double ut = 0;               // the time weight
  std::vector<double> values;  // ((slice * nz + z) * ny + y) * nx + x, 3 channels each
  // Corners for the cells [lo, hi] (floors of the points' coordinates) at time t.
  void fill(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double t, uint64_t seed, bool gaussian_values,
            bool smooth_in_time, int64_t cells);
  Eigen::Vector3d eval(const Eigen::Vector3d& q) const;
};

}  // namespace cine
