// Video export through the real ffmpeg: frame counts, codecs and loop flags checked with ffprobe,
// and every frame decoded back to check it is the frame that was sent (no duplicate or dropped frame
// at the loop seam). Needs no OpenGL.
#include "cine/gpu/video_encoder.h"

#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cine/gpu/child_process.h"
#include "test_support.h"

namespace {
namespace fs = std::filesystem;
using cine::Image;
using cine::gpu::VideoEncoder;
using cine::gpu::VideoFormat;

constexpr int kBits = 6;  // frame index coded in 6 vertical bars: up to 64 frames

// Frame `index`: kBits vertical bars, bright where the index has a 1 bit, on a tint that also varies.
Image numbered_frame(int index, int w, int h) {
  Image img(w, h, 3);
  const int bar = w / kBits;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int b = std::min(x / bar, kBits - 1);
      const bool on = (index >> b) & 1;
      img.at(x, y, 0) = on ? 0.9f : 0.1f;
      img.at(x, y, 1) = on ? 0.85f : 0.15f;
      img.at(x, y, 2) = 0.2f + 0.6f * float(index % 4) / 3.f;
    }
  return img;
}

// Reads the index back from the centre of each bar of a decoded RGB8 frame.
int decode_index(const uint8_t* rgb, int w, int h) {
  const int bar = w / kBits;
  int index = 0;
  for (int b = 0; b < kBits; ++b) {
    double sum = 0;
    int n = 0;
    for (int y = h / 4; y < 3 * h / 4; ++y)
      for (int x = b * bar + bar / 4; x < b * bar + 3 * bar / 4; ++x) {
        sum += rgb[(size_t(y) * w + x) * 3];
        ++n;
      }
    if (sum / n > 128) index |= 1 << b;
  }
  return index;
}

nlohmann::json probe(const fs::path& file) {
  auto out = cine::gpu::run_and_capture({"ffprobe", "-v", "error", "-select_streams", "v:0", "-count_frames",
                                         "-show_entries",
                                         "stream=codec_name,profile,pix_fmt,width,height,r_frame_rate,nb_read_frames",
                                         "-of", "json", file.string()});
  EXPECT_TRUE(out.ok()) << (out ? "" : out.message());
  if (!out) return {};
  return nlohmann::json::parse(*out)["streams"][0];
}

// All frames of a video, decoded to RGB8 without any frame-rate conversion.
std::vector<std::vector<uint8_t>> decode_frames(const fs::path& file, int w, int h) {
  auto out = cine::gpu::run_and_capture({"ffmpeg", "-v", "error", "-nostdin", "-i", file.string(), "-fps_mode",
                                         "passthrough", "-f", "rawvideo", "-pix_fmt", "rgb24", "pipe:1"});
  EXPECT_TRUE(out.ok()) << (out ? "" : out.message());
  std::vector<std::vector<uint8_t>> frames;
  if (!out) return frames;
  const size_t size = size_t(w) * h * 3;
  EXPECT_EQ(out->size() % size, 0u);
  for (size_t at = 0; at + size <= out->size(); at += size)
    frames.emplace_back(out->begin() + std::ptrdiff_t(at), out->begin() + std::ptrdiff_t(at + size));
  return frames;
}

void export_numbered(const fs::path& file, VideoFormat format, int n, int w, int h, double fps) {
  std::vector<Image> frames;
  for (int i = 0; i < n; ++i) frames.push_back(numbered_frame(i, w, h));
  auto s = cine::gpu::encode_video(file, format, frames, fps);
  ASSERT_TRUE(s.ok()) << s.message();
}

void expect_each_frame_once(const fs::path& file, int n, int w, int h) {
  const auto frames = decode_frames(file, w, h);
  ASSERT_EQ(int(frames.size()), n);
  for (int i = 0; i < n; ++i) EXPECT_EQ(decode_index(frames[size_t(i)].data(), w, h), i) << "frame " << i;
}

std::string read_bytes(const fs::path& file) {
  std::ifstream f(file, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

bool no_leftovers(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp-") != std::string::npos) return false;
  return true;
}

TEST(VideoEncoder, Mp4IsH264HighYuv420pWithEveryFrameOnce) {
  const fs::path dir = cine::test::scratch_dir("video_mp4");
  const fs::path file = dir / "loop.mp4";
  export_numbered(file, VideoFormat::mp4, 12, 96, 48, 24);
  const auto info = probe(file);
  EXPECT_EQ(info["codec_name"], "h264");
  EXPECT_EQ(info["profile"], "High");
  EXPECT_EQ(info["pix_fmt"], "yuv420p");
  EXPECT_EQ(info["r_frame_rate"], "24/1");
  EXPECT_EQ(info["nb_read_frames"], "12");
  expect_each_frame_once(file, 12, 96, 48);
  // +faststart: the index (moov) precedes the media data, so browsers can play while downloading.
  const std::string bytes = read_bytes(file);
  ASSERT_NE(bytes.find("moov"), std::string::npos);
  EXPECT_LT(bytes.find("moov"), bytes.find("mdat"));
  EXPECT_TRUE(no_leftovers(dir));
}

TEST(VideoEncoder, OddSizesArePaddedOrCroppedToEven) {
  const fs::path dir = cine::test::scratch_dir("video_even");
  VideoEncoder pad;
  ASSERT_TRUE(pad.open(dir / "pad.mp4", VideoFormat::mp4, 61, 33, 10).ok());
  EXPECT_EQ(pad.output_width(), 62);
  EXPECT_EQ(pad.output_height(), 34);
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(pad.add_frame(numbered_frame(i, 61, 33)).ok());
  ASSERT_TRUE(pad.finish().ok());
  EXPECT_EQ(probe(dir / "pad.mp4")["width"], 62);
  EXPECT_EQ(probe(dir / "pad.mp4")["height"], 34);

  VideoEncoder crop;
  cine::gpu::VideoOptions o;
  o.even_size = cine::gpu::EvenSize::crop;
  ASSERT_TRUE(crop.open(dir / "crop.webm", VideoFormat::webm, 61, 33, 10, o).ok());
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(crop.add_frame(numbered_frame(i, 61, 33)).ok());
  ASSERT_TRUE(crop.finish().ok());
  EXPECT_EQ(probe(dir / "crop.webm")["width"], 60);
  EXPECT_EQ(probe(dir / "crop.webm")["height"], 32);
}

TEST(VideoEncoder, WebmIsVp9WithEveryFrameOnce) {
  const fs::path dir = cine::test::scratch_dir("video_webm");
  const fs::path file = dir / "loop.webm";
  export_numbered(file, VideoFormat::webm, 10, 96, 48, 30);
  const auto info = probe(file);
  EXPECT_EQ(info["codec_name"], "vp9");
  EXPECT_EQ(info["pix_fmt"], "yuv420p");
  EXPECT_EQ(info["r_frame_rate"], "30/1");
  EXPECT_EQ(info["nb_read_frames"], "10");
  expect_each_frame_once(file, 10, 96, 48);
}

TEST(VideoEncoder, GifLoopsForeverWithEveryFrameOnce) {
  const fs::path dir = cine::test::scratch_dir("video_gif");
  const fs::path file = dir / "loop.gif";
  export_numbered(file, VideoFormat::gif, 12, 96, 48, 25);  // GIF delays are 1/100 s: 25 fps = 4
  const auto info = probe(file);
  EXPECT_EQ(info["codec_name"], "gif");
  EXPECT_EQ(info["nb_read_frames"], "12");
  EXPECT_EQ(info["r_frame_rate"], "25/1");
  expect_each_frame_once(file, 12, 96, 48);
  // Loop flag: the NETSCAPE2.0 application extension with a loop count of 0 (= forever).
  const std::string bytes = read_bytes(file);
  const size_t at = bytes.find("NETSCAPE2.0");
  ASSERT_NE(at, std::string::npos) << "no loop extension: the GIF would play once";
  ASSERT_GT(bytes.size(), at + 15);
  EXPECT_EQ(uint8_t(bytes[at + 11]), 3);  // sub-block size
  EXPECT_EQ(uint8_t(bytes[at + 12]), 1);  // sub-block id: loop count follows
  EXPECT_EQ(uint8_t(bytes[at + 13]) | (uint8_t(bytes[at + 14]) << 8), 0);
}

TEST(VideoEncoder, PngSequenceHoldsTheExactFrames) {
  const fs::path dir = cine::test::scratch_dir("video_png");
  const fs::path folder = dir / "frames";
  export_numbered(folder, VideoFormat::png_sequence, 5, 24, 12, 24);
  int count = 0;
  for (const auto& e : fs::directory_iterator(folder)) (void)e, ++count;
  EXPECT_EQ(count, 5);
  for (int i = 0; i < 5; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", i);
    auto img = cine::read_image(folder / name);
    ASSERT_TRUE(img.ok()) << img.message();
    EXPECT_EQ(cine::to_rgb8(*img), cine::to_rgb8(numbered_frame(i, 24, 12)));
  }
  EXPECT_TRUE(no_leftovers(dir));
}

TEST(VideoEncoder, CancelLeavesNothingUnderTheFinalNameAndKeepsAnOldFile) {
  const fs::path dir = cine::test::scratch_dir("video_cancel");
  const fs::path file = dir / "loop.mp4";
  { std::ofstream(file) << "previous export"; }
  std::atomic<bool> cancel{false};
  cine::gpu::VideoOptions o;
  o.cancel_flag = &cancel;
  VideoEncoder enc;
  ASSERT_TRUE(enc.open(file, VideoFormat::mp4, 32, 32, 24, o).ok());
  ASSERT_TRUE(enc.add_frame(numbered_frame(0, 32, 32)).ok());
  ASSERT_TRUE(enc.add_frame(numbered_frame(1, 32, 32)).ok());
  cancel = true;
  auto s = enc.add_frame(numbered_frame(2, 32, 32));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("cancelled"), std::string::npos);
  EXPECT_FALSE(enc.is_open());
  EXPECT_EQ(read_bytes(file), "previous export");
  EXPECT_TRUE(no_leftovers(dir));

  // An export abandoned without finish() (an exception, an early return) leaves nothing either.
  {
    VideoEncoder dropped;
    ASSERT_TRUE(dropped.open(dir / "dropped.gif", VideoFormat::gif, 32, 32, 10).ok());
    ASSERT_TRUE(dropped.add_frame(numbered_frame(0, 32, 32)).ok());
  }
  EXPECT_FALSE(fs::exists(dir / "dropped.gif"));
  EXPECT_TRUE(no_leftovers(dir));
}

TEST(VideoEncoder, ReportsProgressWithEta) {
  const fs::path dir = cine::test::scratch_dir("video_progress");
  std::vector<cine::gpu::VideoProgress> seen;
  cine::gpu::VideoOptions o;
  o.total_frames = 4;
  o.on_progress = [&](const cine::gpu::VideoProgress& p) { seen.push_back(p); };
  std::vector<Image> frames;
  for (int i = 0; i < 4; ++i) frames.push_back(numbered_frame(i, 16, 16));
  ASSERT_TRUE(cine::gpu::encode_video(dir / "p.gif", VideoFormat::gif, frames, 10, o).ok());
  ASSERT_EQ(seen.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(seen[size_t(i)].frame, i + 1);
    EXPECT_EQ(seen[size_t(i)].total, 4);
    EXPECT_GE(seen[size_t(i)].eta_s, 0);
  }
  EXPECT_EQ(seen.back().eta_s, 0);
  EXPECT_GE(seen.back().elapsed_s, seen.front().elapsed_s);
}

TEST(VideoEncoder, RejectsBadInputWithClearMessages) {
  const fs::path dir = cine::test::scratch_dir("video_bad");
  VideoEncoder enc;
  auto bad_size = enc.open(dir / "x.mp4", VideoFormat::mp4, 0, 10, 24);
  ASSERT_FALSE(bad_size.ok());
  EXPECT_NE(bad_size.message().find("0x10"), std::string::npos);
  EXPECT_FALSE(enc.open(dir / "x.mp4", VideoFormat::mp4, 16, 16, 0).ok());
  EXPECT_FALSE(enc.open(dir / "missing-folder" / "x.mp4", VideoFormat::mp4, 16, 16, 24).ok());
  ASSERT_TRUE(enc.open(dir / "x.mp4", VideoFormat::mp4, 16, 16, 24).ok());
  auto wrong = enc.add_frame(numbered_frame(0, 8, 8));
  ASSERT_FALSE(wrong.ok());
  EXPECT_NE(wrong.message().find("expected 16x16"), std::string::npos);
  enc.cancel();
  EXPECT_FALSE(fs::exists(dir / "x.mp4"));

  EXPECT_EQ(*cine::gpu::video_format_for_path("a/b.MP4"), VideoFormat::mp4);
  EXPECT_EQ(*cine::gpu::video_format_for_path("a/b.gif"), VideoFormat::gif);
  EXPECT_EQ(*cine::gpu::video_format_for_path("a/b.webm"), VideoFormat::webm);
  EXPECT_EQ(*cine::gpu::video_format_for_path("a/frames/"), VideoFormat::png_sequence);
  auto unknown = cine::gpu::video_format_for_path("a/b.avi");
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.message().find(".avi"), std::string::npos);
}

}  // namespace
