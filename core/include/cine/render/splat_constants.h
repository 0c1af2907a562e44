#pragma once
// The 3DGS forward model's constants, as the original CUDA rasterizer
// (graphdeco-inria/diff-gaussian-rasterization) has them. One copy for every renderer: the CPU
// reference (raster_cpu), the reconstruction rasterizer (recon/rasterizer) and the GPU shaders,
// which get them as #defines (splat_constants_glsl, prepended by the GPU program loader), so that
// GLSL holds no literal copy.
#include <cstdio>
#include <string>

namespace cine {

inline constexpr int kTileSize = 16;                  // BLOCK_X = BLOCK_Y, pixels
inline constexpr float kNearCull = 0.2f;              // view z <= this is culled, scene units
inline constexpr float kCov2dDilation = 0.3f;         // added to the 2D covariance diagonal, pixels^2
inline constexpr float kFrustumClampFactor = 1.3f;    // |x/z| clamped to 1.3 tan(fov / 2) for the EWA Jacobian
inline constexpr float kEigenvalueFloor = 0.1f;       // lambda = mid +- sqrt(max(0.1, mid^2 - det))
inline constexpr float kRadiusSigmas = 3.0f;          // radius = ceil(3 sqrt(lambda_max)), pixels
inline constexpr float kMaxAlpha = 0.99f;             // alpha = min(0.99, opacity e^power)
inline constexpr float kMinAlpha = 1.0f / 255.0f;     // alpha below this is skipped
inline constexpr float kTransmittanceStop = 0.0001f;  // stop a pixel when T (1 - alpha) < this

// "#define CINE_<NAME> <value>" lines for GLSL. Floats are written with 9 significant digits, which
// round-trip a float exactly, so the shaders compute with the same bits as the C++ constants.
inline std::string splat_constants_glsl() {
  auto f = [](const char* name, float v) {
    char b[96];
    std::snprintf(b, sizeof b, "#define %s %.9g", name, double(v));
    std::string line = b;
    if (line.find_first_of(".e", line.rfind(' ')) == std::string::npos) line += ".0";  // a float literal
    return line + "\n";
  };
  return "#define CINE_TILE_SIZE " + std::to_string(kTileSize) + "\n" + f("CINE_NEAR_CULL", kNearCull) +
         f("CINE_COV2D_DILATION", kCov2dDilation) + f("CINE_FRUSTUM_CLAMP_FACTOR", kFrustumClampFactor) +
         f("CINE_EIGENVALUE_FLOOR", kEigenvalueFloor) + f("CINE_RADIUS_SIGMAS", kRadiusSigmas) +
         f("CINE_MAX_ALPHA", kMaxAlpha) + f("CINE_MIN_ALPHA", kMinAlpha) +
         f("CINE_TRANSMITTANCE_STOP", kTransmittanceStop);
}

}  // namespace cine
