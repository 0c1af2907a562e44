#include "cine/physics/fields.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "cine/rng.h"
#include "physics/noise_lattice.h"

namespace cine {
namespace {

constexpr int kBakeResolutions[] = {20, 28, 40};
// Of the largest arrow force. The fields test's net: 9.1% at 20^3, 4.4% at 28^3, 2.4% at 40^3;
// each step up costs ~3x the net evaluations of the one before (a painted field compiles ~3x slower).
constexpr double kBakeTolerance = 0.05;

double smoothstep01(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

// lattice(0, 0, 0, t, seed, channel) in two parts: the hash up to the time coordinate depends
// only on the seed (computed once per field), the rest per call. The same bits as lattice().
uint64_t lattice_prefix_xyz0(uint64_t seed) {
  uint64_t h = mix64(seed ^ 0x5bd1e995ull);
  for (int a = 0; a < 3; ++a) h = mix64(h ^ uint64_t(0));
  return h;
}
double lattice_t(uint64_t prefix, int64_t t, int channel) {
  const uint64_t h = mix64(mix64(prefix ^ uint64_t(t)) ^ uint64_t(channel));
  return 2.0 * to_unit_double(h) - 1.0;
}

double value_noise_1d_prefixed(double t, uint64_t prefix, int64_t cells) {
  const double ft = std::floor(t);
  const int64_t it = int64_t(ft);
  const double u = fade(t - ft);
  return (1 - u) * lattice_t(prefix, wrap_cell(it, cells), 7) + u * lattice_t(prefix, wrap_cell(it + 1, cells), 7);
}

Vec3d safe_normalized(const Vec3d& v) {
  const double n = v.norm();
  return n > 0 ? Vec3d(v / n) : Vec3d::Zero();
}

Eigen::VectorXd encode(const Vec3d& u) {
  Eigen::VectorXd x(Mlp::input);
  int k = 0;
  for (int a = 0; a < 3; ++a) x[k++] = u[a];
  for (int l = 0; l < Mlp::octaves; ++l) {
    const double f = std::ldexp(std::numbers::pi, l);
    for (int a = 0; a < 3; ++a) x[k++] = std::sin(f * u[a]);
    for (int a = 0; a < 3; ++a) x[k++] = std::cos(f * u[a]);
  }
  return x;
}

Vec3d raw_field(const CompiledField& cf, const Vec3d& p, double t, bool baked) {
  const FieldSpec& s = cf.spec;
  switch (s.type) {
    case FieldType::wind: {
      const Vec3d d = cf.derived ? cf.unit_direction : safe_normalized(s.direction);
      double g = 0;
      if (s.gust > 0) {
        const double along = s.gust_wavelength > 0 ? p.dot(d) / s.gust_wavelength : 0.0;
        const uint64_t prefix = cf.derived ? cf.gust_hash : lattice_prefix_xyz0(s.seed);
        g = s.gust * value_noise_1d_prefixed(t * s.gust_frequency - along, prefix, period_cells(s.period, s.gust_frequency));
      }
      double shear = 1.0;
      if (s.shear != 0) {
        const double h = p.dot(cf.derived ? cf.unit_up : safe_normalized(s.up));
        shear = std::max(0.0, 1.0 + s.shear * (h - s.shear_height));
      }
      return d * (shear * (1.0 + g));
    }
    case FieldType::spiral: {
      const Vec3d a = safe_normalized(s.axis);
      const Vec3d r = p - s.center;
      const Vec3d perp = r - r.dot(a) * a;
      const double dist = perp.norm();
      Vec3d f = s.axial * a;
      if (dist > 1e-12) f += s.tangential * a.cross(perp) / dist + s.radial * perp / dist;
      return f;
    }
    case FieldType::oscillatory: {
      const Vec3d d = safe_normalized(s.direction);
      const double along = s.wavelength > 0 ? p.dot(d) / s.wavelength : 0.0;
      return d * std::sin(2 * std::numbers::pi * (s.frequency * t - along) + s.phase);
    }
    case FieldType::noise: {
      const Vec3d q = p / s.noise_scale;
      const double tt = t * s.frequency;
      const int64_t cells = period_cells(s.period, s.frequency);
      if (s.distribution == NoiseDistribution::gaussian)
        return Vec3d(gaussian_noise(q, tt, s.seed, 0, s.temporally_coherent, cells),
                     gaussian_noise(q, tt, s.seed, 1, s.temporally_coherent, cells),
                     gaussian_noise(q, tt, s.seed, 2, s.temporally_coherent, cells));
      return Vec3d(value_noise(q, tt, s.seed, 0, s.temporally_coherent, cells),
                   value_noise(q, tt, s.seed, 1, s.temporally_coherent, cells),
                   value_noise(q, tt, s.seed, 2, s.temporally_coherent, cells));
    }
    case FieldType::painted: {
      if (s.fit == PaintedFit::rbf) {
        Vec3d f = Vec3d::Zero();
        const double inv = 1.0 / (cf.rbf_width * cf.rbf_width);
        for (size_t j = 0; j < s.arrows.size(); ++j)
          f += cf.rbf_weights[j] * std::exp(-(p - s.arrows[j].position).squaredNorm() * inv);
        return f;
      }
      if (!baked || cf.grid_res == 0) return cf.mlp->eval(p);
      // Trilinear in the baked grid, clamped to its box.
      const int R = cf.grid_res;
      double u[3];
      int i0[3];
      for (int a = 0; a < 3; ++a) {
        const double c = std::clamp((p[a] - cf.grid_min[a]) / cf.grid_cell[a], 0.0, double(R - 1));
        i0[a] = std::min(int(c), R - 2);
        u[a] = c - i0[a];
      }
      Vec3d f = Vec3d::Zero();
      for (int dz = 0; dz < 2; ++dz)
        for (int dy = 0; dy < 2; ++dy)
          for (int dx = 0; dx < 2; ++dx) {
            const double w = (dx ? u[0] : 1 - u[0]) * (dy ? u[1] : 1 - u[1]) * (dz ? u[2] : 1 - u[2]);
            f += w * cf.grid[(size_t(i0[2] + dz) * R + (i0[1] + dy)) * R + (i0[0] + dx)];
          }
      return f;
    }
  }
  return Vec3d::Zero();
}

}  // namespace

const char* field_type_name(FieldType t) {
  switch (t) {
    case FieldType::wind: return "wind";
    case FieldType::spiral: return "spiral";
    case FieldType::oscillatory: return "oscillatory";
    case FieldType::noise: return "noise";
    case FieldType::painted: return "painted";
  }
  return "?";
}
const char* painted_fit_name(PaintedFit f) { return f == PaintedFit::mlp ? "mlp" : "rbf"; }
const char* noise_distribution_name(NoiseDistribution d) {
  return d == NoiseDistribution::uniform ? "uniform" : "gaussian";
}

double FieldRegion::weight(const Vec3d& p) const {
  if (global) return 1.0;
  const double d = (p - center).norm();
  if (d <= radius) return 1.0;
  if (falloff <= 0 || d >= radius + falloff) return 0.0;
  return 1.0 - smoothstep01((d - radius) / falloff);
}

bool FieldRegion::touches(const Vec3d& c, double r) const {
  return global || (c - center).norm() < radius + falloff + r;
}

Vec3d Mlp::eval(const Vec3d& p) const {
  const Eigen::VectorXd x = encode((p - in_center) / in_scale);
  const Eigen::VectorXd h1 = (w1 * x + b1).array().tanh();
  const Eigen::VectorXd h2 = (w2 * h1 + b2).array().tanh();
  const Eigen::VectorXd y = w3 * h2 + b3;
  return out_scale * Vec3d(y[0], y[1], y[2]);
}

std::vector<Vec3d> Mlp::eval_batch(const std::vector<Vec3d>& points) const {
  std::vector<Vec3d> out(points.size());
  const size_t chunk = 2048;
  for (size_t b = 0; b < points.size(); b += chunk) {
    const size_t m = std::min(chunk, points.size() - b);
    Eigen::MatrixXd X(input, m);
    for (size_t j = 0; j < m; ++j) X.col(j) = encode((points[b + j] - in_center) / in_scale);
    const Eigen::MatrixXd H1 = ((w1 * X).colwise() + b1).array().tanh();
    const Eigen::MatrixXd H2 = ((w2 * H1).colwise() + b2).array().tanh();
    const Eigen::MatrixXd Y = (w3 * H2).colwise() + b3;
    for (size_t j = 0; j < m; ++j) out[b + j] = out_scale * Vec3d(Y(0, j), Y(1, j), Y(2, j));
  }
  return out;
}

double fit_mlp(const std::vector<Arrow>& arrows, int iterations, uint64_t seed, Mlp& net, const std::atomic<bool>* cancel) {
  const int m = int(arrows.size());
  // Normalise inputs to about [-1, 1] and outputs to unit scale.
  Vec3d lo = arrows[0].position, hi = lo;
  double fmax = 0;
  for (const auto& a : arrows) lo = lo.cwiseMin(a.position), hi = hi.cwiseMax(a.position), fmax = std::max(fmax, a.force.norm());
  net.in_center = 0.5 * (lo + hi);
  net.in_scale = std::max(1e-6, 0.5 * (hi - lo).maxCoeff() * 1.25);
  net.out_scale = fmax > 0 ? fmax : 1.0;
  Eigen::MatrixXd X(Mlp::input, m), T(3, m);
  for (int j = 0; j < m; ++j) {
    X.col(j) = encode((arrows[j].position - net.in_center) / net.in_scale);
    T.col(j) = arrows[j].force / net.out_scale;
  }
  // Xavier-uniform initialisation from our own seeded generator.
  Rng rng(seed);
  auto init = [&](Eigen::MatrixXd& w, int rows, int cols) {
    w.resize(rows, cols);
    const double a = std::sqrt(6.0 / (rows + cols));
    for (int c = 0; c < cols; ++c)
      for (int r = 0; r < rows; ++r) w(r, c) = rng.uniform(-a, a);
  };
  init(net.w1, Mlp::hidden1, Mlp::input);
  init(net.w2, Mlp::hidden2, Mlp::hidden1);
  init(net.w3, 3, Mlp::hidden2);
  net.b1 = Eigen::VectorXd::Zero(Mlp::hidden1);
  net.b2 = Eigen::VectorXd::Zero(Mlp::hidden2);
  net.b3 = Eigen::VectorXd::Zero(3);
  // Plain full-batch Adam.
  struct Moments { Eigen::MatrixXd m, v; };
  auto zeros_like = [](const Eigen::MatrixXd& a) { return Moments{Eigen::MatrixXd::Zero(a.rows(), a.cols()), Eigen::MatrixXd::Zero(a.rows(), a.cols())}; };
  Eigen::MatrixXd B1 = net.b1, B2 = net.b2, B3 = net.b3;  // biases as column matrices
  Moments mw1 = zeros_like(net.w1), mw2 = zeros_like(net.w2), mw3 = zeros_like(net.w3);
  Moments mb1 = zeros_like(B1), mb2 = zeros_like(B2), mb3 = zeros_like(B3);
  const double lr = 3e-3, beta1 = 0.9, beta2 = 0.999, eps = 1e-8;
  double loss = 0;
  auto adam = [&](Eigen::MatrixXd& w, Moments& mo, const Eigen::MatrixXd& g, int step) {
    mo.m = beta1 * mo.m + (1 - beta1) * g;
    mo.v = beta2 * mo.v + (1 - beta2) * g.cwiseProduct(g);
    const double c1 = 1 - std::pow(beta1, step), c2 = 1 - std::pow(beta2, step);
    w.array() -= lr * (mo.m.array() / c1) / ((mo.v.array() / c2).sqrt() + eps);
  };
  for (int it = 1; it <= iterations + 1; ++it) {
    const Eigen::MatrixXd H1 = ((net.w1 * X).colwise() + B1.col(0)).array().tanh();
    const Eigen::MatrixXd H2 = ((net.w2 * H1).colwise() + B2.col(0)).array().tanh();
    const Eigen::MatrixXd Y = (net.w3 * H2).colwise() + B3.col(0);
    const Eigen::MatrixXd E = Y - T;
    loss = E.squaredNorm() / (3.0 * m);
    if (it > iterations) break;
    if (cancel && cancel->load(std::memory_order_relaxed)) return -1.0;
    const Eigen::MatrixXd dY = E * (2.0 / (3.0 * m));
    const Eigen::MatrixXd gW3 = dY * H2.transpose();
    const Eigen::MatrixXd gB3 = dY.rowwise().sum();
    const Eigen::MatrixXd dZ2 = (net.w3.transpose() * dY).cwiseProduct((1.0 - H2.array().square()).matrix());
    const Eigen::MatrixXd gW2 = dZ2 * H1.transpose();
    const Eigen::MatrixXd gB2 = dZ2.rowwise().sum();
    const Eigen::MatrixXd dZ1 = (net.w2.transpose() * dZ2).cwiseProduct((1.0 - H1.array().square()).matrix());
    const Eigen::MatrixXd gW1 = dZ1 * X.transpose();
    const Eigen::MatrixXd gB1 = dZ1.rowwise().sum();
    adam(net.w3, mw3, gW3, it), adam(B3, mb3, gB3, it);
    adam(net.w2, mw2, gW2, it), adam(B2, mb2, gB2, it);
    adam(net.w1, mw1, gW1, it), adam(B1, mb1, gB1, it);
  }
  net.b1 = B1.col(0), net.b2 = B2.col(0), net.b3 = B3.col(0);
  return loss;
}

Vec3d CompiledField::eval(const Vec3d& p, double t) const {
  const double w = spec.region.weight(p);
  if (w == 0.0) return Vec3d::Zero();
  return (spec.strength * w) * raw_field(*this, p, t, true);
}

Vec3d CompiledField::eval_unbaked(const Vec3d& p, double t) const {
  const double w = spec.region.weight(p);
  if (w == 0.0) return Vec3d::Zero();
  return (spec.strength * w) * raw_field(*this, p, t, false);
}

Vec3d FieldSet::eval(const Vec3d& p, double t) const {
  Vec3d f = Vec3d::Zero();
  for (const auto& field : fields) f += field.eval(p, t);
  return f;
}

bool FieldSet::touches(const Vec3d& c, double r) const {
  for (const auto& field : fields)
    if (field.spec.region.touches(c, r)) return true;
  return false;
}

namespace {
// The frequencies of a field that its time dependence has (name, value), for the periodic loop.
std::vector<std::pair<const char*, double*>> time_frequencies(FieldSpec& s) {
  switch (s.type) {
    case FieldType::wind:
      if (s.gust > 0) return {{"gust_frequency", &s.gust_frequency}};
      return {};
    case FieldType::oscillatory:
    case FieldType::noise: return {{"frequency", &s.frequency}};
    case FieldType::spiral:
    case FieldType::painted: return {};
  }
  return {};
}
double snapped(double frequency, double period) {
  if (frequency == 0) return 0;
  return std::max(1.0, std::round(frequency * period)) / period;
}
}  // namespace

bool fields_periodic(const FieldSet& set, double period) {
  for (const CompiledField& f : set.fields) {
    FieldSpec s = f.spec;
    if (time_frequencies(s).empty()) continue;
    if (s.period != period) return false;
    for (auto [name, freq] : time_frequencies(s))
      if (*freq != snapped(*freq, period)) return false;
  }
  return true;
}

std::vector<std::string> make_fields_periodic(FieldSet& set, double period) {
  std::vector<std::string> notices;
  for (size_t idx = 0; idx < set.fields.size(); ++idx) {
    FieldSpec& s = set.fields[idx].spec;
    s.period = period;
    for (auto [name, freq] : time_frequencies(s)) {
      const double to = snapped(*freq, period);
      if (to == *freq) continue;
      char b[256];
      std::snprintf(b, sizeof b, "fields/%zu: %s %.4g Hz -> %.4g Hz (%.0f cycles in the %.4g s loop)", idx, name, *freq,
                    to, std::round(to * period), period);
      notices.push_back(b);
      *freq = to;
    }
  }
  return notices;
}

bool painted_fit_equal(const FieldSpec& a, const FieldSpec& b) {
  if (a.type != FieldType::painted || b.type != FieldType::painted || a.fit != b.fit) return false;
  if (a.fit == PaintedFit::mlp ? a.mlp_iterations != b.mlp_iterations || a.seed != b.seed : a.rbf_radius != b.rbf_radius)
    return false;
  const FieldRegion &r = a.region, &q = b.region;
  if (r.global != q.global || (!r.global && (r.center != q.center || r.radius != q.radius || r.falloff != q.falloff)))
    return false;
  return std::equal(a.arrows.begin(), a.arrows.end(), b.arrows.begin(), b.arrows.end(),
                    [](const Arrow& x, const Arrow& y) { return x.position == y.position && x.force == y.force; });
}

namespace {

// The compiled field of `reuse` that was fitted from the same inputs as `s`, or null.
const CompiledField* reusable_fit(const FieldSpec& s, const FieldSet* reuse) {
  if (!reuse || s.type != FieldType::painted) return nullptr;
  for (const CompiledField& c : reuse->fields)
    if (c.fitted_from && painted_fit_equal(s, *c.fitted_from)) return &c;
  return nullptr;
}

}  // namespace

bool needs_fitting(const std::vector<FieldSpec>& specs, const FieldSet* reuse) {
  return std::any_of(specs.begin(), specs.end(),
                     [&](const FieldSpec& s) { return s.type == FieldType::painted && !reusable_fit(s, reuse); });
}

Result<FieldSet> compile_fields(const std::vector<FieldSpec>& specs, const FieldCompileOptions& options) {
  FieldSet set;
  for (size_t idx = 0; idx < specs.size(); ++idx) {
    const FieldSpec& s = specs[idx];
    const std::string at = "fields/" + std::to_string(idx) + "/";
    auto finite3 = [](const Vec3d& v) { return v.allFinite(); };
    if (!(s.strength >= 0) || !std::isfinite(s.strength)) return fail(at, "strength: expected a finite number >= 0, found ", s.strength);
    if (!s.region.global && (!(s.region.radius >= 0) || !(s.region.falloff >= 0) || !finite3(s.region.center)))
      return fail(at, "region: expected radius >= 0, falloff >= 0 and a finite center");
    CompiledField cf;
    cf.spec = s;
    switch (s.type) {
      case FieldType::wind:
      case FieldType::oscillatory:
        if (!finite3(s.direction) || s.direction.norm() == 0) return fail(at, "direction: expected a non-zero vector");
        if (!(s.gust >= 0)) return fail(at, "gust: expected a number >= 0, found ", s.gust);
        if (!(s.wavelength >= 0) || !(s.gust_wavelength >= 0)) return fail(at, "wavelength: expected a number >= 0");
        if (!std::isfinite(s.shear) || !std::isfinite(s.shear_height))
          return fail(at, "shear: expected finite shear and shear_height, found ", s.shear, " and ", s.shear_height);
        if (s.shear != 0 && (!finite3(s.up) || s.up.norm() == 0)) return fail(at, "up: expected a non-zero vector");
        break;
      case FieldType::spiral:
        if (!finite3(s.axis) || s.axis.norm() == 0) return fail(at, "axis: expected a non-zero vector");
        break;
      case FieldType::noise:
        if (!(s.noise_scale > 0)) return fail(at, "noise_scale: expected a number > 0, found ", s.noise_scale);
        if (!(s.frequency >= 0)) return fail(at, "frequency: expected a number >= 0, found ", s.frequency);
        break;
      case FieldType::painted: {
        if (const CompiledField* fitted = reusable_fit(s, options.reuse)) {  // the same inputs: the same fit
          const FieldRegion region = fitted->spec.region;  // (a global region became the arrows' sphere)
          cf = *fitted;
          cf.spec = s;
          cf.spec.region = region;
          break;
        }
        if (s.arrows.empty()) return fail(at, "arrows: expected at least one arrow");
        for (const auto& a : s.arrows)
          if (!finite3(a.position) || !finite3(a.force)) return fail(at, "arrows: expected finite positions and forces");
        // Default region: the arrows' bounding sphere, falling off to 0 over one more radius.
        Vec3d lo = s.arrows[0].position, hi = lo;
        for (const auto& a : s.arrows) lo = lo.cwiseMin(a.position), hi = hi.cwiseMax(a.position);
        const double half_diag = std::max(1e-3, 0.5 * (hi - lo).norm());
        if (s.region.global) {
          cf.spec.region.global = false;
          cf.spec.region.center = 0.5 * (lo + hi);
          cf.spec.region.radius = half_diag;
          cf.spec.region.falloff = half_diag;
        }
        const size_t m = s.arrows.size();
        if (s.fit == PaintedFit::rbf) {
          double width = s.rbf_radius;
          if (!(width > 0)) {
            double mean_nn = 0;
            for (size_t i = 0; i < m; ++i) {
              double best = std::numeric_limits<double>::infinity();
              for (size_t j = 0; j < m; ++j)
                if (j != i) best = std::min(best, (s.arrows[i].position - s.arrows[j].position).norm());
              mean_nn += std::isfinite(best) ? best : half_diag;
            }
            width = 2.0 * mean_nn / double(m);
            if (!(width > 0)) width = half_diag;
          }
          cf.rbf_width = width;
          Eigen::MatrixXd phi(m, m), rhs(m, 3);
          for (size_t i = 0; i < m; ++i) {
            rhs.row(i) = s.arrows[i].force.transpose();
            for (size_t j = 0; j < m; ++j)
              phi(i, j) = std::exp(-(s.arrows[i].position - s.arrows[j].position).squaredNorm() / (width * width));
            phi(i, i) += 1e-9;
          }
          const Eigen::MatrixXd w = phi.ldlt().solve(rhs);
          cf.rbf_weights.resize(m);
          for (size_t i = 0; i < m; ++i) cf.rbf_weights[i] = w.row(i).transpose();
        } else {
          if (s.mlp_iterations < 1 || s.mlp_iterations > 100000)
            return fail(at, "mlp_iterations: expected an integer in [1, 100000], found ", s.mlp_iterations);
          auto net = std::make_shared<Mlp>();
          if (fit_mlp(s.arrows, s.mlp_iterations, s.seed, *net, options.cancel) < 0) return fail(at, "fit cancelled");
          cf.mlp = net;
          // Bake over the arrows' box grown by a quarter of its diagonal (beyond it the grid clamps
          // and the region's falloff takes over): R^3 net evaluations instead of several per cluster
          // and step. R is the smallest of kBakeResolutions whose trilinear values reach the net
          // within kBakeTolerance of the largest arrow force, checked at the arrows and at 512
          // seeded points in the box (the finest one is kept if none does).
          const Vec3d margin = Vec3d::Constant(0.25 * std::max(1e-3, (hi - lo).norm()));
          std::vector<Vec3d> probes;
          for (const auto& a : s.arrows) probes.push_back(a.position);
          Rng probe_rng(s.seed ^ 0x9e3779b97f4a7c15ull);
          for (int i = 0; i < 512; ++i)
            probes.push_back(lo - margin + Vec3d(probe_rng.uniform(0, 1), probe_rng.uniform(0, 1), probe_rng.uniform(0, 1))
                                               .cwiseProduct(hi - lo + 2 * margin));
          // What the simulation samples is the region weight times the field: compare that.
          std::vector<double> probe_weight(probes.size());
          for (size_t i = 0; i < probes.size(); ++i) probe_weight[i] = cf.spec.region.weight(probes[i]);
          const std::vector<Vec3d> exact = net->eval_batch(probes);
          double fmax = 0;
          for (const auto& a : s.arrows) fmax = std::max(fmax, a.force.norm());
          for (int R : kBakeResolutions) {
            if (options.cancel && options.cancel->load(std::memory_order_relaxed)) return fail(at, "fit cancelled");
            cf.grid_res = R;
            cf.grid_min = lo - margin;
            cf.grid_cell = (hi - lo + 2 * margin) / double(R - 1);
            std::vector<Vec3d> nodes(size_t(R) * R * R);
            for (int z = 0; z < R; ++z)
              for (int y = 0; y < R; ++y)
                for (int x = 0; x < R; ++x)
                  nodes[(size_t(z) * R + y) * R + x] = cf.grid_min + cf.grid_cell.cwiseProduct(Vec3d(x, y, z));
            cf.grid = net->eval_batch(nodes);
            double worst = 0;
            for (size_t i = 0; i < probes.size(); ++i)
              worst = std::max(worst, probe_weight[i] * (raw_field(cf, probes[i], 0.0, true) - exact[i]).norm());
            cf.bake_error = fmax > 0 ? worst / fmax : 0.0;
            if (cf.bake_error <= kBakeTolerance) break;
          }
        }
        // The error of what the simulation samples (the bake for the MLP), not of the net alone.
        double err = 0, err_net = 0;
        for (const auto& a : s.arrows) {
          err += (raw_field(cf, a.position, 0.0, true) - a.force).squaredNorm();
          err_net += (raw_field(cf, a.position, 0.0, false) - a.force).squaredNorm();
        }
        cf.fit_error = std::sqrt(err / double(m));
        cf.net_fit_error = std::sqrt(err_net / double(m));
        cf.fitted_from = std::make_shared<const FieldSpec>(s);
        break;
      }
    }
    if (s.type == FieldType::wind) {
      cf.unit_direction = safe_normalized(s.direction);
      cf.gust_hash = lattice_prefix_xyz0(s.seed);
      cf.unit_up = safe_normalized(s.up);
      cf.derived = true;
    }
    set.fields.push_back(std::move(cf));
  }
  return set;
}

}  // namespace cine
