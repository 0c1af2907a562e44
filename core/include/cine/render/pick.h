#pragma once
// Picking: the surface point under a pixel and the Gaussian it belongs to, defined as where the
// accumulated opacity along the pixel's ray first reaches `threshold` (0.5: the "median" surface,
// the point a user sees as solid). Two ways to find it (docs/picking.md compares them on real scenes):
//   pick_ray      a CPU ray query in 3D: every Gaussian's peak density along the ray (closed form
//                 for an ellipsoid), alpha = min(0.99, opacity * peak), composited front to back in
//                 order of the peak's distance. Independent of the image (any sub-pixel point).
//   pick_rendered the rasterizer's own answer: the pixel's Gaussians in the order and with the
//                 alphas composite_tiles blends them (EWA-projected 2D footprints, view-depth order),
//                 so it agrees with what the frame shows. The one the editor uses: it hits every
//                 pixel the frame shows as covered, the ray query misses 1-12% of them.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "cine/camera.h"
#include "cine/render/raster_cpu.h"
#include "cine/scene.h"

namespace cine {

struct Ray {
  Eigen::Vector3f origin = Eigen::Vector3f::Zero();     // the camera centre, world
  Eigen::Vector3f direction = Eigen::Vector3f::UnitZ(); // unit, world
};
// The ray through the point (px, py) in the renderers' pixel-index coordinates (pixel (x, y) is
// sampled at (x, y), raster_cpu.h); the editor passes window coordinates minus 0.5.
Ray pixel_ray(const Camera& camera, float px, float py);

struct PickResult {
  bool hit = false;                         // false: the ray never reaches the threshold
  size_t gaussian = 0;                      // index into the scene
  Eigen::Vector3f point = Eigen::Vector3f::Zero();  // world: the surface point
  float depth = 0;                          // view-space z of `point`
  float opacity = 0;                        // accumulated opacity 1 - T once this Gaussian is blended
};

struct PickOptions {
  float threshold = 0.5f;  // accumulated opacity that counts as the surface, (0, 1)
  // pick_rendered's point. false (default): the ray at the picked Gaussian's view depth, as the
  // rasterizer's depth map has it (the closest to the rendered expected depth on real scenes,
  // docs/picking.md). true: where the ray passes closest to the Gaussian in its own metric (its
  // peak density along the ray): on a large tilted splat, the point of the splat's plane.
  bool surface_point = false;
};

PickResult pick_ray(const SplatScene& scene, const Camera& camera, float px, float py, const PickOptions& options = {});
// (px, py) must be inside the image (integer pixel). The point: see PickOptions::surface_point.
PickResult pick_rendered(const SplatScene& scene, const Camera& camera, int px, int py, const PickOptions& options = {});

// The freeze brush: the Gaussians under a screen disc of `radius` pixels around (px, py).
struct BrushOptions {
  // false: the Gaussians that visibly make up the disc's pixels (each blended with weight
  // alpha T >= min_weight into one of them, as composite_tiles blends), so the brush paints the
  // surface it is over. true: every Gaussian whose projected centre is in the disc, at any depth.
  bool through = false;
  float min_weight = 0.05f;
};
// Ascending Gaussian indices (no duplicates). One projection and binning of the scene per call.
std::vector<uint32_t> brush_select(const SplatScene& scene, const Camera& camera, float px, float py, float radius,
                                   const BrushOptions& options = {});

// A brush stroke: the scene projected and binned once (at the stroke's start), then any number of
// dabs, each selecting what brush_select would for the same disc.
struct BrushCanvas {
  Camera camera;
  BrushOptions options;
  std::vector<ProjectedSplat> splats;  // (n) the scene through `camera`
  TileBins bins;                       // empty with options.through
};
BrushCanvas brush_canvas(const SplatScene& scene, const Camera& camera, const BrushOptions& options = {});
// Sets chosen[i] = 1 (chosen: one entry per Gaussian) for the Gaussians under the disc.
void brush_dab(const BrushCanvas& canvas, float px, float py, float radius, std::vector<uint8_t>& chosen);

}  // namespace cine
