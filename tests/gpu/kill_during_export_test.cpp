// Nothing is lost when the process dies mid-export (tests/support/kill_during_writes.h): a process
// encoding a video through the real ffmpeg, SIGKILLed at 20+ random moments, leaves the old video or
// the complete new one (byte for byte the same as an export that ran to the end), and the next
// export into that folder removes the dead export's temporary and ffmpeg log. Needs no OpenGL.
#include <gtest/gtest.h>

#include "cine/gpu/child_process.h"
#include "cine/gpu/video_encoder.h"
#include "kill_during_writes.h"

namespace {
namespace fs = std::filesystem;

// 6 frames of 32 x 32, a colour ramp that differs between the two versions.
std::vector<cine::Image> frames_of(int version) {
  std::vector<cine::Image> frames;
  for (int f = 0; f < 6; ++f) {
    cine::Image img(32, 32, 3);
    for (int y = 0; y < 32; ++y)
      for (int x = 0; x < 32; ++x) {
        img.at(x, y, 0) = float(x) / 31.f;
        img.at(x, y, 1) = float((y + 2 * f) % 32) / 31.f;
        img.at(x, y, 2) = version ? 0.9f : 0.1f;
      }
    frames.push_back(std::move(img));
  }
  return frames;
}

TEST(KillDuringExport, VideoExportLeavesTheOldOrTheNewFile) {
  if (!cine::gpu::run_and_capture({"ffmpeg", "-version"})) GTEST_SKIP() << "ffmpeg is not installed";
  const std::vector<cine::Image> frames[2] = {frames_of(0), frames_of(1)};
  // An export is mostly ffmpeg's start-up (~100 ms on a quiet machine): the kills come within 300 ms.
  cine::test::kill_during_writes(
      "video", "loop.mp4",
      [&](const fs::path& p, int v) { return cine::gpu::encode_video(p, cine::gpu::VideoFormat::mp4, frames[v], 24); },
      {.min_mid_write = 5, .max_delay_us = 300000});
}

}  // namespace
