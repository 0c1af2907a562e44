#include "cine/physics/field_points.h"

#include <algorithm>
#include <cmath>

#include "physics/noise_lattice.h"

namespace cine {
namespace {

// A box of lattice corners costs ~9 hashes per corner to fill (the chain shared along the box),
// a point ~16 x 3 x 6 by itself: the box pays while it has at most this many corners per point.
constexpr size_t kCornersPerPoint = 16;
constexpr size_t kMaxCorners = 1 << 14;

// Adds a noise field's force at the points through a box of its lattice; false (nothing added)
// where the box would cost more than evaluating the points one by one.
bool add_noise_through_box(const CompiledField& cf, const Vec3d* p, size_t n, double t, Vec3d* out) {
  const FieldSpec& s = cf.spec;
  thread_local std::vector<Vec3d> q;
  thread_local std::vector<double> w;
  q.resize(n), w.resize(n);
  Vec3d lo = Vec3d::Constant(INFINITY), hi = Vec3d::Constant(-INFINITY);
  for (size_t i = 0; i < n; ++i) {
    w[i] = s.region.weight(p[i]);
    q[i] = p[i] / s.noise_scale;
    if (w[i] == 0.0) continue;
    const Vec3d f(std::floor(q[i].x()), std::floor(q[i].y()), std::floor(q[i].z()));
    lo = lo.cwiseMin(f), hi = hi.cwiseMax(f);
  }
  if (!(lo.x() <= hi.x())) {  // no point in the region: the field adds +0 everywhere
    for (size_t i = 0; i < n; ++i) out[i] += Vec3d::Zero();
    return true;
  }
  const Vec3d corners = hi - lo + Vec3d::Constant(2);
  const double count = corners.x() * corners.y() * corners.z();
  if (!(count <= double(std::min(kMaxCorners, kCornersPerPoint * n)))) return false;
  thread_local NoiseBox box;
  box.fill(lo, hi, t * s.frequency, s.seed, s.distribution == NoiseDistribution::gaussian, s.temporally_coherent,
           period_cells(s.period, s.frequency));
  for (size_t i = 0; i < n; ++i) {
    if (w[i] == 0.0) out[i] += Vec3d::Zero();
    else out[i] += (s.strength * w[i]) * box.eval(q[i]);
  }
  return true;
}

}  // namespace

void eval_fields_at_points(const FieldSet& set, const Vec3d* p, size_t n, double t, Vec3d* out) {
  for (size_t i = 0; i < n; ++i) out[i].setZero();
  for (const CompiledField& field : set.fields) {
    if (field.spec.type == FieldType::noise && add_noise_through_box(field, p, n, t, out)) continue;
    for (size_t i = 0; i < n; ++i) out[i] += field.eval(p[i], t);
  }
}

}  // namespace cine
