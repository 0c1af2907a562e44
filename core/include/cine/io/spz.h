#pragma once
// Niantic's .spz (versions 2 and 3, the gzip-compressed ones; docs/formats.md has the layout).
// One gzip stream holding a 16-byte little-endian header
//   uint32 magic "NGSP" | uint32 version | uint32 count | uint8 sh_degree | uint8 fractional_bits |
//   uint8 flags (1: antialiased, 2: extensions follow) | uint8 reserved
// and then each attribute for all Gaussians in turn: positions (3 x 24-bit signed fixed point),
// alphas (sigmoid(opacity) * 255), colours (f_dc * 0.15 * 255 + 127.5), scales ((log + 10) * 16),
// rotations (version 2: quaternion x y z as q * 127.5 + 127.5 with w >= 0; version 3: "smallest
// three", 2 bits for the index of the largest of x y z w and 10 bits (sign + 9) for each other one),
// SH bands 1.. (coefficient-major, channel inner, (byte - 128) / 128).
// The file stores the RUB axes of OpenGL/three.js; scenes here are in the RDF axes of the 3DGS PLY,
// so both directions negate y and z (and the quaternion's y z and the odd SH coefficients), as
// Niantic's library and splat-transform do.
// Version 4 (zstd, plain "NGSP" header) and version 1 (float16 positions) are refused with a message.
#include <cstdint>
#include <filesystem>

#include "cine/result.h"
#include "cine/scene.h"

namespace cine {

struct SpzReadInfo {
  uint32_t version = 0;       // 2 or 3
  int fractional_bits = 0;    // of the 24-bit fixed point positions
  bool antialiased = false;   // flag 1 (trained with mip-splatting's antialiasing; not used here)
  int stored_sh_degree = 0;   // a degree-4 file is read at degree 3 (band 4 dropped, with a notice)
};

// Every count is checked against what the file can hold before anything is allocated: count x
// bytes per Gaussian may not exceed deflate's largest ratio (1032) times the file's size, and no more
// is inflated than the header's Gaussians need (a decompression bomb stops there). Errors name the
// file, the attribute and the Gaussian or byte offset.
Result<SplatScene> read_spz(const std::filesystem::path& path, SpzReadInfo* info = nullptr);

// Writes version 3 (what Niantic's loader, splat-transform and the web viewers read), atomically:
// 12 fractional bits (fewer when the scene is wider than +-2048 units), SH band 1 with 5 bits and
// higher bands with 4 bits (Niantic's defaults). Fails on an inconsistent scene or a position past
// +-2^23 units.
Status write_spz(const std::filesystem::path& path, const SplatScene& scene);

}  // namespace cine
