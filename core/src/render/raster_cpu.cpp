// Stage 1 of the CPU reference renderer (preprocessCUDA + computeCov2D in the 3DGS reference) and
// the driver that runs all three stages.
#include "cine/render/raster_cpu.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "cine/parallel.h"
#include "cine/sh.h"

namespace cine {
namespace {

// The reference's getRect, with the float -> int conversion made safe for huge or NaN values
// (clamped to [0, grid] first, which gives the same result wherever the reference's is defined).
int tile_index(float v, int grid) {
  if (!(v > 0.f)) return 0;
  if (v >= float(grid)) return grid;
  return std::min(grid, int(v));
}

}  // namespace

ProjectedSplat project_splat(const SplatScene& scene, size_t i, const Camera& camera) {
  ProjectedSplat s;
  const float* p = &scene.positions[3 * i];
  const Eigen::Matrix3f& W = camera.R;
  // View transform, summed in the reference's order (transformPoint4x3).
  const float vx = W(0, 0) * p[0] + W(0, 1) * p[1] + W(0, 2) * p[2] + camera.t[0];
  const float vy = W(1, 0) * p[0] + W(1, 1) * p[1] + W(1, 2) * p[2] + camera.t[1];
  const float vz = W(2, 0) * p[0] + W(2, 1) * p[1] + W(2, 2) * p[2] + camera.t[2];
  if (!(vz > kNearCull)) return s;  // near cull (also drops NaN)

  // 3D covariance R S S^T R^T (computeCov3D).
  const Mat3f Sigma = covariance(scene, i);

  // EWA: Jacobian of the perspective map at the (frustum-clamped) mean.
  const float tan_fovx = 0.5f * float(camera.width) / camera.fx;
  const float tan_fovy = 0.5f * float(camera.height) / camera.fy;
  const float limx = kFrustumClampFactor * tan_fovx, limy = kFrustumClampFactor * tan_fovy;
  const float txtz = vx / vz, tytz = vy / vz;
  const float tx = std::min(limx, std::max(-limx, txtz)) * vz;
  const float ty = std::min(limy, std::max(-limy, tytz)) * vz;
  const float j00 = camera.fx / vz, j02 = -(camera.fx * tx) / (vz * vz);
  const float j11 = camera.fy / vz, j12 = -(camera.fy * ty) / (vz * vz);
  // T = J W (2 x 3); cov2d = T Sigma T^T.
  float T[2][3];
  for (int c = 0; c < 3; ++c) {
    T[0][c] = j00 * W(0, c) + j02 * W(2, c);
    T[1][c] = j11 * W(1, c) + j12 * W(2, c);
  }
  float TS[2][3];
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 3; ++c) TS[r][c] = T[r][0] * Sigma(0, c) + T[r][1] * Sigma(1, c) + T[r][2] * Sigma(2, c);
  const float cxx = TS[0][0] * T[0][0] + TS[0][1] * T[0][1] + TS[0][2] * T[0][2] + kCov2dDilation;
  const float cxy = TS[0][0] * T[1][0] + TS[0][1] * T[1][1] + TS[0][2] * T[1][2];
  const float cyy = TS[1][0] * T[1][0] + TS[1][1] * T[1][1] + TS[1][2] * T[1][2] + kCov2dDilation;

  const float det = cxx * cyy - cxy * cxy;
  if (det == 0.0f || !std::isfinite(det)) return s;
  const float det_inv = 1.f / det;
  const float conic_a = cyy * det_inv, conic_b = -cxy * det_inv, conic_c = cxx * det_inv;
  if (!std::isfinite(conic_a) || !std::isfinite(conic_b) || !std::isfinite(conic_c)) return s;

  // Extent from the larger eigenvalue; the reference floors the discriminant at 0.1.
  const float mid = 0.5f * (cxx + cyy);
  const float lambda1 = mid + std::sqrt(std::max(kEigenvalueFloor, mid * mid - det));
  const float lambda2 = mid - std::sqrt(std::max(kEigenvalueFloor, mid * mid - det));
  const float radius = std::ceil(kRadiusSigmas * std::sqrt(std::max(lambda1, lambda2)));

  const float u = camera.fx * (vx / vz) + (camera.cx - 0.5f);
  const float v = camera.fy * (vy / vz) + (camera.cy - 0.5f);
  if (!std::isfinite(u) || !std::isfinite(v) || !std::isfinite(radius)) return s;
  const TileGrid grid = TileGrid::for_image(camera.width, camera.height);
  const float r = float(int(std::min(radius, 1e9f)));  // getRect takes the radius as int
  const int x0 = tile_index((u - r) / kTileSize, grid.tiles_x);
  const int y0 = tile_index((v - r) / kTileSize, grid.tiles_y);
  const int x1 = tile_index((u + r + kTileSize - 1) / kTileSize, grid.tiles_x);
  const int y1 = tile_index((v + r + kTileSize - 1) / kTileSize, grid.tiles_y);
  if ((x1 - x0) * (y1 - y0) == 0) return s;

  s.mean2d[0] = u;
  s.mean2d[1] = v;
  s.cov2d[0] = cxx;
  s.cov2d[1] = cxy;
  s.cov2d[2] = cyy;
  s.conic[0] = conic_a;
  s.conic[1] = conic_b;
  s.conic[2] = conic_c;
  s.depth = vz;
  s.opacity = sigmoid(scene.opacity_logits[i]);
  if (!(s.opacity >= 0.f)) return ProjectedSplat{};  // NaN opacity: nothing to draw
  s.radius = int(r);
  s.tile_min[0] = x0;
  s.tile_min[1] = y0;
  s.tile_max[0] = x1;
  s.tile_max[1] = y1;

  // Colour along the ray from the camera centre (computeColorFromSH).
  const Eigen::Vector3f campos = camera.center();
  const float dx = p[0] - campos[0], dy = p[1] - campos[1], dz = p[2] - campos[2];
  const float len = std::sqrt(dx * dx + dy * dy + dz * dz);
  const Eigen::Vector3f dir(dx / len, dy / len, dz / len);
  const Eigen::Vector3f rgb = sh_to_rgb(scene.sh_degree, scene.sh_of(i), dir, s.rgb_clamped);
  for (int c = 0; c < 3; ++c) s.rgb[c] = rgb[c];
  return s;
}

void preprocess_splats(const SplatScene& scene, const Camera& camera, std::vector<ProjectedSplat>& out) {
  out.resize(scene.size());
  parallel_for(scene.size(), 4096, [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) out[i] = project_splat(scene, i, camera);
  });
}

RenderResult render_cpu(const SplatScene& scene, const Camera& camera, const RenderOptions& options) {
  RenderWorkspace workspace;
  RenderResult result = render_cpu(scene, camera, options, workspace);
  return result;
}

RenderResult render_cpu(const SplatScene& scene, const Camera& camera, const RenderOptions& options,
                        RenderWorkspace& ws) {
  using clock = std::chrono::steady_clock;
  auto seconds = [](clock::time_point a, clock::time_point b) { return std::chrono::duration<double>(b - a).count(); };
  RenderResult result;
  const auto t0 = clock::now();
  preprocess_splats(scene, camera, ws.splats);
  const auto t1 = clock::now();
  bin_splats(ws.splats, TileGrid::for_image(camera.width, camera.height), ws.bins, ws.keys);
  const auto t2 = clock::now();
  composite_tiles(ws.splats, ws.bins, camera.width, camera.height, options, result);
  const auto t3 = clock::now();
  result.timings = {seconds(t0, t1), seconds(t1, t2), seconds(t2, t3)};
  result.visible_splats = size_t(std::count_if(ws.splats.begin(), ws.splats.end(), [](const ProjectedSplat& s) { return s.visible(); }));
  result.tile_pairs = ws.bins.ids.size();
  if (options.keep_intermediates) {
    result.splats = ws.splats;
    result.bins = ws.bins;
  }
  return result;
}

}  // namespace cine
