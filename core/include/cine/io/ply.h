#pragma once
// The 3DGS PLY format (see ../shared/DESIGN.md §3): vertex properties x y z [nx ny nz] f_dc_0..2
// f_rest_* opacity scale_0..2 rot_0..3, read by name in any order, in ASCII or binary (either byte
// order), any scalar type (float, double, integers). PlayCanvas/SuperSplat compressed PLY files
// (element chunk + packed_* vertex properties) are recognised and decoded too (read-only).
#include <filesystem>
#include <string>
#include <vector>

#include "cine/result.h"
#include "cine/scene.h"

namespace cine {

struct PlyReadInfo {
  std::string format;                           // "binary_little_endian", "binary_big_endian", "ascii"
  std::string layout;                           // "3dgs" or "compressed" (PlayCanvas/SuperSplat chunked)
  bool has_normals = false;                     // nx ny nz present (they are not kept)
  std::vector<std::string> ignored_properties;  // vertex properties not part of the 3DGS layout (dropped)
  std::vector<std::string> skipped_elements;    // other elements, e.g. "face (12 rows)" (not read)
};

// Reads a 3DGS PLY (or a compressed PLY). Quaternions are normalised (a quaternion already of unit
// length to float precision is kept bit-exactly); everything else is kept exactly as stored.
// Errors name the file and the header line, byte offset or vertex index and property.
Result<SplatScene> read_splat_ply(const std::filesystem::path& path, PlyReadInfo* info = nullptr);

// Writes the standard binary little-endian 3DGS layout (normals as zeros, f_rest for the scene's
// degree: 62 floats per vertex at degree 3, 17 at degree 0), atomically. Fails on an inconsistent scene.
Status write_splat_ply(const std::filesystem::path& path, const SplatScene& scene);

}  // namespace cine
