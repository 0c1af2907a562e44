// The export engine on the real plant project (real physics, real renderer, real ffmpeg): a PNG
// sequence holds exactly the frames render_export_frame gives (bit for bit), an orbit changes the
// view while the loop repeats, MP4 and GIF hold the requested frame count, and a cancel or a bad
// request leaves no file.
#include "cine/gpu/export_loop.h"

#include <gtest/gtest.h>

#include "cine/gpu/child_process.h"
#include "test_support.h"

namespace cine::gpu {
namespace {
namespace fs = std::filesystem;

const Cinemagraph& plant_loop() {
  static const Cinemagraph c = [] {
    auto r = run_project(test::source_path("assets/plant.cine.json"), 4);
    EXPECT_TRUE(r.ok()) << r.message();
    return r.ok() ? std::move(*r) : Cinemagraph{};
  }();
  return c;
}

ExportRequest small_request(const fs::path& path) {
  ExportRequest r = export_request(plant_loop());
  r.path = path;
  r.width = 64;
  r.height = 48;
  return r;
}

std::vector<uint8_t> png_bytes(const fs::path& dir, int i) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05d.png", i);
  auto img = read_image(dir / name);
  EXPECT_TRUE(img.ok()) << img.message();
  return img.ok() ? to_rgb8(*img) : std::vector<uint8_t>{};
}

int ffprobe_frames(const fs::path& file) {
  auto probe = run_and_capture({"ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
                                "stream=nb_read_frames", "-of", "csv=p=0", file.string()});
  EXPECT_TRUE(probe.ok()) << probe.message();
  return probe.ok() ? std::atoi(probe->c_str()) : -1;
}

TEST(ExportLoop, PngSequenceIsExactlyTheEnginesFrames) {
  const Cinemagraph& c = plant_loop();
  ASSERT_EQ(c.loop.frames, 4);
  const fs::path dir = test::scratch_dir("export_png") / "frames";
  ExportRequest r = small_request(dir);
  r.frames = 8;  // two loops
  r.camera.mode = ExportCameraSettings::Mode::orbit;
  auto report = export_loop(c, r, RendererChoice::cpu);
  ASSERT_TRUE(report.ok()) << report.message();
  EXPECT_EQ(report->frames, 8);
  EXPECT_EQ(report->renderer, "cpu reference");

  auto renderer = FrameRenderer::create_cpu();
  SplatScene posed = c.playback;
  ASSERT_TRUE(renderer->set_scene(posed).ok());
  const ExportCameraPath path = export_camera_path(r.camera, c.project.camera, c.scene);
  std::vector<std::vector<uint8_t>> frames;
  for (int f = 0; f < 8; ++f) {
    auto frame = render_export_frame(c, r, path, *renderer, f, posed);
    ASSERT_TRUE(frame.ok()) << frame.message();
    frames.push_back(to_rgb8(frame->color));
    EXPECT_EQ(png_bytes(dir, f), frames.back()) << "frame " << f;
  }
  EXPECT_FALSE(fs::exists(dir / "frame_00008.png"));
  // Frame 4 shows loop frame 0 again, but the orbit has turned half way round.
  EXPECT_NE(frames[4], frames[0]);
}

TEST(ExportLoop, Mp4AndGifHoldTheRequestedFrames) {
  const fs::path dir = test::scratch_dir("export_video");
  for (const char* name : {"loop.mp4", "loop.gif"}) {
    ExportRequest r = small_request(dir / name);
    r.frames = 6;
    r.camera.mode = ExportCameraSettings::Mode::dolly;
    int progress_calls = 0;
    r.on_progress = [&](const VideoProgress& p) {
      ++progress_calls;
      EXPECT_EQ(p.total, 6);
    };
    auto report = export_loop(plant_loop(), r);
    ASSERT_TRUE(report.ok()) << report.message();
    EXPECT_EQ(progress_calls, 6);
    ASSERT_TRUE(fs::exists(dir / name));
    EXPECT_EQ(ffprobe_frames(dir / name), 6) << name;
  }
}

TEST(ExportLoop, CancelAndBadRequestsLeaveNoFile) {
  const fs::path dir = test::scratch_dir("export_cancel");
  std::atomic<bool> cancel{false};
  ExportRequest r = small_request(dir / "loop.mp4");
  r.frames = 20;
  r.cancel = &cancel;
  r.on_progress = [&](const VideoProgress& p) {
    if (p.frame == 2) cancel = true;
  };
  auto report = export_loop(plant_loop(), r, RendererChoice::cpu);
  ASSERT_FALSE(report.ok());
  EXPECT_NE(report.message().find("cancelled"), std::string::npos) << report.message();
  EXPECT_TRUE(fs::is_empty(dir)) << "a cancelled export left a file";

  ExportRequest bad = small_request(dir / "loop.mp4");
  bad.frames = 0;
  EXPECT_NE(export_loop(plant_loop(), bad, RendererChoice::cpu).message().find("frames"), std::string::npos);
  bad = small_request(dir / "loop.avi");
  EXPECT_FALSE(export_loop(plant_loop(), bad, RendererChoice::cpu).ok());
  bad = small_request(dir / "loop.mp4");
  bad.camera.mode = ExportCameraSettings::Mode::view;  // without a view
  EXPECT_FALSE(export_loop(plant_loop(), bad, RendererChoice::cpu).ok());
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(ExportLoop, FormatReplacesTheExtension) {
  EXPECT_EQ(with_format("out/plant.mp4", VideoFormat::gif), fs::path("out/plant.gif"));
  EXPECT_EQ(with_format("out/plant.mp4", VideoFormat::png_sequence), fs::path("out/plant"));
  EXPECT_EQ(with_format("out/frames/", VideoFormat::webm), fs::path("out/frames.webm"));
  EXPECT_EQ(*parse_video_format("png", "--format"), VideoFormat::png_sequence);
  EXPECT_FALSE(parse_video_format("avi", "--format").ok());
}

}  // namespace
}  // namespace cine::gpu
