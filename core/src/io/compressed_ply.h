#pragma once
// PlayCanvas/SuperSplat compressed PLY (internal): chunks of 256 splats, each with min/max bounds,
// and quantised vertices (packed_position 11-10-11, packed_rotation 2+10-10-10 "smallest three",
// packed_scale 11-10-11 log-scale, packed_color 8-8-8-8), optional element sh of uchar f_rest_*.
#include "cine/io/ply.h"
#include "io/ply_format.h"

namespace cine::ply {

// True if the header has the compressed layout (an element chunk and packed_* vertex properties).
bool is_compressed(const Header& header);

// Decodes the data section (reader positioned at its start) into our raw convention: log scales,
// opacity logits, SH DC from colour via (c - 0.5) / C0.
Result<SplatScene> read_compressed(const std::string& file, const Header& header, DataReader& reader,
                                   PlyReadInfo* info);

}  // namespace cine::ply
