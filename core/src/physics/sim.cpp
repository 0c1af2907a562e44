#include "cine/physics/sim.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cine/parallel.h"
#include "cine/physics/adaptive_clustering.h"
#include "cine/physics/force_sums.h"
#include "cine/physics/model_estimate.h"
#include "cine/physics/sim_stages.h"

namespace cine {
namespace {

using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

// vee of the antisymmetric part: for M = sum a b^T, returns sum a x b.
Vec3d cross_sum(const Mat3& M) { return Vec3d(M(1, 2) - M(2, 1), M(2, 0) - M(0, 2), M(0, 1) - M(1, 0)); }

// Rodrigues' rotation by the rotation vector theta (angle |theta| about theta / |theta|), as a
// unit quaternion; the series keeps it exact for tiny angles.
Quat rotation_from_vector(const Vec3d& theta) {
  const double a = theta.norm();
  const double half = 0.5 * a;
  const double s = a > 1e-8 ? std::sin(half) / a : 0.5 - a * a / 48.0;
  return Quat(std::cos(half), s * theta.x(), s * theta.y(), s * theta.z());
}

// Inverse of an inertia tensor; a rank-deficient one (a collinear or single-point cluster without
// its Gaussians' own inertia) gets the pseudo-inverse on its eigen-decomposition, so angular
// momentum about an axis with no inertia gives no rotation (instead of one amplified ~1e9 times).
Mat3 safe_inverse(const Mat3& I) {
  const double tr = I.trace();
  if (tr > 0 && I.determinant() > 1e-9 * tr * tr * tr) return I.inverse();
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(I);
  const Vec3d lambda = eig.eigenvalues();
  const double cutoff = 1e-9 * std::max(0.0, lambda.maxCoeff());
  Vec3d inv = Vec3d::Zero();
  for (int a = 0; a < 3; ++a)
    if (lambda[a] > cutoff) inv[a] = 1.0 / lambda[a];
  return eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
}

struct Coefficients {
  double k_rest, zeta_rest;
};
Coefficients coefficients(const PhysicsModel& m) {
  return {m.params.rest_elastic ? m.k : 0.0, m.params.rest_damping ? m.zeta : 0.0};
}

double field_time(const SimState& s, const StepOptions& o) { return o.field_time_offset + o.field_time_scale * s.time; }

std::string fmt(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

}  // namespace

std::vector<uint32_t> moving_clusters(const PhysicsModel& m, const SimState& s) {
  std::vector<uint32_t> list;
  for (size_t k = 0; k < m.cluster_count(); ++k)
    if (s.active[k] && !m.pinned[k]) list.push_back(uint32_t(k));
  return list;
}

ClusterEval evaluate_cluster(const PhysicsModel& m, const SimState& s, size_t k, double t_field) {
  const Coefficients c = coefficients(m);
  ClusterEval e;
  const Vec3d x = s.position[k], v = s.velocity[k];
  e.R = s.rotation[k].toRotationMatrix();
  e.Iw = e.R * m.bodies.inertia[k] * e.R.transpose();
  e.omega = safe_inverse(e.Iw) * s.angular_momentum[k];
  const RestSums rs = rest_sums(m, k);
  const double n = rs.n;
  const Vec3d Rs = e.R * rs.s;
  const Mat3& S = rs.S;
  e.J = e.R * (S.trace() * Mat3::Identity() - S) * e.R.transpose();
  // External: per-Gaussian forces summed (eq. 14) and their torque about the centre (eq. 19).
  e.f_ext.setZero();
  e.tau_ext.setZero();
  if (!m.fields.empty()) {
    const ForceTorque ft = external_sum(m, k, x, e.R, t_field, sum_mode(m, s, k));
    e.f_ext = ft.force;
    e.tau_ext = ft.torque;
  }
  // Pull to rest, eq. 9 summed over the members of the rigid cluster (closed form).
  const Vec3d dx = x - m.bodies.com[k];
  e.f_rest_el = -c.k_rest * (n * dx + Rs - rs.s);
  e.tau_rest_el = -c.k_rest * Rs.cross(dx) + c.k_rest * cross_sum(e.R * S);
  // Damping, eq. 10 summed: member velocity v + omega x r.
  e.f_rest_damp_lin = -c.zeta_rest * n * v;
  e.f_rest_damp_rot = -c.zeta_rest * e.omega.cross(Rs);
  e.tau_rest_damp_lin = -c.zeta_rest * Rs.cross(v);
  e.tau_rest_damp_rot = -c.zeta_rest * (e.J * e.omega);
  // Springs along the cluster graph: central forces at the centres, so they add no torque.
  e.f_graph_el.setZero();
  e.f_graph_damp.setZero();
  for (uint32_t j = m.graph.incident_start[k]; j < m.graph.incident_start[k + 1]; ++j) {
    const uint32_t ei = m.graph.incident[j];
    const GraphEdge& edge = m.graph.edges[ei];
    const uint32_t o = other_end(edge, k);
    const Vec3d d = x - s.position[o];
    const double len = d.norm();
    if (!(len > 0)) continue;
    const Vec3d dir = d / len;
    e.f_graph_el += -m.edge_k[ei] * (len - edge.rest_length) * dir;
    e.f_graph_damp += -m.edge_zeta[ei] * (v - s.velocity[o]).dot(dir) * dir;
  }
  return e;
}

const char* integrator_name(Integrator i) {
  switch (i) {
    case Integrator::explicit_euler: return "explicit_euler";
    case Integrator::semi_implicit_euler: return "semi_implicit_euler";
    case Integrator::implicit_euler: return "implicit_euler";
  }
  return "?";
}

namespace {
// min(1/dt^2, 1/dt) of eq. 24 at the coefficients' Delta t.
double eq24_scale(const PhysicsParams& p) {
  const double d = p.coefficient_dt > 0 ? p.coefficient_dt : p.dt;
  return std::min(1.0 / (d * d), 1.0 / d);
}
}  // namespace

double PhysicsParams::k() const { return stiffness >= 0 ? stiffness : C_k * eq24_scale(*this); }
double PhysicsParams::zeta() const { return damping >= 0 ? damping : C_zeta * eq24_scale(*this); }

bool AnchorRegion::contains(const Vec3d& p) const {
  if (shape == Shape::sphere) return (p - center).norm() <= radius;
  return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
}

Result<PhysicsModel> build_physics_model(const SplatScene& scene, const ModelInputs& inputs) {
  if (auto st = check_physics_params(inputs.physics); !st) return st.error();
  if (auto st = check_graph_params(inputs.graph); !st) return st.error();
  if (auto st = check_cluster_params(inputs.clustering); !st) return st.error();
  ModelInputs in = inputs;
  ModelSizing sizing;
  std::vector<float> strain = inputs.adaptive_strain;
  const bool automatic = !in.per_gaussian && in.clustering.voxel_size < 0;
  if (automatic || (!in.per_gaussian && in.clustering.adaptive && strain.empty())) {
    auto pilot = make_model_pilot(scene, in);
    if (!pilot) return pilot.error();
    sizing.pilot_seconds = pilot->seconds;
    if (automatic) {
      auto choice = choose_auto_model(scene, in, *pilot);
      if (!choice) return choice.error();
      sizing.automatic = true;
      sizing.voxel_size = choice->chosen.voxel_size;
      sizing.steps_per_frame = choice->chosen.steps;
      sizing.estimated_error = choice->chosen.estimate.total();
      sizing.tolerance = in.clustering.auto_tolerance;
      in.clustering.voxel_size = choice->chosen.voxel_size;
      in.per_gaussian = choice->chosen.per_gaussian;
      in.physics.steps_per_frame = choice->chosen.steps;
    }
    if (in.clustering.adaptive && !in.per_gaussian && strain.empty()) strain = spread_pilot_strain(scene, *pilot);
  }
  PhysicsModel m;
  m.sizing = sizing;
  m.params = in.physics;
  const size_t n = scene.size();
  m.gaussian_count = n;
  const std::vector<double> masses = gaussian_masses(scene, in.physics.mass);
  m.anchored.assign(n, 0);
  if (!in.anchors.empty())
    parallel_for(n, 16384, [&](size_t b, size_t e) {
      for (size_t i = b; i < e; ++i) {
        const Vec3d p = scene.position(i).cast<double>();
        for (const auto& a : in.anchors)
          if (a.contains(p)) { m.anchored[i] = 1; break; }
      }
    });
  if (auto st = check_anchor_mask(in.anchor_mask, n); !st) return st.error();
  mark_anchored(in.anchor_mask, m.anchored);
  if (in.per_gaussian) {
    m.clustering = singleton_clustering(n);
  } else {
    auto c = cluster_gaussians(scene, in.clustering, &m.anchored);
    if (!c) return c.error();
    if (in.clustering.adaptive) {
      if (strain.size() != n) return fail("clustering adaptive: expected ", n, " strain values, found ", strain.size());
      for (size_t i = 0; i < n; ++i)
        if (m.anchored[i]) strain[i] = 0;  // never moves: the coarsest level, whatever its moving neighbours do
      c = adaptive_clustering(scene, in.clustering, &m.anchored, strain, size_t(c->cluster_count));
      if (!c) return c.error();
    }
    m.clustering = std::move(*c);
  }
  m.bodies = cluster_bodies(scene, masses, m.clustering, in.physics.mass.confidence, in.physics.own_inertia);
  const size_t K = m.bodies.size();
  if (in.graph.mode == GraphMode::global && K > 4000)
    return fail("graph mode global: expected at most 4000 clusters (all pairs), found ", K,
                "; use mode knn or a larger voxel_size");
  m.graph = cluster_graph(m.bodies, in.graph.k, in.graph.mode);
  m.pinned.assign(K, 0);
  for (size_t k = 0; k < K; ++k)
    if (m.clustering.size_of(int(k)) > 0 && m.anchored[m.clustering.members[m.clustering.member_start[k]]]) m.pinned[k] = 1;
  for (size_t j = 0; j < in.pinned_clusters.size(); ++j) {
    const int id = in.pinned_clusters[j];
    if (id < 0 || size_t(id) >= K)
      return fail("pinned_clusters/", j, ": expected a cluster id in [0, ", K, "), found ", id);
    m.pinned[size_t(id)] = 1;
  }
  auto fields = compile_fields(in.fields);
  if (!fields) return fields.error();
  m.fields = std::move(*fields);
  m.influenced.assign(K, 0);
  for (size_t k = 0; k < K; ++k) m.influenced[k] = m.fields.touches(m.bodies.com[k], m.bodies.radius[k]) ? 1 : 0;
  // Sigma points: 6 points at mean +- sqrt(3 lambda_a) v_a of the member offsets, weight n/6 each,
  // reproduce the offsets' count, sum and second moments, hence force and torque of any field
  // that is linear across the cluster.
  m.sample_offset.resize(6 * K);
  m.sample_weight.resize(K);
  for (size_t k = 0; k < K; ++k) {
    const double cnt = m.bodies.count[k];
    const Vec3d mean = m.bodies.offset_sum[k] / cnt;
    const Mat3 C = m.bodies.offset_moment[k] / cnt - mean * mean.transpose();
    Eigen::SelfAdjointEigenSolver<Mat3> eig(C);
    for (int a = 0; a < 3; ++a) {
      const Vec3d d = std::sqrt(3.0 * std::max(0.0, eig.eigenvalues()[a])) * eig.eigenvectors().col(a);
      m.sample_offset[6 * k + 2 * a] = mean + d;
      m.sample_offset[6 * k + 2 * a + 1] = mean - d;
    }
    m.sample_weight[k] = cnt / 6.0;
  }
  m.rest_offset.resize(3 * n);
  parallel_for(n, 16384, [&](size_t b, size_t e) {
    for (size_t i = b; i < e; ++i) {
      const Vec3d r = scene.position(i).cast<double>() - m.bodies.com[m.clustering.label[i]];
      for (int a = 0; a < 3; ++a) m.rest_offset[3 * i + a] = float(r[a]);
    }
  });
  // Scene size for bounds: the centres' box, but never less than the largest cluster (one Gaussian).
  double largest = 0;
  for (size_t k = 0; k < K; ++k) largest = std::max(largest, 2.0 * m.bodies.radius[k]);
  m.extent = std::max({1e-6, double(scene.bounds().size().norm()), largest});
  set_coefficient_terms(m);
  mark_nonlinear_clusters(m);
  return m;
}

RestSums rest_sums(const PhysicsModel& m, size_t k) {
  if (m.params.coefficients == CoefficientReading::per_mass)
    return {m.bodies.mass[k], m.bodies.mass_offset_sum[k], m.bodies.mass_offset_moment[k]};
  return {m.bodies.count[k], m.bodies.offset_sum[k], m.bodies.offset_moment[k]};
}

void set_coefficient_terms(PhysicsModel& m) {
  const PhysicsParams& p = m.params;
  m.k = p.k();
  m.zeta = p.zeta();
  m.h = p.h();
  m.edge_k.resize(m.graph.edges.size());
  m.edge_zeta.resize(m.graph.edges.size());
  for (size_t e = 0; e < m.graph.edges.size(); ++e) {
    const double share = 0.5 * (rest_sums(m, m.graph.edges[e].a).n + rest_sums(m, m.graph.edges[e].b).n);
    m.edge_k[e] = p.graph_elastic ? p.graph_scale * m.k * share : 0.0;
    m.edge_zeta[e] = p.graph_damping ? p.graph_scale * m.zeta * share : 0.0;
  }
  const Coefficients c = coefficients(m);
  double es = 0;
  for (size_t k = 0; k < m.cluster_count(); ++k)
    es += 0.5 * (c.k_rest * rest_sums(m, k).n * m.extent * m.extent +
                 m.bodies.mass[k] * (m.extent / p.dt) * (m.extent / p.dt));
  m.energy_scale = std::max(es, 1e-300);
}

SimState rest_state(const PhysicsModel& m) {
  const size_t K = m.cluster_count();
  SimState s;
  s.position = m.bodies.com;
  s.velocity.assign(K, Vec3d::Zero());
  s.rotation.assign(K, Quat::Identity());
  s.angular_momentum.assign(K, Vec3d::Zero());
  s.active.assign(K, 0);
  for (size_t k = 0; k < K; ++k) s.active[k] = !m.pinned[k] && (!m.params.active_set || m.influenced[k]);
  return s;
}

Eigen::Matrix3d world_inertia(const PhysicsModel& m, const Eigen::Quaterniond& q, size_t k) {
  const Mat3 R = q.toRotationMatrix();
  return R * m.bodies.inertia[k] * R.transpose();
}

Vec3d angular_velocity(const PhysicsModel& m, const SimState& s, size_t k) {
  return safe_inverse(world_inertia(m, s.rotation[k], k)) * s.angular_momentum[k];
}

namespace {
// Kinetic energy of cluster k plus the potential of its pull to rest (summed exactly over its
// Gaussians through the cluster's offset sums).
double cluster_energy(const PhysicsModel& m, const SimState& s, double k_rest, size_t k) {
  const Vec3d w = angular_velocity(m, s, k);
  double e = 0.5 * m.bodies.mass[k] * s.velocity[k].squaredNorm() + 0.5 * w.dot(s.angular_momentum[k]);
  if (k_rest > 0) {
    const Mat3 D = s.rotation[k].toRotationMatrix() - Mat3::Identity();
    const Vec3d dx = s.position[k] - m.bodies.com[k];
    const RestSums rs = rest_sums(m, k);
    e += 0.5 * k_rest * (rs.n * dx.squaredNorm() + 2.0 * dx.dot(D * rs.s) + (D * rs.S * D.transpose()).trace());
  }
  return e;
}

// Potential energy of graph spring ei.
double edge_energy(const PhysicsModel& m, const SimState& s, size_t ei) {
  const GraphEdge& edge = m.graph.edges[ei];
  const double len = (s.position[edge.a] - s.position[edge.b]).norm();
  return 0.5 * m.edge_k[ei] * (len - edge.rest_length) * (len - edge.rest_length);
}
}  // namespace

double total_energy(const PhysicsModel& m, const SimState& s) {
  const Coefficients c = coefficients(m);
  double e = 0;
  for (size_t k = 0; k < m.cluster_count(); ++k) e += cluster_energy(m, s, c.k_rest, k);
  for (size_t ei = 0; ei < m.graph.edges.size(); ++ei) e += edge_energy(m, s, ei);
  return e;
}

namespace {
// total_energy restricted to what can be non-zero: frozen and pinned clusters sit at rest, so only
// the moving clusters and the edges touching them contribute (the same value, at the cost of the
// active set only).
double moving_energy(const PhysicsModel& m, const SimState& s, const std::vector<uint32_t>& moving) {
  const Coefficients c = coefficients(m);
  double e = 0;
  for (uint32_t k : moving) {
    e += cluster_energy(m, s, c.k_rest, k);
    for (uint32_t q = m.graph.incident_start[k]; q < m.graph.incident_start[k + 1]; ++q) {
      const uint32_t ei = m.graph.incident[q];
      const GraphEdge& edge = m.graph.edges[ei];
      const uint32_t o = other_end(edge, k);
      const bool other_moving = s.active[o] && !m.pinned[o];
      if (other_moving && o < k) continue;  // counted from its other end
      e += edge_energy(m, s, ei);
    }
  }
  return e;
}
}  // namespace

ClusterForces cluster_forces(const PhysicsModel& m, const SimState& s, const StepOptions& opts) {
  const size_t K = m.cluster_count();
  ClusterForces f;
  f.external.assign(K, Vec3d::Zero());
  f.internal_rest = f.internal_graph = f.torque_external = f.torque_internal = f.external;
  const double t = field_time(s, opts);
  for (size_t k = 0; k < K; ++k) {
    const ClusterEval e = evaluate_cluster(m, s, k, t);
    f.external[k] = e.f_ext;
    f.internal_rest[k] = e.f_rest_el + e.f_rest_damp_lin + e.f_rest_damp_rot;
    f.internal_graph[k] = e.f_graph_el + e.f_graph_damp;
    f.torque_external[k] = e.tau_ext;
    if (m.params.restore_orientation)
      f.torque_internal[k] = e.tau_rest_el + e.tau_rest_damp_lin + e.tau_rest_damp_rot;
  }
  return f;
}

Eigen::Matrix2d amplification_matrix(Integrator integ, double wh, double gh) {
  // State (x, u = h v); one step of x'' = -w^2 x - g x'.
  const double w2 = wh * wh;
  Eigen::Matrix2d A;
  switch (integ) {
    case Integrator::explicit_euler:  // x' = x + u, u' = u - w2 x - g u
      A << 1, 1, -w2, 1 - gh;
      break;
    case Integrator::semi_implicit_euler:  // u' = u - w2 x - g u, x' = x + u'
      A << 1 - w2, 1 - gh, -w2, 1 - gh;
      break;
    case Integrator::implicit_euler: {  // (1 + g + w2) u' = u - w2 x, x' = x + u'
      const double d = 1.0 + gh + w2;
      A << 1 - w2 / d, 1 / d, -w2 / d, 1 / d;
      break;
    }
  }
  return A;
}

double amplification_radius(Integrator integ, double wh, double gh) {
  const Eigen::Matrix2d A = amplification_matrix(integ, wh, gh);
  // Eigenvalues of a real 2x2: t/2 +- sqrt(t^2/4 - det).
  const double t = A.trace(), det = A.determinant(), disc = 0.25 * t * t - det;
  if (disc >= 0) {
    const double r = std::sqrt(disc);
    return std::max(std::abs(0.5 * t + r), std::abs(0.5 * t - r));
  }
  return std::sqrt(std::max(0.0, det));  // complex pair: |lambda|^2 = det
}

StabilityReport stability_report(const PhysicsModel& m) {
  StabilityReport r;
  const Coefficients c = coefficients(m);
  const double h = m.h;
  const Integrator rank_by = m.params.integrator == Integrator::implicit_euler ? Integrator::explicit_euler : m.params.integrator;
  double worst = -1;
  for (size_t k = 0; k < m.cluster_count(); ++k) {
    if (m.pinned[k]) continue;
    const double n = rest_sums(m, k).n, M = m.bodies.mass[k];
    double ke = 0, ze = 0;
    for (uint32_t j = m.graph.incident_start[k]; j < m.graph.incident_start[k + 1]; ++j)
      ke += m.edge_k[m.graph.incident[j]], ze += m.edge_zeta[m.graph.incident[j]];
    // The stiffest mode (neighbours moving the other way) and the pull to rest alone.
    const double modes[2][2] = {{(c.k_rest * n + 2 * ke) / M, (c.zeta_rest * n + 2 * ze) / M},
                                {c.k_rest * n / M, c.zeta_rest * n / M}};
    for (const auto& mode : modes) {
      const double wh = std::sqrt(mode[0]) * h, gh = mode[1] * h;
      const double radius = amplification_radius(rank_by, wh, gh);
      if (radius > worst) {
        worst = radius;
        r.worst_cluster = k;
        r.omega2_h = mode[0] * h;
        r.gamma = mode[1];
        r.omega_h = wh;
      }
    }
  }
  r.explicit_radius = amplification_radius(Integrator::explicit_euler, r.omega_h, r.gamma * h);
  r.semi_implicit_radius = amplification_radius(Integrator::semi_implicit_euler, r.omega_h, r.gamma * h);
  r.implicit_radius = amplification_radius(Integrator::implicit_euler, r.omega_h, r.gamma * h);
  r.explicit_stable = r.explicit_radius <= 1.0 + 1e-12;
  r.semi_implicit_stable = r.semi_implicit_radius <= 1.0 + 1e-12;
  return r;
}

std::string StabilityReport::describe() const {
  return "cluster " + std::to_string(worst_cluster) + ": omega^2 h = " + fmt(omega2_h) + ", gamma = " + fmt(gamma) +
         ", omega h = " + fmt(omega_h) + "; spectral radius of one step: explicit Euler " + fmt(explicit_radius) +
         ", semi-implicit " + fmt(semi_implicit_radius) + ", implicit " + fmt(implicit_radius) + " (stable <= 1)";
}

std::vector<ClusterEval> evaluate_moving(const PhysicsModel& m, const SimState& s, const std::vector<uint32_t>& moving,
                                         double t_field) {
  std::vector<ClusterEval> ev(moving.size());
  parallel_for(moving.size(), 32, [&](size_t b, size_t e) {
    for (size_t j = b; j < e; ++j) ev[j] = evaluate_cluster(m, s, moving[j], t_field);
  });
  return ev;
}

void solve_translation_implicit(const PhysicsModel& m, const SimState& s, const std::vector<uint32_t>& moving,
                                const std::vector<ClusterEval>& ev, SimState& out) {
  // The matrix is kept as 3x3 blocks (one per moving cluster, one per graph edge between moving
  // clusters), K the PSD part of the spring Jacobian; sums run in a fixed order, so the result
  // is the same at any thread count.
  const size_t K = m.cluster_count();
  const double h = m.h;
  const Coefficients c = coefficients(m);
  std::vector<int> row(K, -1);
  for (size_t j = 0; j < moving.size(); ++j) row[moving[j]] = int(j);
  const int N = int(moving.size());
  std::vector<Mat3> diag(N), diag_inv(N);
  struct OffBlock { int i, j; Mat3 B; };  // A(i, j) = A(j, i) = -B
  std::vector<OffBlock> off;
  std::vector<Vec3d> rhs(N), v(N);
  for (int j = 0; j < N; ++j) {
    const size_t k = moving[j];
    const ClusterEval& e = ev[j];
    const double n = rest_sums(m, k).n, M = m.bodies.mass[k];
    Mat3 d = (M + h * c.zeta_rest * n + h * h * c.k_rest * n) * Mat3::Identity();
    for (uint32_t q = m.graph.incident_start[k]; q < m.graph.incident_start[k + 1]; ++q) {
      const uint32_t ei = m.graph.incident[q];
      const GraphEdge& edge = m.graph.edges[ei];
      const uint32_t o = other_end(edge, k);
      const Vec3d dd = s.position[k] - s.position[o];
      const double len = dd.norm();
      if (!(len > 0)) continue;
      const Vec3d dir = dd / len;
      const Mat3 P = dir * dir.transpose();
      const Mat3 Ke = m.edge_k[ei] * (P + std::max(0.0, 1.0 - edge.rest_length / len) * (Mat3::Identity() - P));
      const Mat3 B = h * m.edge_zeta[ei] * P + h * h * Ke;
      d += B;
      if (row[o] > j) off.push_back({j, row[o], B});  // each edge once
    }
    diag[j] = d;
    diag_inv[j] = d.inverse();
    rhs[j] = M * s.velocity[k] + h * (e.f_ext + e.f_rest_el + e.f_graph_el + e.f_rest_damp_rot);
    // Warm start: the velocity changes smoothly, so last step's change is a good guess.
    v[j] = s.velocity_change.size() == K ? Vec3d(s.velocity[k] + s.velocity_change[k]) : s.velocity[k];
  }
  auto apply_A = [&](const std::vector<Vec3d>& x, std::vector<Vec3d>& y) {
    for (int j = 0; j < N; ++j) y[j] = diag[j] * x[j];
    for (const OffBlock& b : off) {
      y[b.i] -= b.B * x[b.j];
      y[b.j] -= b.B * x[b.i];
    }
  };
  auto dot = [&](const std::vector<Vec3d>& a, const std::vector<Vec3d>& b) {
    double acc = 0;
    for (int j = 0; j < N; ++j) acc += a[j].dot(b[j]);
    return acc;
  };
  std::vector<Vec3d> r(N), z(N), p(N), Ap(N);
  apply_A(v, Ap);
  for (int j = 0; j < N; ++j) r[j] = rhs[j] - Ap[j], z[j] = diag_inv[j] * r[j], p[j] = z[j];
  const double rhs_norm2 = std::max(dot(rhs, rhs), 1e-300);
  double rz = dot(r, z), rr = dot(r, r);
  for (int it = 0; it < std::max(50, 3 * N) && rr > 1e-14 * rhs_norm2; ++it) {
    apply_A(p, Ap);
    const double pAp = dot(p, Ap);
    if (!(pAp > 0)) break;
    const double alpha = rz / pAp;
    // One pass for the update, the preconditioner and both dot products (each summed in index
    // order, as separate passes would: the same bits, a third of the memory traffic).
    double rz2 = 0, rr2 = 0;
    for (int j = 0; j < N; ++j) {
      v[j] += alpha * p[j], r[j] -= alpha * Ap[j];
      z[j] = diag_inv[j] * r[j];
      rz2 += r[j].dot(z[j]);
      rr2 += r[j].dot(r[j]);
    }
    const double beta = rz2 / rz;
    rz = rz2, rr = rr2;
    for (int j = 0; j < N; ++j) p[j] = z[j] + beta * p[j];
  }
  out.velocity_change.resize(K, Vec3d::Zero());
  for (int j = 0; j < N; ++j) {
    const size_t k = moving[j];
    out.velocity_change[k] = v[j] - s.velocity[k];
    out.velocity[k] = v[j];
    out.position[k] = s.position[k] + h * out.velocity[k];
  }
}

void solve_rotation_implicit(const PhysicsModel& m, const SimState& s, const std::vector<uint32_t>& moving,
                             const std::vector<ClusterEval>& ev, SimState& out) {
  const double h = m.h;
  const Coefficients c = coefficients(m);
  const bool restore = m.params.restore_orientation;
  parallel_for(moving.size(), 64, [&](size_t b, size_t e2) {
    for (size_t j = b; j < e2; ++j) {
      const size_t k = moving[j];
      const ClusterEval& e = ev[j];
      Mat3 A3 = e.Iw;
      Vec3d rhs3 = s.angular_momentum[k] + h * e.tau_ext;
      if (restore) {
        A3 += (h * c.zeta_rest + h * h * c.k_rest) * e.J;
        rhs3 += h * (e.tau_rest_el - c.zeta_rest * (e.R * rest_sums(m, k).s).cross(out.velocity[k]));
      }
      const Vec3d w = safe_inverse(A3) * rhs3;
      out.angular_momentum[k] = e.Iw * w;
      out.rotation[k] = (rotation_from_vector(h * w) * s.rotation[k]).normalized();
    }
  });
}

void integrate_explicit(const PhysicsModel& m, const SimState& s, const std::vector<uint32_t>& moving,
                        const std::vector<ClusterEval>& ev, SimState& out) {
  const double h = m.h;
  const bool restore = m.params.restore_orientation;
  const Integrator integ = m.params.integrator;
  parallel_for(moving.size(), 64, [&](size_t b, size_t e2) {
    for (size_t j = b; j < e2; ++j) {
      const size_t k = moving[j];
      const ClusterEval& e = ev[j];
      const Vec3d F = e.f_ext + e.f_rest_el + e.f_rest_damp_lin + e.f_rest_damp_rot + e.f_graph_el + e.f_graph_damp;
      Vec3d tau = e.tau_ext;
      if (restore) tau += e.tau_rest_el + e.tau_rest_damp_lin + e.tau_rest_damp_rot;
      const double M = m.bodies.mass[k];
      out.velocity[k] = s.velocity[k] + (h / M) * F;
      out.angular_momentum[k] = s.angular_momentum[k] + h * tau;
      if (integ == Integrator::explicit_euler) {
        out.position[k] = s.position[k] + h * s.velocity[k];
        out.rotation[k] = (rotation_from_vector(h * e.omega) * s.rotation[k]).normalized();
      } else {
        out.position[k] = s.position[k] + h * out.velocity[k];
        const Vec3d w = safe_inverse(e.Iw) * out.angular_momentum[k];
        out.rotation[k] = (rotation_from_vector(h * w) * s.rotation[k]).normalized();
      }
    }
  });
}

Status check_step(const PhysicsModel& m, const SimState& out, const std::vector<uint32_t>& moving) {
  const Integrator integ = m.params.integrator;
  for (uint32_t k : moving) {
    if (!out.position[k].allFinite() || !out.velocity[k].allFinite() || !out.angular_momentum[k].allFinite() ||
        !out.rotation[k].coeffs().allFinite()) {
      const StabilityReport r = stability_report(m);
      return fail("simulation diverged at step ", out.step, " (t = ", fmt(out.time), " s): cluster ", k,
                  " has a non-finite state with the ", integrator_name(integ), " integrator; ", r.describe(),
                  "; lower C_k / C_zeta, raise density or steps_per_frame, or use implicit_euler");
    }
  }
  const double energy = moving_energy(m, out, moving);
  const double bound = m.params.energy_bound * m.energy_scale;
  if (!(energy <= bound)) {
    const StabilityReport r = stability_report(m);
    const char* blame = integ == Integrator::explicit_euler
                            ? (r.omega2_h > r.gamma ? "stiffness C_k (too stiff for its damping C_zeta)" : "damping C_zeta (too high)")
                            : (integ == Integrator::semi_implicit_euler ? "stiffness C_k (omega h >= 2)" : "the external force strength");
    return fail("simulation diverged at step ", out.step, " (t = ", fmt(out.time), " s): total energy ", fmt(energy),
                " exceeds the runaway bound ", fmt(bound), " (energy_bound ", fmt(m.params.energy_bound),
                " x the energy of moving every cluster by the scene extent) with the ", integrator_name(integ),
                " integrator at h = ", fmt(m.h), "; parameter to blame: ", blame, "; ", r.describe(),
                "; lower C_k / C_zeta, raise density or steps_per_frame, or use implicit_euler");
  }
  return ok_status();
}

void wake_neighbours(const PhysicsModel& m, const std::vector<uint32_t>& moving, SimState& out) {
  const Coefficients c = coefficients(m);
  std::vector<Vec3d> pull(m.cluster_count(), Vec3d::Zero());
  std::vector<uint32_t> touched;
  for (uint32_t k : moving)
    for (uint32_t q = m.graph.incident_start[k]; q < m.graph.incident_start[k + 1]; ++q) {
      const uint32_t ei = m.graph.incident[q];
      const GraphEdge& edge = m.graph.edges[ei];
      const uint32_t o = other_end(edge, k);
      if (out.active[o] || m.pinned[o]) continue;
      const Vec3d d = out.position[o] - out.position[k];
      const double len = d.norm();
      if (!(len > 0)) continue;
      const Vec3d dir = d / len;
      if (pull[o].isZero(0.0)) touched.push_back(o);
      pull[o] += -m.edge_k[ei] * (len - edge.rest_length) * dir - m.edge_zeta[ei] * (-out.velocity[k]).dot(dir) * dir;
    }
  for (uint32_t o : touched) {
    double stiff = c.k_rest * rest_sums(m, o).n;
    for (uint32_t q = m.graph.incident_start[o]; q < m.graph.incident_start[o + 1]; ++q) stiff += m.edge_k[m.graph.incident[q]];
    const double disp = stiff > 0 ? pull[o].norm() / stiff : (pull[o].norm() > 0 ? 1e300 : 0.0);
    if (disp > m.params.wake_threshold * m.extent) out.active[o] = 1;
  }
}

Result<SimState> step(const PhysicsModel& m, const SimState& s, const StepOptions& opts) {
  const std::vector<uint32_t> moving = moving_clusters(m, s);
  SimState out = s;
  // The force sums of clusters that moved far from their last check, checked at s's pose (which
  // out still holds): s with the new checks is what the forces see.
  const double t_field = field_time(s, opts);
  recheck_sums_in_motion(m, moving, t_field, out);
  const std::vector<ClusterEval> ev = evaluate_moving(m, out, moving, t_field);
  out.step = s.step + 1;
  out.time = double(out.step) * m.h;
  if (m.params.integrator == Integrator::implicit_euler && !moving.empty()) {
    solve_translation_implicit(m, s, moving, ev, out);
    solve_rotation_implicit(m, s, moving, ev, out);
  } else {
    integrate_explicit(m, s, moving, ev, out);
  }
  // The guard leaves the input state the last good one.
  if (auto st = check_step(m, out, moving); !st) return st.error();
  if (m.params.active_set) wake_neighbours(m, moving, out);
  return out;
}

RunResult run_frames(const PhysicsModel& m, const SimState& start, int frames, const StepOptions& opts,
                     const Progress& progress, const std::atomic<bool>* cancel) {
  RunResult r;
  r.states.reserve(size_t(frames) + 1);
  r.states.push_back(start);
  SimState cur = start;
  for (int f = 1; f <= frames; ++f) {
    if (cancel && cancel->load(std::memory_order_relaxed)) {
      r.ok = false;
      r.message = "cancelled";
      r.last_good = std::move(cur);
      return r;
    }
    for (int sub = 0; sub < m.params.steps_per_frame; ++sub) {
      auto next = step(m, cur, opts);
      if (!next) {
        r.ok = false;
        r.message = next.message();
        r.last_good = std::move(cur);
        return r;
      }
      cur = std::move(*next);
    }
    r.states.push_back(cur);
    if (progress) progress(f, frames);
  }
  r.last_good = std::move(cur);
  return r;
}

}  // namespace cine
