#pragma once
// The fields at many points at one time (a cluster's Gaussians): out[i] = fields.eval(p[i], t),
// the same bits, faster for points in a small box: a noise field's lattice is hashed once per
// corner of the points' cells instead of 16 times per point.
#include <cstddef>

#include "cine/physics/fields.h"

namespace cine {

void eval_fields_at_points(const FieldSet& fields, const Vec3d* p, size_t n, double t, Vec3d* out);

}  // namespace cine
