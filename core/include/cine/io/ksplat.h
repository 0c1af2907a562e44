#pragma once
// mkkellogg's GaussianSplats3D ".ksplat" (its SplatBuffer, version 0.1), read only; docs/formats.md
// has the layout. Little-endian: a 4096-byte header (uint8 version major, minor | uint32 max
// section count, section count, max splat count, splat count | uint16 compression level at byte 20
// | float32 scene centre | float32 SH min, max for level 2), one 1024-byte header per section, then
// each section's bucket table (levels 1, 2) and its splats, one fixed-size record each:
//   level 0: float32 centre xyz, scale xyz (linear), rotation wxyz, uint8 rgba, float32 SH
//   level 1: uint16 centre offsets within the splat's bucket, float16 scale and rotation, uint8
//            rgba, float16 SH
//   level 2: as level 1 with uint8 SH within the header's SH range
// SH degree 0..2, bands in the file channel-major per band (band 1: r r r g g g b b b).
// Positions are in the PLY's own axes (the viewer rotates at display time), so none are flipped.
#include <cstdint>
#include <filesystem>

#include "cine/result.h"
#include "cine/scene.h"

namespace cine {

struct KsplatReadInfo {
  int version_major = 0, version_minor = 0;
  int compression_level = 0;  // 0 float32, 1 float16 + bucketed positions, 2 as 1 with 8-bit SH
  size_t sections = 0;
};

// Every count and size in the headers is checked against the file's size before anything is
// allocated (the file must hold exactly what its headers describe). Colour and opacity are decoded
// as the viewer shows them (byte / 255). A scale of zero (what float16 makes of scales below 2^-24)
// is read as 2^-24. Errors name the file, the section and the splat or byte offset.
Result<SplatScene> read_ksplat(const std::filesystem::path& path, KsplatReadInfo* info = nullptr);

}  // namespace cine
