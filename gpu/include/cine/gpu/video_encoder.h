#pragma once
// Streaming export of a frame sequence to MP4 (H.264), GIF, WebM (VP9) or a PNG sequence.
// MP4 / GIF / WebM go through the `ffmpeg` program (rawvideo RGB24 on its stdin; see docs/video.md
// for why the program rather than libav*). Output is written under a temporary name beside the final
// one and renamed only by a successful finish(): a cancelled, failed or interrupted export never
// leaves a broken file under the final name. Needs no OpenGL.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "cine/image.h"
#include "cine/result.h"

namespace cine::gpu {

enum class VideoFormat { mp4, gif, webm, png_sequence };

// "mp4", "gif", "webm", "png" (sequence).
const char* video_format_name(VideoFormat format);
// From a file name: .mp4 .gif .webm; a name without extension or ending in '/' is a PNG sequence
// folder. Fails naming the path for anything else.
Result<VideoFormat> video_format_for_path(const std::filesystem::path& path);

// How MP4 / WebM (yuv420p, which needs even sizes) treat an odd width or height.
enum class EvenSize {
  pad,   // add one black column / row at the right / bottom
  crop,  // drop the last column / row
};

struct VideoProgress {
  int frame = 0;          // frames written so far (1-based after the first add_frame)
  int total = 0;          // expected frames (0 = unknown)
  double elapsed_s = 0;   // since open()
  double eta_s = -1;      // estimated seconds left; -1 when total is unknown
};

struct VideoOptions {
  int total_frames = 0;             // expected frame count, for progress (0 = unknown)
  EvenSize even_size = EvenSize::pad;
  int crf = 18;                     // H.264 quality (lower = better); VP9 uses vp9_crf
  int vp9_crf = 30;
  std::function<void(const VideoProgress&)> on_progress;  // after every frame
  const std::atomic<bool>* cancel_flag = nullptr;         // when set, add_frame cancels the export
};

class VideoEncoder {
 public:
  VideoEncoder();
  ~VideoEncoder();  // an export that was not finished is cancelled (temporary removed)
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  // Starts an export of width x height frames at fps frames per second.
  Status open(const std::filesystem::path& path, VideoFormat format, int width, int height, double fps,
              VideoOptions options = {});
  // One frame: RGB8 (height x width x 3, top row first), or an Image with 3 or 4 channels in [0,1]
  // (alpha dropped). Fails if the frame's size differs from open()'s, or the export was cancelled
  // (then the temporary is already gone).
  Status add_frame(const uint8_t* rgb8, size_t size_bytes);
  Status add_frame(const Image& image);
  // Ends the stream, waits for the encoder, renames the temporary to the final name.
  Status finish();
  // Abandons the export: stops the encoder, removes the temporary. Safe to call at any time.
  void cancel();

  bool is_open() const;
  int frames_written() const;
  // The size frames are stored at (MP4 / WebM: made even by options.even_size).
  int output_width() const;
  int output_height() const;
  std::filesystem::path temporary_path() const;

 private:
  struct State;
  std::unique_ptr<State> s_;
};

// Convenience: encodes a whole sequence of frames.
Status encode_video(const std::filesystem::path& path, VideoFormat format, const std::vector<Image>& frames,
                    double fps, VideoOptions options = {});

}  // namespace cine::gpu
