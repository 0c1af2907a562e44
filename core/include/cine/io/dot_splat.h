#pragma once
// The antimatter15 ".splat" format: headerless 32-byte little-endian records, one per Gaussian:
//   float32 x y z | float32 scale x y z (linear, not log) | uint8 r g b a | uint8 quaternion w x y z
// colour = 0.5 + C0 * f_dc (clamped to [0,1], times 255), a = sigmoid(opacity) * 255, quaternion
// component = round(q * 128 + 128) clamped to [0,255]. SH degree 0 only (higher bands are dropped).
#include <filesystem>

#include "cine/result.h"
#include "cine/scene.h"

namespace cine {

// Errors: file size not a multiple of 32, empty file, non-finite values, non-positive scales and
// all-128 (zero) quaternions, each naming the record and its byte offset.
Result<SplatScene> read_dot_splat(const std::filesystem::path& path);

// Writes in scene order (antimatter15's tool sorts by size and opacity; viewers sort anyway), atomically.
Status write_dot_splat(const std::filesystem::path& path, const SplatScene& scene);

}  // namespace cine
