#include "physics/noise_lattice.h"

#include <cmath>

#include "cine/rng.h"

namespace cine {
namespace {

constexpr uint64_t kUniformSalt = 0x5bd1e995ull;
// A different salt from the uniform lattice's: the Gaussian noise is not a transform of its values.
constexpr uint64_t kNormalSalt = 0x27d4eb2f165667c5ull;

// Lattice value in [-1, 1] for integer coordinates, seed and channel.
double lattice(int64_t x, int64_t y, int64_t z, int64_t t, uint64_t seed, int channel) {
  return 2.0 * to_unit_double(lattice_hash(x, y, z, t, seed, kUniformSalt, channel)) - 1.0;
}
// Standard normal lattice value: Box-Muller on a generator seeded by the lattice hash (cine/rng.h),
// so the same (cell, seed, channel) gives the same bits everywhere.
double lattice_normal(int64_t x, int64_t y, int64_t z, int64_t t, uint64_t seed, int channel) {
  return Rng(lattice_hash(x, y, z, t, seed, kNormalSalt, channel)).normal();
}

}  // namespace

uint64_t lattice_hash(int64_t x, int64_t y, int64_t z, int64_t t, uint64_t seed, uint64_t salt, int channel) {
  uint64_t h = mix64(seed ^ salt);
  h = mix64(h ^ uint64_t(x));
  h = mix64(h ^ uint64_t(y));
  h = mix64(h ^ uint64_t(z));
  h = mix64(h ^ uint64_t(t));
  return mix64(h ^ uint64_t(channel));
}

double value_noise(const Eigen::Vector3d& p, double t, uint64_t seed, int channel, bool smooth_time, int64_t cells) {
  const double fx = std::floor(p.x()), fy = std::floor(p.y()), fz = std::floor(p.z()), ft = std::floor(t);
  const int64_t ix = int64_t(fx), iy = int64_t(fy), iz = int64_t(fz), it = int64_t(ft);
  const double ux = fade(p.x() - fx), uy = fade(p.y() - fy), uz = fade(p.z() - fz);
  const double ut = smooth_time ? fade(t - ft) : 0.0;
  double acc_t[2] = {0, 0};
  for (int dt = 0; dt < (smooth_time ? 2 : 1); ++dt) {
    double acc = 0;
    for (int dz = 0; dz < 2; ++dz)
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
          const double w = (dx ? ux : 1 - ux) * (dy ? uy : 1 - uy) * (dz ? uz : 1 - uz);
          acc += w * lattice(ix + dx, iy + dy, iz + dz, wrap_cell(it + dt, cells), seed, channel);
        }
    acc_t[dt] = acc;
  }
  return smooth_time ? (1 - ut) * acc_t[0] + ut * acc_t[1] : acc_t[0];
}

// A plain interpolation would have its variance drop to 1/64 at cell centres; the weights are C2
// and their squared sum is >= 1/64, so the renormalised field stays C2 in space and, if
// `smooth_time`, in time.
double gaussian_noise(const Eigen::Vector3d& p, double t, uint64_t seed, int channel, bool smooth_time, int64_t cells) {
  const double fx = std::floor(p.x()), fy = std::floor(p.y()), fz = std::floor(p.z()), ft = std::floor(t);
  const int64_t ix = int64_t(fx), iy = int64_t(fy), iz = int64_t(fz), it = int64_t(ft);
  const double ux = fade(p.x() - fx), uy = fade(p.y() - fy), uz = fade(p.z() - fz);
  const double ut = smooth_time ? fade(t - ft) : 0.0;
  double acc = 0, w2 = 0;
  for (int dt = 0; dt < (smooth_time ? 2 : 1); ++dt) {
    const double wt = smooth_time ? (dt ? ut : 1 - ut) : 1.0;
    for (int dz = 0; dz < 2; ++dz)
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
          const double w = wt * (dx ? ux : 1 - ux) * (dy ? uy : 1 - uy) * (dz ? uz : 1 - uz);
          acc += w * lattice_normal(ix + dx, iy + dy, iz + dz, wrap_cell(it + dt, cells), seed, channel);
          w2 += w * w;
        }
  }
  return acc / std::sqrt(w2);
}

void NoiseBox::fill(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double t, uint64_t seed, bool gaussian_values,
                    bool smooth_in_time, int64_t cells) {
  gaussian = gaussian_values, smooth_time = smooth_in_time;
  x0 = int64_t(lo.x()), y0 = int64_t(lo.y()), z0 = int64_t(lo.z());
  nx = int(hi.x() - lo.x()) + 2, ny = int(hi.y() - lo.y()) + 2, nz = int(hi.z() - lo.z()) + 2;
  const double ft = std::floor(t);
  it = int64_t(ft);
  ut = smooth_time ? fade(t - ft) : 0.0;
  const int slices = smooth_time ? 2 : 1;
  values.resize(size_t(slices) * nz * ny * nx * 3);
  // lattice_hash's chain (seed, x, y, z, t, channel) shared along the box: each link once.
  const uint64_t h0 = mix64(seed ^ (gaussian ? kNormalSalt : kUniformSalt));
  for (int x = 0; x < nx; ++x) {
    const uint64_t hx = mix64(h0 ^ uint64_t(x0 + x));
    for (int y = 0; y < ny; ++y) {
      const uint64_t hy = mix64(hx ^ uint64_t(y0 + y));
      for (int z = 0; z < nz; ++z) {
        const uint64_t hz = mix64(hy ^ uint64_t(z0 + z));
        for (int s = 0; s < slices; ++s) {
          const uint64_t ht = mix64(hz ^ uint64_t(wrap_cell(it + s, cells)));
          double* v = &values[3 * ((size_t(s * nz + z) * ny + y) * nx + x)];
          for (int c = 0; c < 3; ++c) {
            const uint64_t h = mix64(ht ^ uint64_t(c));
            v[c] = gaussian ? Rng(h).normal() : 2.0 * to_unit_double(h) - 1.0;
          }
        }
      }
    }
  }
}

// The same operations, in the same order, as value_noise / gaussian_noise per channel.
Eigen::Vector3d NoiseBox::eval(const Eigen::Vector3d& q) const {
  const double fx = std::floor(q.x()), fy = std::floor(q.y()), fz = std::floor(q.z());
  const int bx = int(int64_t(fx) - x0), by = int(int64_t(fy) - y0), bz = int(int64_t(fz) - z0);
  const double ux = fade(q.x() - fx), uy = fade(q.y() - fy), uz = fade(q.z() - fz);
  const int slices = smooth_time ? 2 : 1;
  double acc_t[2][3] = {}, w2 = 0;
  for (int s = 0; s < slices; ++s) {
    const double wt = smooth_time ? (s ? ut : 1 - ut) : 1.0;
    for (int dz = 0; dz < 2; ++dz)
      for (int dy = 0; dy < 2; ++dy) {
        const double* row = &values[3 * ((size_t(s * nz + bz + dz) * ny + by + dy) * nx + bx)];
        for (int dx = 0; dx < 2; ++dx) {
          const double* v = row + 3 * dx;
          if (gaussian) {
            const double w = wt * (dx ? ux : 1 - ux) * (dy ? uy : 1 - uy) * (dz ? uz : 1 - uz);
            for (int c = 0; c < 3; ++c) acc_t[0][c] += w * v[c];
            w2 += w * w;
          } else {
            const double w = (dx ? ux : 1 - ux) * (dy ? uy : 1 - uy) * (dz ? uz : 1 - uz);
            for (int c = 0; c < 3; ++c) acc_t[s][c] += w * v[c];
          }
        }
      }
  }
  Eigen::Vector3d out;
  for (int c = 0; c < 3; ++c) {
    if (gaussian) out[c] = acc_t[0][c] / std::sqrt(w2);
    else out[c] = smooth_time ? (1 - ut) * acc_t[0][c] + ut * acc_t[1][c] : acc_t[0][c];
  }
  return out;
}

}  // namespace cine
