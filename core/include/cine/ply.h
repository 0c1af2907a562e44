#pragma once
// The 3DGS PLY format (see ../shared/DESIGN.md §3): vertex properties x y z [nx ny nz] f_dc_0..2
// f_rest_* opacity scale_0..2 rot_0..3, read by name in any order.
#include <filesystem>
#include <string>
#include <vector>

#include "cine/result.h"
#include "cine/scene.h"

namespace cine {

struct PlyReadInfo {
  std::string format;                       // "binary_little_endian", "binary_big_endian", "ascii"
  std::vector<std::string> ignored_properties;  // vertex properties not part of the 3DGS layout
};

// Reads a 3DGS PLY. Quaternions are normalised; everything else is kept exactly as stored.
Result<SplatScene> read_splat_ply(const std::filesystem::path& path, PlyReadInfo* info = nullptr);

// Writes the standard binary little-endian 3DGS layout (normals as zeros, f_rest for the scene's
// degree), atomically.
Status write_splat_ply(const std::filesystem::path& path, const SplatScene& scene);

}  // namespace cine
