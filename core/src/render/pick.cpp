#include "cine/render/pick.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

#include "cine/assert.h"
#include "cine/parallel.h"
#include "cine/render/raster_cpu.h"

namespace cine {
namespace {

// A Gaussian met along the ray (or in a pixel's list): where, in what order, how opaque.
struct Crossing {
  float order = 0;   // sort key: ray parameter of the peak (pick_ray) or view depth (pick_rendered)
  uint32_t index = 0;
  float alpha = 0;
  float t = 0;       // ray parameter of the surface point
};

// Front to back (ties by index, as the rasterizer's binning), the first crossing at which the
// accumulated opacity reaches the threshold.
PickResult composite_until(std::vector<Crossing>& crossings, const Ray& ray, const Camera& camera, float threshold) {
  std::sort(crossings.begin(), crossings.end(), [](const Crossing& a, const Crossing& b) {
    return a.order < b.order || (a.order == b.order && a.index < b.index);
  });
  PickResult r;
  float T = 1.f;
  for (const Crossing& c : crossings) {
    T *= 1.f - c.alpha;
    if (1.f - T >= threshold) {
      r.hit = true;
      r.gaussian = c.index;
      r.point = ray.origin + c.t * ray.direction;
      r.depth = camera.to_camera(r.point).z();
      r.opacity = 1.f - T;
      return r;
    }
  }
  r.opacity = 1.f - T;
  return r;
}

// Ray parameter of the peak density of Gaussian i along the ray (closest approach in its metric).
float peak_along_ray(const SplatScene& scene, size_t i, const Ray& ray, float& mahalanobis2) {
  // In the Gaussian's frame (rotated, scaled to unit variance) the ray is o' + t d', and the
  // Mahalanobis distance squared is |o' + t d'|^2, smallest at t* = -o'.d' / d'.d'.
  const Eigen::Matrix3f Rt = quat_to_matrix(scene.rotation(i)).transpose();
  const Eigen::Array3f inv_s = (-scene.log_scale(i).array()).exp();
  const Eigen::Vector3f o = (Rt * (ray.origin - scene.position(i))).array() * inv_s;
  const Eigen::Vector3f d = (Rt * ray.direction).array() * inv_s;
  const float dd = d.squaredNorm();
  if (!(dd > 0)) {
    mahalanobis2 = INFINITY;
    return 0.f;
  }
  const float t = -o.dot(d) / dd;
  mahalanobis2 = (o + t * d).squaredNorm();  // not |o|^2 - t^2 dd: that cancels for thin splats
  return t;
}

// composite_tiles' alpha of a projected Gaussian at pixel (x, y); 0 where it is skipped.
float pixel_alpha(const ProjectedSplat& s, int x, int y) {
  if (!(s.opacity >= kMinAlpha)) return 0.f;
  const float dx = s.mean2d[0] - float(x), dy = s.mean2d[1] - float(y);
  const float power = -0.5f * (s.conic[0] * dx * dx + s.conic[2] * dy * dy) - s.conic[1] * dx * dy;
  if (power > 0.0f) return 0.f;
  const float alpha = std::min(kMaxAlpha, s.opacity * std::exp(power));
  return alpha < kMinAlpha ? 0.f : alpha;
}

}  // namespace

Ray pixel_ray(const Camera& camera, float px, float py) {
  // Inverse of u = fx x/z + cx - 0.5 (raster_cpu.h).
  const Eigen::Vector3f d_cam((px + 0.5f - camera.cx) / camera.fx, (py + 0.5f - camera.cy) / camera.fy, 1.f);
  Ray ray;
  ray.origin = camera.center();
  ray.direction = (camera.R.transpose() * d_cam).normalized();
  return ray;
}

PickResult pick_ray(const SplatScene& scene, const Camera& camera, float px, float py, const PickOptions& options) {
  const Ray ray = pixel_ray(camera, px, py);
  const Eigen::Vector3f forward = camera.R.row(2).transpose();  // view +z in world
  const float cos_forward = ray.direction.dot(forward);
  const size_t n = scene.size(), grain = 4096;
  std::vector<std::vector<Crossing>> parts(chunk_count(n, grain));
  parallel_for(n, grain, [&](size_t b, size_t e) {
    std::vector<Crossing>& out = parts[b / grain];
    for (size_t i = b; i < e; ++i) {
      const float opacity = sigmoid(scene.opacity_logits[i]);
      if (!(opacity >= kMinAlpha)) continue;
      float m2 = 0;
      const float t = peak_along_ray(scene, i, ray, m2);
      const float alpha = std::min(kMaxAlpha, opacity * std::exp(-0.5f * m2));
      if (alpha < kMinAlpha) continue;
      if (t * cos_forward <= kNearCull) continue;  // behind or in front of the near plane
      out.push_back({t, uint32_t(i), alpha, t});
    }
  });
  std::vector<Crossing> all;
  for (auto& p : parts) all.insert(all.end(), p.begin(), p.end());
  return composite_until(all, ray, camera, options.threshold);
}

PickResult pick_rendered(const SplatScene& scene, const Camera& camera, int px, int py, const PickOptions& options) {
  std::vector<ProjectedSplat> splats;
  preprocess_splats(scene, camera, splats);
  const int tx = px / kTileSize, ty = py / kTileSize;
  const Ray ray = pixel_ray(camera, float(px), float(py));
  const Eigen::Vector3f forward = camera.R.row(2).transpose();
  const float cos_forward = ray.direction.dot(forward);
  std::vector<Crossing> crossings;
  for (size_t i = 0; i < splats.size(); ++i) {
    const ProjectedSplat& s = splats[i];
    if (!s.visible() || tx < s.tile_min[0] || tx >= s.tile_max[0] || ty < s.tile_min[1] || ty >= s.tile_max[1]) continue;
    const float alpha = pixel_alpha(s, px, py);
    if (alpha == 0.f) continue;
    crossings.push_back({s.depth, uint32_t(i), alpha, s.depth / cos_forward});
  }
  PickResult r = composite_until(crossings, ray, camera, options.threshold);
  if (r.hit && options.surface_point) {
    float m2 = 0;
    const float t = peak_along_ray(scene, r.gaussian, ray, m2);
    if (t * cos_forward > kNearCull) {
      r.point = ray.origin + t * ray.direction;
      r.depth = camera.to_camera(r.point).z();
    }
  }
  return r;
}

BrushCanvas brush_canvas(const SplatScene& scene, const Camera& camera, const BrushOptions& options) {
  BrushCanvas c;
  c.camera = camera;
  c.options = options;
  preprocess_splats(scene, camera, c.splats);
  if (!options.through) bin_splats(c.splats, TileGrid::for_image(camera.width, camera.height), c.bins);
  return c;
}

void brush_dab(const BrushCanvas& c, float px, float py, float radius, std::vector<uint8_t>& chosen) {
  const std::vector<ProjectedSplat>& splats = c.splats;
  CINE_ASSERT(chosen.size() == splats.size());
  const float r2 = radius * radius;
  auto in_disc = [&](float x, float y) { return (x - px) * (x - px) + (y - py) * (y - py) <= r2; };
  if (c.options.through) {
    for (size_t i = 0; i < splats.size(); ++i)
      if (splats[i].visible() && in_disc(splats[i].mean2d[0], splats[i].mean2d[1])) chosen[i] = 1;
    return;
  }
  const int w = c.camera.width, h = c.camera.height;
  const int x0 = std::max(0, int(std::floor(px - radius))), x1 = std::min(w - 1, int(std::ceil(px + radius)));
  const int y0 = std::max(0, int(std::floor(py - radius))), y1 = std::min(h - 1, int(std::ceil(py + radius)));
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      if (!in_disc(float(x), float(y))) continue;
      // composite_tiles for this one pixel, noting who is blended visibly.
      const int tile = (y / kTileSize) * c.bins.grid.tiles_x + x / kTileSize;
      float T = 1.f;
      for (uint32_t j = c.bins.offsets[size_t(tile)]; j < c.bins.offsets[size_t(tile) + 1]; ++j) {
        const ProjectedSplat& s = splats[c.bins.ids[j]];
        const float alpha = pixel_alpha(s, x, y);
        if (alpha == 0.f) continue;
        const float next_T = T * (1 - alpha);
        if (next_T < kTransmittanceStop) break;
        if (alpha * T >= c.options.min_weight) chosen[c.bins.ids[j]] = 1;
        T = next_T;
      }
    }
  }
}

std::vector<uint32_t> brush_select(const SplatScene& scene, const Camera& camera, float px, float py, float radius,
                                   const BrushOptions& options) {
  const BrushCanvas canvas = brush_canvas(scene, camera, options);
  std::vector<uint8_t> chosen(canvas.splats.size(), 0);
  brush_dab(canvas, px, py, radius, chosen);
  std::vector<uint32_t> out;
  for (size_t i = 0; i < chosen.size(); ++i)
    if (chosen[i]) out.push_back(uint32_t(i));
  return out;
}

}  // namespace cine
