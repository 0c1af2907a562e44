#pragma once
// Binary training checkpoints: parameters, Adam moments and step, densification statistics, RNG and
// view order, iteration. Written atomically; little-endian float32/int arrays after a fixed header.
#include <filesystem>

#include "cine/result.h"

namespace cine::recon {

struct Trainer;

Status save_checkpoint(const std::filesystem::path& path, const Trainer& trainer);
// Restores the state into `trainer` (whose config is kept); errors name the file and byte offset.
Status load_checkpoint(const std::filesystem::path& path, Trainer& trainer);

}  // namespace cine::recon
