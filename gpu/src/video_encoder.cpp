#include "cine/gpu/video_encoder.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <regex>
#include <vector>

#include "cine/atomic_file.h"
#include "cine/gpu/child_process.h"

namespace cine::gpu {
namespace fs = std::filesystem;

const char* video_format_name(VideoFormat format) {
  switch (format) {
    case VideoFormat::mp4: return "mp4";
    case VideoFormat::gif: return "gif";
    case VideoFormat::webm: return "webm";
    case VideoFormat::png_sequence: return "png";
  }
  return "?";
}

Result<VideoFormat> video_format_for_path(const fs::path& path) {
  const std::string s = path.string();
  if (s.empty()) return fail("empty output path");
  if (s.back() == '/' || !path.has_extension()) return VideoFormat::png_sequence;
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == ".mp4") return VideoFormat::mp4;
  if (ext == ".gif") return VideoFormat::gif;
  if (ext == ".webm") return VideoFormat::webm;
  return fail(s, ": unknown video format '", ext,
              "' (expected .mp4, .gif, .webm, or a folder name for a PNG sequence)");
}

namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

bool needs_even(VideoFormat f) { return f == VideoFormat::mp4 || f == VideoFormat::webm; }

// Frames of a PNG sequence: frame_00000.png, frame_00001.png, ...
fs::path png_frame_name(const fs::path& folder, int index) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05d.png", index);
  return folder / name;
}

bool holds_only_png_frames(const fs::path& folder) {
  static const std::regex frame_re("frame_[0-9]+\\.png");
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec))
    if (!std::regex_match(e.path().filename().string(), frame_re)) return false;
  return !ec;
}

}  // namespace

struct VideoEncoder::State {
  fs::path path, tmp, log;
  VideoFormat format = VideoFormat::mp4;
  int width = 0, height = 0, out_width = 0, out_height = 0;
  double fps = 0;
  VideoOptions options;
  ChildProcess ffmpeg;
  int frames = 0;
  bool open = false;
  std::chrono::steady_clock::time_point started;
  std::vector<uint8_t> scratch;  // RGB8 conversion of Image frames
};

VideoEncoder::VideoEncoder() : s_(std::make_unique<State>()) {}
VideoEncoder::~VideoEncoder() { cancel(); }

bool VideoEncoder::is_open() const { return s_->open; }
int VideoEncoder::frames_written() const { return s_->frames; }
int VideoEncoder::output_width() const { return s_->out_width; }
int VideoEncoder::output_height() const { return s_->out_height; }
fs::path VideoEncoder::temporary_path() const { return s_->tmp; }

Status VideoEncoder::open(const fs::path& path, VideoFormat format, int width, int height, double fps,
                          VideoOptions options) {
  if (s_->open) return fail(path.string(), ": encoder already open for ", s_->path.string());
  if (width < 1 || height < 1 || width > 16384 || height > 16384)
    return fail(path.string(), ": frame size ", width, "x", height, " out of range (1..16384)");
  if (!(fps > 0 && fps <= 1000)) return fail(path.string(), ": frame rate ", number(fps), " out of range (0..1000]");
  s_ = std::make_unique<State>();
  State& s = *s_;
  s.path = path;
  s.format = format;
  s.width = width;
  s.height = height;
  s.fps = fps;
  s.options = std::move(options);
  s.out_width = width;
  s.out_height = height;
  if (needs_even(format)) {
    const bool pad = s.options.even_size == EvenSize::pad;
    if (width % 2) s.out_width += pad ? 1 : -1;
    if (height % 2) s.out_height += pad ? 1 : -1;
    if (s.out_width < 2 || s.out_height < 2)
      return fail(path.string(), ": frame size ", width, "x", height, " too small for ", video_format_name(format));
  }
  fs::path target = path;
  if (format == VideoFormat::png_sequence && target.filename().empty()) target = target.parent_path();
  s.path = target;
  s.tmp = temporary_path_for(target);
  std::error_code ec;
  if (target.has_parent_path() && !fs::is_directory(target.parent_path(), ec))
    return fail(target.string(), ": folder ", target.parent_path().string(), " does not exist");
  remove_stale_temporaries(target);  // those of a killed export (an ffmpeg still finishing one writes to no name)
  fs::remove_all(s.tmp, ec);
  if (format == VideoFormat::png_sequence) {
    if (!fs::create_directory(s.tmp, ec)) return fail(target.string(), ": cannot create ", s.tmp.string(), ": ", ec.message());
  } else {
    s.log = s.tmp;
    s.log += ".log";
    std::vector<std::string> args = {
        "ffmpeg", "-hide_banner", "-nostdin", "-loglevel", "error", "-y",
        "-f", "rawvideo", "-pix_fmt", "rgb24", "-video_size", std::to_string(width) + "x" + std::to_string(height),
        "-framerate", number(fps), "-i", "pipe:0", "-an"};
    const std::string size = std::to_string(s.out_width) + ":" + std::to_string(s.out_height);
    const bool resize = s.out_width != width || s.out_height != height;
    const std::string even_filter =
        s.options.even_size == EvenSize::pad ? "pad=" + size + ":0:0:black" : "crop=" + size + ":0:0";
    if (format == VideoFormat::mp4) {
      if (resize) args.insert(args.end(), {"-vf", even_filter});
      args.insert(args.end(), {"-c:v", "libx264", "-preset", "medium", "-crf", std::to_string(s.options.crf),
                               "-profile:v", "high", "-pix_fmt", "yuv420p", "-movflags", "+faststart", "-f", "mp4"});
    } else if (format == VideoFormat::webm) {
      if (resize) args.insert(args.end(), {"-vf", even_filter});
      args.insert(args.end(), {"-c:v", "libvpx-vp9", "-crf", std::to_string(s.options.vp9_crf), "-b:v", "0",
                               "-pix_fmt", "yuv420p", "-deadline", "good", "-cpu-used", "4", "-row-mt", "1",
                               "-f", "webm"});
    } else {
      // One palette for the whole loop, computed from all its frames, so colours do not flicker.
      args.insert(args.end(), {"-vf", "split[a][b];[a]palettegen=stats_mode=full[p];[b][p]paletteuse=dither=sierra2_4a",
                               "-loop", "0", "-f", "gif"});
    }
    args.push_back(s.tmp.string());
    Status started = s.ffmpeg.start(args, s.log);
    if (!started) {
      fs::remove(s.log, ec);
      return fail(target.string(), ": ", started.message());
    }
  }
  s.open = true;
  s.started = std::chrono::steady_clock::now();
  return ok_status();
}

Status VideoEncoder::add_frame(const uint8_t* rgb8, size_t size_bytes) {
  State& s = *s_;
  if (!s.open) return fail("video export: add_frame without an open export");
  if (s.options.cancel_flag && s.options.cancel_flag->load()) {
    const fs::path path = s.path;
    cancel();
    return fail(path.string(), ": export cancelled");
  }
  const size_t expected = size_t(s.width) * size_t(s.height) * 3;
  if (size_bytes != expected)
    return fail(s.path.string(), ": frame ", s.frames, " has ", size_bytes, " bytes, expected ", expected, " (",
                s.width, "x", s.height, " RGB8)");
  if (s.format == VideoFormat::png_sequence) {
    Image img(s.width, s.height, 3);
    for (size_t i = 0; i < expected; ++i) img.pixels[i] = float(rgb8[i]) / 255.f;
    Status w = write_png(png_frame_name(s.tmp, s.frames), img);
    if (!w) {
      cancel();
      return w;
    }
  } else {
    Status w = s.ffmpeg.write_all(rgb8, size_bytes);
    if (!w) {
      s.ffmpeg.close_and_wait();
      const std::string msg = s.path.string() + ": ffmpeg: " + tail_of_file(s.log);
      cancel();
      return fail(msg);
    }
  }
  ++s.frames;
  if (s.options.on_progress) {
    VideoProgress p;
    p.frame = s.frames;
    p.total = s.options.total_frames;
    p.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - s.started).count();
    if (p.total > 0) p.eta_s = p.elapsed_s / p.frame * std::max(0, p.total - p.frame);
    s.options.on_progress(p);
  }
  return ok_status();
}

Status VideoEncoder::add_frame(const Image& image) {
  if (image.channels != 3 && image.channels != 4)
    return fail(s_->path.string(), ": frame ", s_->frames, " has ", image.channels, " channels, expected 3 or 4");
  if (image.width != s_->width || image.height != s_->height)
    return fail(s_->path.string(), ": frame ", s_->frames, " is ", image.width, "x", image.height, ", expected ",
                s_->width, "x", s_->height);
  std::vector<uint8_t>& rgb = s_->scratch;
  rgb.resize(size_t(image.width) * image.height * 3);
  const size_t n = size_t(image.width) * image.height;
  for (size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      const float v = std::clamp(image.pixels[i * image.channels + c], 0.f, 1.f);
      rgb[i * 3 + c] = uint8_t(std::floor(v * 255.f + 0.5f));  // as write_png / to_rgb8 round
    }
  return add_frame(rgb.data(), rgb.size());
}

Status VideoEncoder::finish() {
  State& s = *s_;
  if (!s.open) return fail("video export: finish without an open export");
  if (s.frames == 0) {
    const fs::path path = s.path;
    cancel();
    return fail(path.string(), ": no frames to export");
  }
  std::error_code ec;
  if (s.format == VideoFormat::png_sequence) {
    if (fs::exists(s.path, ec)) {
      if (!fs::is_directory(s.path, ec) || !holds_only_png_frames(s.path)) {
        const fs::path path = s.path;
        cancel();
        return fail(path.string(), ": exists and is not a folder of frame_NNNNN.png files; not replacing it");
      }
      fs::remove_all(s.path, ec);
    }
  } else {
    const int status = s.ffmpeg.close_and_wait();
    if (status != 0) {
      const std::string msg = s.path.string() + ": ffmpeg failed (exit status " + std::to_string(status) +
                              "): " + tail_of_file(s.log);
      cancel();
      return fail(msg);
    }
    fs::remove(s.log, ec);
  }
  fs::rename(s.tmp, s.path, ec);
  if (ec) {
    const std::string msg = s.path.string() + ": cannot rename the finished export: " + ec.message();
    cancel();
    return fail(msg);
  }
  s.open = false;
  return ok_status();
}

void VideoEncoder::cancel() {
  State& s = *s_;
  if (s.ffmpeg.running()) s.ffmpeg.kill_now();
  std::error_code ec;
  if (s.open) {
    fs::remove_all(s.tmp, ec);
    if (!s.log.empty()) fs::remove(s.log, ec);
  }
  s.open = false;
}

Status encode_video(const fs::path& path, VideoFormat format, const std::vector<Image>& frames, double fps,
                    VideoOptions options) {
  if (frames.empty()) return fail(path.string(), ": no frames to export");
  if (options.total_frames == 0) options.total_frames = int(frames.size());
  VideoEncoder enc;
  Status s = enc.open(path, format, frames[0].width, frames[0].height, fps, std::move(options));
  if (!s) return s;
  for (const Image& f : frames) {
    s = enc.add_frame(f);
    if (!s) return s;
  }
  return enc.finish();
}

}  // namespace cine::gpu
