// The procedural potted plant. Every surface is tiled with flat Gaussians (two scales along the
// surface, a thin one along its normal); wood is chains/rings of Gaussians along curves. Lighting
// is baked into the SH-degree-0 colours: a soft key light from the front-left above plus ambient,
// two-sided for leaves, darker inside the crown. All randomness comes from one Pcg32 in a fixed
// order; the geometry uses double-precision libm calls rounded to float.
#include "cine/project/demo_scene.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "cine/rng.h"
#include "cine/sh.h"

namespace cine {
namespace {

using V3 = Eigen::Vector3f;

constexpr double kGoldenAngle = 2.39996322972865332;  // pi (3 - sqrt 5)

float fsin(double a) { return float(std::sin(a)); }
float fcos(double a) { return float(std::cos(a)); }

// Unit quaternion (w, x, y, z) of the rotation whose columns are the orthonormal axes a, b, a x b.
Eigen::Vector4f quat_from_axes(const V3& a, const V3& b) {
  const V3 c = a.cross(b);
  const double m00 = a.x(), m11 = b.y(), m22 = c.z();
  const double m01 = b.x(), m10 = a.y(), m02 = c.x(), m20 = a.z(), m12 = c.y(), m21 = b.z();
  double w, x, y, z;
  const double tr = m00 + m11 + m22;
  if (tr > 0) {
    const double s = 2.0 * std::sqrt(tr + 1.0);
    w = 0.25 * s, x = (m21 - m12) / s, y = (m02 - m20) / s, z = (m10 - m01) / s;
  } else if (m00 > m11 && m00 > m22) {
    const double s = 2.0 * std::sqrt(1.0 + m00 - m11 - m22);
    w = (m21 - m12) / s, x = 0.25 * s, y = (m01 + m10) / s, z = (m02 + m20) / s;
  } else if (m11 > m22) {
    const double s = 2.0 * std::sqrt(1.0 + m11 - m00 - m22);
    w = (m02 - m20) / s, x = (m01 + m10) / s, y = 0.25 * s, z = (m12 + m21) / s;
  } else {
    const double s = 2.0 * std::sqrt(1.0 + m22 - m00 - m11);
    w = (m10 - m01) / s, x = (m02 + m20) / s, y = (m12 + m21) / s, z = 0.25 * s;
  }
  const double n = std::sqrt(w * w + x * x + y * y + z * z);
  return Eigen::Vector4f(float(w / n), float(x / n), float(y / n), float(z / n));
}

// Any unit vector perpendicular to the unit vector v.
V3 perpendicular(const V3& v) {
  const V3 h = std::abs(v.z()) < 0.9f ? V3::UnitZ() : V3::UnitX();
  return v.cross(h).normalized();
}

// Calls body(radial, tangent) for points `spacing` apart around a horizontal circle of radius r;
// odd rings start half a step on, so that neighbouring rings interleave.
template <class Body>
void around_ring(float r, float spacing, int ring, Body&& body) {
  const int around = int(std::ceil(2.0 * std::numbers::pi * r / spacing));
  for (int j = 0; j < around; ++j) {
    const double th = 2.0 * std::numbers::pi * (double(j) + 0.5 * (ring % 2)) / around;
    body(V3(fcos(th), fsin(th), 0.f), V3(-fsin(th), fcos(th), 0.f));
  }
}

class Builder {
 public:
  explicit Builder(uint32_t seed) : rng(seed, 0x706c616e74ull /* "plant" */) {}
  Pcg32 rng;
  const V3 light = V3(0.3f, -0.8f, 1.0f).normalized();

  // A Gaussian with local axes a (scale sa), b (scale sb), a x b (scale sc).
  void add(const V3& p, const V3& a, const V3& b, float sa, float sb, float sc, const V3& rgb, float opacity) {
    pos.push_back(p);
    scale.push_back(V3(sa, sb, sc));
    rot.push_back(quat_from_axes(a, b));
    col.push_back(rgb.cwiseMax(0.f).cwiseMin(1.f));
    op.push_back(opacity);
  }
  // Diffuse shade for a surface normal (one-sided) with ambient.
  float shade(const V3& n, float ambient = 0.45f) const { return ambient + (1.f - ambient) * std::max(0.f, n.dot(light)); }
  V3 jitter(const V3& c, float amount) {
    const float k = 1.f + amount * rng.normalish();
    return V3(c.x() * (k + 0.3f * amount * rng.normalish()), c.y() * k, c.z() * (k + 0.3f * amount * rng.normalish()));
  }

  SplatScene finish() const {
    SplatScene s;
    s.resize(pos.size(), 0);
    for (size_t i = 0; i < pos.size(); ++i) {
      for (int k = 0; k < 3; ++k) {
        s.positions[3 * i + k] = pos[i][k];
        s.log_scales[3 * i + k] = float(std::log(double(scale[i][k])));
        s.sh[3 * i + k] = float((double(col[i][k]) - 0.5) / double(kShC0));
      }
      for (int k = 0; k < 4; ++k) s.rotations[4 * i + k] = rot[i][k];
      s.opacity_logits[i] = float(std::log(double(op[i]) / (1.0 - double(op[i]))));
    }
    return s;
  }

 private:
  std::vector<V3> pos, scale, col;
  std::vector<Eigen::Vector4f> rot;
  std::vector<float> op;
};

// --- pot and soil -------------------------------------------------------------------------
constexpr float kPotBottomR = 0.088f, kPotTopR = 0.118f, kPotWallTop = 0.170f;
constexpr float kRimOuterR = 0.127f, kRimInnerR = 0.110f, kRimBottom = 0.160f, kRimTop = 0.200f;
constexpr float kSoilZ = 0.182f;

void add_pot(Builder& b) {
  const V3 terracotta(0.74f, 0.39f, 0.25f);
  const float spacing = 0.0055f;
  const float slope = (kPotTopR - kPotBottomR) / kPotWallTop;
  // Outer conical wall.
  const int rings = int(std::ceil(kPotWallTop / spacing));
  for (int i = 0; i <= rings; ++i) {
    const float z = kPotWallTop * float(i) / float(rings);
    const float r = kPotBottomR + slope * z;
    around_ring(r, spacing, i, [&](const V3& radial, const V3& tangent) {
      const V3 n = (radial - slope * V3::UnitZ()).normalized();
      const V3 along = n.cross(tangent);  // up the wall
      // Slightly darker towards the foot and in the rim's shadow.
      const float ao = 0.82f + 0.18f * std::min(1.f, z / 0.05f) - (z > kRimBottom - 0.02f ? 0.12f : 0.f);
      b.add(V3(r * radial.x(), r * radial.y(), z), tangent, along, 0.8f * spacing, 0.8f * spacing, 0.0012f,
            b.jitter(terracotta * (b.shade(n) * ao), 0.035f), 0.99f);
    });
  }
  // Rim: outer band, top annulus, inner wall down to the soil.
  const int band_rings = int(std::ceil((kRimTop - kRimBottom) / spacing));
  for (int i = 0; i <= band_rings; ++i) {
    const float z = kRimBottom + (kRimTop - kRimBottom) * float(i) / float(band_rings);
    around_ring(kRimOuterR, spacing, i, [&](const V3& radial, const V3& tangent) {
      b.add(V3(kRimOuterR * radial.x(), kRimOuterR * radial.y(), z), tangent, V3::UnitZ(), 0.8f * spacing, 0.8f * spacing,
            0.0012f, b.jitter(terracotta * 1.04f * b.shade(radial), 0.03f), 0.99f);
    });
  }
  const int top_rings = int(std::ceil((kRimOuterR - kRimInnerR) / spacing));
  for (int i = 0; i <= top_rings; ++i) {
    const float r = kRimInnerR + (kRimOuterR - kRimInnerR) * float(i) / float(top_rings);
    around_ring(r, spacing, i, [&](const V3& radial, const V3& tangent) {
      b.add(V3(r * radial.x(), r * radial.y(), kRimTop), tangent, radial, 0.8f * spacing, 0.8f * spacing, 0.0012f,
            b.jitter(terracotta * 1.06f * b.shade(V3::UnitZ()), 0.03f), 0.99f);
    });
  }
  const int inner_rings = int(std::ceil((kRimTop - kSoilZ) / spacing));
  for (int i = 0; i <= inner_rings; ++i) {
    const float z = kSoilZ + (kRimTop - kSoilZ) * float(i) / float(inner_rings);
    around_ring(kRimInnerR, spacing, i, [&](const V3& radial, const V3& tangent) {
      const float depth_shadow = 0.55f + 0.45f * (z - kSoilZ) / (kRimTop - kSoilZ);
      b.add(V3(kRimInnerR * radial.x(), kRimInnerR * radial.y(), z), tangent, V3::UnitZ(), 0.8f * spacing,
            0.8f * spacing, 0.0012f, b.jitter(terracotta * (depth_shadow * b.shade(-radial, 0.55f)), 0.03f), 0.99f);
    });
  }
}

void add_soil(Builder& b) {
  const V3 soil(0.27f, 0.18f, 0.11f);
  const int n = 2600;
  const float R = kRimInnerR - 0.002f;
  for (int k = 0; k < n; ++k) {
    // Sunflower pattern: even cover of the disc.
    const float r = R * float(std::sqrt((double(k) + 0.5) / n));
    const double th = kGoldenAngle * k;
    const V3 p(r * fcos(th), r * fsin(th), kSoilZ + 0.002f * b.rng.normalish());
    const float roll = b.rng.uniform(0.f, 6.2831853f);
    const V3 a(std::cos(roll), std::sin(roll), 0.f);
    const bool pebble = b.rng.uniform() < 0.06f;
    const V3 c = pebble ? V3(0.48f, 0.42f, 0.36f) : soil;
    b.add(p, a, V3::UnitZ().cross(a), 0.0045f, 0.0035f, 0.0015f, b.jitter(c * b.shade(V3::UnitZ(), 0.6f), 0.12f), 0.99f);
  }
}

// --- wood ---------------------------------------------------------------------------------
// A stem: a smooth curve from p0 with initial direction d0, bending towards `bend` per unit
// length^2 (gravity droop or curl), radius tapering r0 -> r1.
struct Stem {
  V3 p0, d0, bend;
  float length, r0, r1;
  V3 at(float s) const { return p0 + d0 * (s * length) + bend * (s * s * length * length); }
  V3 tangent(float s) const { return (d0 + bend * (2.f * s * length)).normalized(); }
  float radius(float s) const { return r0 + (r1 - r0) * s; }
};

void add_stem(Builder& b, const Stem& st, const V3& bark) {
  const float spacing = std::max(0.0025f, 0.7f * st.radius(0.f));
  const int steps = std::max(2, int(std::ceil(st.length / spacing)));
  for (int i = 0; i <= steps; ++i) {
    const float s = float(i) / float(steps);
    const V3 c = st.at(s), t = st.tangent(s);
    const float r = st.radius(s);
    const int around = r < 0.0035f ? 1 : int(std::ceil(2.0 * std::numbers::pi * r / (1.6f * spacing)));
    const V3 u = perpendicular(t), v = t.cross(u);
    for (int j = 0; j < around; ++j) {
      const double th = 2.0 * std::numbers::pi * (double(j) + 0.5 * (i % 2)) / around;
      if (around == 1) {  // thin: one round Gaussian per step
        b.add(c, t, u, 0.75f * spacing, r, r, b.jitter(bark * b.shade(V3::UnitZ(), 0.6f), 0.05f), 0.97f);
        continue;
      }
      const V3 n = u * fcos(th) + v * fsin(th);
      b.add(c + n * (0.75f * r), t, t.cross(n), 0.9f * spacing, 1.1f * float(std::numbers::pi) * r / around, 0.35f * r,
            b.jitter(bark * b.shade(n), 0.06f), 0.98f);
    }
  }
}

// --- leaves -------------------------------------------------------------------------------
// A leaf from `base`, pointing along d, blade normal n (unit, perpendicular to d): 12 x 5 flat
// Gaussians over a pointed ellipse, the blade drooping along its length.
void add_leaf(Builder& b, const V3& base, V3 d, V3 n, float length, float half_width, const V3& green, float crown_light) {
  constexpr int kAlong = 12, kAcross = 5;
  const V3 w = n.cross(d);
  const float droop = b.rng.uniform(0.1f, 0.35f);
  const float two_sided = 0.5f + 0.5f * std::abs(n.dot(b.light));
  const V3 leaf_colour = b.jitter(green, 0.06f);
  for (int i = 0; i < kAlong; ++i) {
    const float t = (float(i) + 0.5f) / float(kAlong);
    const float h = half_width * float(std::pow(std::sin(std::numbers::pi * (0.08 + 0.92 * t)), 0.75));
    // Droop: the blade bends down (world -z) quadratically along its length; tangent follows.
    const V3 p = base + d * (t * length) - V3::UnitZ() * (droop * length * t * t);
    const V3 tangent = (d * length - V3::UnitZ() * (2.f * droop * length * t)).normalized();
    const V3 side = (w - tangent * tangent.dot(w)).normalized();
    for (int j = 0; j < kAcross; ++j) {
      const float u = (float(j) - 2.f) * 0.38f;  // -0.76 .. 0.76 of the half-width
      const float tip = 0.92f + 0.16f * t;       // tips a little lighter
      const float midrib = j == 2 ? 1.1f : 1.f;
      const V3 c = leaf_colour * (two_sided * crown_light * tip * midrib);
      b.add(p + side * (u * h), tangent, side, 0.62f * length / kAlong, 0.26f * h + 0.0006f, 0.0005f,
            V3(c.x() * (1.f + 0.04f * b.rng.normalish()), c.y() * (1.f + 0.03f * b.rng.normalish()), c.z()), 0.96f);
    }
  }
}

// Leaves along a stem from s0 to its end, spiralling (phyllotaxis), plus one at the tip.
void add_leaves(Builder& b, const Stem& st, float s0, int count, const V3& crown_centre, float crown_radius) {
  const V3 greens[3] = {V3(0.20f, 0.50f, 0.15f), V3(0.28f, 0.58f, 0.18f), V3(0.16f, 0.42f, 0.13f)};
  double phase = b.rng.uniform(0.f, 6.2831853f);
  for (int k = 0; k <= count; ++k) {
    const bool tip = k == count;
    const float s = tip ? 1.f : s0 + (1.f - s0) * (float(k) + b.rng.uniform(0.f, 0.8f)) / float(count);
    const V3 base = st.at(s), t = st.tangent(s);
    phase += kGoldenAngle;
    const V3 u = perpendicular(t), v = t.cross(u);
    const V3 out = u * fcos(phase) + v * fsin(phase);
    // Leaves point outwards and forwards, lifted a little.
    V3 d = tip ? t : (out * 0.8f + t * 0.55f + V3::UnitZ() * 0.25f).normalized();
    V3 n = (V3::UnitZ() - d * d.z()).normalized();
    if (!std::isfinite(n.x())) n = perpendicular(d);
    // Roll the blade about its axis.
    const float roll = 0.45f * b.rng.normalish();
    n = (n * std::cos(roll) + d.cross(n) * std::sin(roll)).normalized();
    const float length = b.rng.uniform(0.048f, 0.072f) * (tip ? 1.1f : 1.f);
    const float half_width = length * b.rng.uniform(0.21f, 0.27f);
    const float depth_in_crown = std::min(1.f, (base - crown_centre).norm() / crown_radius);
    const float crown_light = 0.62f + 0.38f * depth_in_crown;
    const int which = int(b.rng.uniform() * 2.999f);
    add_leaf(b, base + d * 0.004f, d, n, length, half_width, greens[which], crown_light);
  }
}

}  // namespace

SplatScene make_demo_plant(uint32_t seed) {
  Builder b(seed);
  add_pot(b);
  add_soil(b);

  const V3 bark(0.38f, 0.27f, 0.17f), twig(0.40f, 0.33f, 0.18f);
  // Trunk: from the soil up to 0.62 m, gently curved.
  const Stem trunk{V3(0.f, 0.f, kSoilZ - 0.01f), V3(0.08f, 0.03f, 1.f).normalized(), V3(-0.25f, 0.1f, 0.f), 0.50f, 0.013f, 0.006f};
  add_stem(b, trunk, bark);
  const V3 crown_centre = trunk.at(0.85f) + V3(0, 0, 0.03f);
  const float crown_radius = 0.26f;

  constexpr int kBranches = 24;
  double azimuth = b.rng.uniform(0.f, 6.2831853f);
  for (int i = 0; i < kBranches; ++i) {
    const float s = 0.52f + 0.48f * (float(i) + b.rng.uniform(0.f, 0.6f)) / float(kBranches);  // up the trunk
    azimuth += kGoldenAngle;
    const float rise = 0.35f + 0.9f * s + 0.2f * b.rng.normalish();
    const V3 dir = V3(fcos(azimuth), fsin(azimuth), rise).normalized();
    const float length = (0.17f + 0.14f * (1.f - s)) * b.rng.uniform(0.85f, 1.15f);
    const Stem branch{trunk.at(s), dir, V3(0, 0, -0.9f + 0.3f * b.rng.normalish()), length, 0.0045f, 0.0018f};
    add_stem(b, branch, bark);
    add_leaves(b, branch, 0.4f, 12, crown_centre, crown_radius);
    for (int k = 0; k < 6; ++k) {
      const float ts = 0.22f + 0.68f * (float(k) + b.rng.uniform(0.f, 0.7f)) / 6.f;
      const V3 t = branch.tangent(ts);
      const V3 side = perpendicular(t);
      const double a = kGoldenAngle * (k + i);
      const V3 out = (side * fcos(a) + t.cross(side) * fsin(a));
      const V3 tdir = (t * 0.7f + out * 0.7f + V3::UnitZ() * 0.15f).normalized();
      const Stem tw{branch.at(ts), tdir, V3(0, 0, -0.6f), length * b.rng.uniform(0.35f, 0.5f) * (1.1f - 0.5f * ts), 0.0022f, 0.0012f};
      add_stem(b, tw, twig);
      add_leaves(b, tw, 0.2f, 6, crown_centre, crown_radius);
    }
  }
  // A tuft at the top of the trunk.
  const Stem top{trunk.at(1.f), trunk.tangent(1.f), V3(0, 0, 0), 0.03f, 0.006f, 0.003f};
  add_leaves(b, top, 0.f, 12, crown_centre, crown_radius);
  return b.finish();
}

SplatScene make_demo_plant_grid(int count) {
  SplatScene all;
  for (int k = 0; k < count; ++k) {
    SplatScene p = make_demo_plant(uint32_t(k + 1));
    const float dx = 0.32f * float(k % 5) - 0.64f, dy = 0.32f * float(k / 5) - 0.16f;
    for (size_t i = 0; i < p.size(); ++i) {
      p.positions[3 * i] += dx;
      p.positions[3 * i + 1] += dy;
    }
    all.sh_degree = p.sh_degree;
    auto append = [](std::vector<float>& to, const std::vector<float>& from) { to.insert(to.end(), from.begin(), from.end()); };
    append(all.positions, p.positions);
    append(all.log_scales, p.log_scales);
    append(all.rotations, p.rotations);
    append(all.opacity_logits, p.opacity_logits);
    append(all.sh, p.sh);
  }
  return all;
}

}  // namespace cine
