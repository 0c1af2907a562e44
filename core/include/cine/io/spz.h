#pragma once
// Niantic's .spz, versions 2 and 3 (gzip) read and written, version 4 (zstd) read; docs/formats.md
// has the layout. Versions 2 and 3: one gzip stream holding a 16-byte little-endian header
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
// Version 4 (nianticlabs/spz's extensions/spz-v4.ksy): the file starts with a plain 32-byte header,
// the 16 above with version 4 and then uint8 stream count | uint32 table offset | 12 reserved;
// at that offset a table of (uint64 compressed, uint64 inflated) sizes, then one zstd stream per
// attribute in the same order, the SH stream absent at degree 0. Extension records (flag 2,
// between the header and the table) are skipped. Version 1 (float16 positions) is refused.
#include <cstdint>
#include <filesystem>

#include "cine/result.h"
#include "cine/scene.h"

namespace cine {

struct SpzReadInfo {
  uint32_t version = 0;       // 2, 3 or 4
  int fractional_bits = 0;    // of the 24-bit fixed point positions
  bool antialiased = false;   // flag 1 (trained with mip-splatting's antialiasing; not used here)
  int stored_sh_degree = 0;   // a degree-4 file is read at degree 3 (band 4 dropped, with a notice)
};

// Every count is checked against what the file can hold before anything is allocated: count x
// bytes per Gaussian may not exceed deflate's largest ratio (1032) times the file's size (v4: each
// stream's table sizes must be what the count needs, inside the file, within zstd's largest ratio,
// 43691), and no more is inflated than the header's Gaussians need (a decompression bomb stops
// there). Errors name the file, the attribute and the Gaussian or byte offset.
Result<SplatScene> read_spz(const std::filesystem::path& path, SpzReadInfo* info = nullptr);

// Writes version 3 (what Niantic's loader, splat-transform and the web viewers read), atomically:
// 12 fractional bits (fewer when the scene is wider than +-2048 units), SH band 1 with 5 bits and
// higher bands with 4 bits (Niantic's defaults). Fails on an inconsistent scene or a position past
// +-2^23 units.
Status write_spz(const std::filesystem::path& path, const SplatScene& scene);

}  // namespace cine
