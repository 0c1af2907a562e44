#pragma once
// The trajectory file (CINETRAJ, written by `cinesplat-cli simulate --out`): every loop frame's
// Gaussian positions and rotations in the scene file's order. Layout in docs/cli.md:
//   char[8] "CINETRAJ" | u32 version = 1 | u32 flags (bit 0 = rotations) | u64 n | u32 frames F |
//   f32 fps | f32 dt | u32 reserved | F x (n x 3 f32 positions, n x 4 f32 rotations w x y z)
// Little-endian, as every machine we build for.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <vector>

#include "cine/result.h"

namespace cine {

struct TrajectoryHeader {
  uint64_t gaussians = 0;  // n
  uint32_t frames = 0;     // F: the loop length; frame F would equal frame 0 and is not stored
  float fps = 24.f;        // playback rate
  float dt = 0.f;          // simulated seconds per frame
};

// Frame f's positions (n x 3) and rotations (n x 4) in file order.
using TrajectoryFrameSource = std::function<void(uint32_t frame, std::vector<float>& positions, std::vector<float>& rotations)>;

// Writes the file atomically; `frame_source` fills each frame in turn; `progress(done, total)` after each.
// A set `cancel` flag (Ctrl-C) stops it between frames with an error ending in "cancelled": the
// temporary is removed and the file that was at `path` is left as it was.
Status write_trajectory(const std::filesystem::path& path, const TrajectoryHeader& header,
                        const TrajectoryFrameSource& frame_source,
                        const std::function<void(int, int)>& progress = {},
                        const std::atomic<bool>* cancel = nullptr);

struct Trajectory {
  TrajectoryHeader header;
  std::vector<std::vector<float>> positions;  // F x (n x 3)
  std::vector<std::vector<float>> rotations;  // F x (n x 4)
};

// Reads and checks a whole file: the magic, the version, and that the size the header implies is
// the file's size (checked before anything is allocated).
Result<Trajectory> read_trajectory(const std::filesystem::path& path);

}  // namespace cine
