#include "cine/render/view_modes.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "cine/parallel.h"
#include "cine/physics/cluster.h"
#include "cine/sh.h"

namespace cine {
namespace {

float frac(double x) { return float(x - std::floor(x)); }

Eigen::Vector3f hsv_to_rgb(float h, float s, float v) {
  const float hh = 6.f * (h - std::floor(h));
  const int sector = std::min(5, int(hh));
  const float f = hh - float(sector);
  const float p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  switch (sector) {
    case 0: return {v, t, p};
    case 1: return {q, v, p};
    case 2: return {p, v, t};
    case 3: return {p, q, v};
    case 4: return {t, p, v};
    default: return {v, p, q};
  }
}

void put(std::vector<float>& rgb, size_t i, const Eigen::Vector3f& c) {
  rgb[3 * i] = c.x(), rgb[3 * i + 1] = c.y(), rgb[3 * i + 2] = c.z();
}

}  // namespace

SplatScene recoloured(const SplatScene& scene, const std::vector<float>& rgb) {
  SplatScene out;
  out.sh_degree = 0;
  out.positions = scene.positions;
  out.log_scales = scene.log_scales;
  out.rotations = scene.rotations;
  out.opacity_logits = scene.opacity_logits;
  out.sh.resize(3 * scene.size());
  // The renderers show SH DC as kShC0 * dc + 0.5 (cine/sh.h); invert that.
  for (size_t j = 0; j < out.sh.size(); ++j) out.sh[j] = (rgb[j] - 0.5f) / kShC0;
  return out;
}

Eigen::Vector3f cluster_colour(int cluster) {
  const double k = double(cluster);
  // Low-discrepancy sequences (golden ratio, plastic number) for hue, saturation and value.
  const float hue = frac(0.13 + k * 0.6180339887498949);
  const float sat = 0.55f + 0.45f * frac(0.5 + k * 0.7548776662466927);
  const float val = 0.7f + 0.3f * frac(0.25 + k * 0.5698402909980532);
  return hsv_to_rgb(hue, sat, val);
}

std::vector<float> cluster_colours(const std::vector<int>& label) {
  std::vector<float> rgb(3 * label.size());
  for (size_t i = 0; i < label.size(); ++i) put(rgb, i, cluster_colour(label[i]));
  return rgb;
}

std::vector<float> mask_colours(const SplatScene& scene, const std::vector<uint8_t>& mask) {
  std::vector<float> rgb(3 * scene.size());
  for (size_t i = 0; i < scene.size(); ++i) {
    if (i < mask.size() && mask[i]) {
      put(rgb, i, kMaskHighlight);
      continue;
    }
    const Eigen::Vector3f c = base_color(scene, i);
    const float luma = 0.2126f * c.x() + 0.7152f * c.y() + 0.0722f * c.z();
    put(rgb, i, Eigen::Vector3f::Constant(0.15f + 0.5f * luma));
  }
  return rgb;
}

Eigen::Vector3f heat_colour(float t) {
  // viridis at t = 0, 1/4, 1/2, 3/4, 1, linearly interpolated.
  static const std::array<Eigen::Vector3f, 5> stops = {
      Eigen::Vector3f(0.267f, 0.005f, 0.329f), Eigen::Vector3f(0.229f, 0.322f, 0.546f),
      Eigen::Vector3f(0.128f, 0.567f, 0.551f), Eigen::Vector3f(0.369f, 0.789f, 0.383f),
      Eigen::Vector3f(0.993f, 0.906f, 0.144f)};
  if (!(t > 0)) return stops[0];  // also NaN
  if (t >= 1) return stops[4];
  const float x = t * 4.f;
  const int i = std::min(3, int(x));
  const float f = x - float(i);
  return (1 - f) * stops[size_t(i)] + f * stops[size_t(i) + 1];
}

std::vector<float> heat_colours(const std::vector<double>& values, double lo, double hi) {
  std::vector<float> rgb(3 * values.size());
  const double span = hi - lo;
  for (size_t i = 0; i < values.size(); ++i)
    put(rgb, i, heat_colour(span > 0 ? float((values[i] - lo) / span) : 0.5f));
  return rgb;
}

std::vector<float> mass_colours(const std::vector<double>& masses) {
  std::vector<double> logs(masses.size());
  double lo = INFINITY, hi = -INFINITY;
  for (size_t i = 0; i < masses.size(); ++i) {
    logs[i] = std::log10(std::max(masses[i], 1e-300));
    lo = std::min(lo, logs[i]);
    hi = std::max(hi, logs[i]);
  }
  return heat_colours(logs, lo, hi);
}

std::vector<double> displacements(const SplatScene& rest, const SplatScene& posed) {
  std::vector<double> d(rest.size());
  for (size_t i = 0; i < rest.size(); ++i) d[i] = double((posed.position(i) - rest.position(i)).norm());
  return d;
}

std::vector<float> motion_colours(const SplatScene& rest, const SplatScene& posed, double scale) {
  const std::vector<double> d = displacements(rest, posed);
  if (!(scale > 0)) scale = d.empty() ? 0.0 : *std::max_element(d.begin(), d.end());
  // No motion at all shows as the bottom of the ramp, not as the middle.
  return heat_colours(d, 0.0, scale > 0 ? scale : 1.0);
}

std::vector<double> field_magnitudes(const SplatScene& scene, const FieldSet& fields, double t) {
  std::vector<double> m(scene.size());
  parallel_for(scene.size(), 1024, [&](size_t b, size_t e) {
    for (size_t i = b; i < e; ++i) m[i] = fields.eval(scene.position(i).cast<double>(), t).norm();
  });
  return m;
}

std::vector<float> field_colours(const SplatScene& scene, const FieldSet& fields, double t, double scale) {
  const std::vector<double> m = field_magnitudes(scene, fields, t);
  if (!(scale > 0)) scale = m.empty() ? 0.0 : *std::max_element(m.begin(), m.end());
  return heat_colours(m, 0.0, scale > 0 ? scale : 1.0);
}

std::vector<FieldGlyph> field_glyphs(const FieldSet& fields, const Aabb& box, int cells, double t, float max_length) {
  std::vector<FieldGlyph> glyphs;
  if (cells < 1) return glyphs;
  const Eigen::Vector3f cell = box.size() / float(cells);
  std::vector<Vec3d> force(size_t(cells) * size_t(cells) * size_t(cells));
  std::vector<Eigen::Vector3f> point(force.size());
  parallel_for(force.size(), 64, [&](size_t b, size_t e) {
    for (size_t j = b; j < e; ++j) {
      const int x = int(j % size_t(cells)), y = int(j / size_t(cells) % size_t(cells)), z = int(j / size_t(cells * cells));
      point[j] = box.min + cell.cwiseProduct(Eigen::Vector3f(x + 0.5f, y + 0.5f, z + 0.5f));
      force[j] = fields.eval(point[j].cast<double>(), t);
    }
  });
  double strongest = 0;
  for (const Vec3d& f : force) strongest = std::max(strongest, f.norm());
  if (!(strongest > 0)) return glyphs;
  const float length = max_length > 0 ? max_length : cell.maxCoeff();
  const double per_unit = double(length) / strongest;
  for (size_t j = 0; j < force.size(); ++j) {
    const double m = force[j].norm();
    if (!(m > 0)) continue;
    glyphs.push_back({point[j], point[j] + (force[j] * per_unit).cast<float>(), float(m)});
  }
  return glyphs;
}

}  // namespace cine
