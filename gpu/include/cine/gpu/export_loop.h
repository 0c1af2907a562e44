#pragma once
// The export engine shared by `cinesplat-cli animate` and the editor's export dialog: poses each
// frame of a simulated loop (cine/project/cinemagraph.h), renders it from the export camera
// (cine/project/export_camera.h) with a FrameRenderer, and streams it to the video encoder (MP4,
// GIF with a palette pass, WebM, PNG sequence). Progress after every frame and a cancel flag, so
// the editor runs it on a worker thread; a cancelled or failed export leaves no file.
#include <atomic>
#include <filesystem>
#include <functional>
#include <string>

#include "cine/gpu/frame_renderer.h"
#include "cine/gpu/video_encoder.h"
#include "cine/project/cinemagraph.h"
#include "cine/project/export_camera.h"

namespace cine::gpu {

// What to export; export_request(c) fills it from the project's export and render sections.
struct ExportRequest {
  std::filesystem::path path;   // .mp4 .gif .webm, or a folder (no extension / trailing '/') for PNGs
  int width = 0, height = 0;    // frame size
  int frames = 0;               // video frames; loop frame f % loop.frames is shown at frame f
  int crf = 18;                 // H.264 quality (lower = better)
  ExportCameraSettings camera;
  Eigen::Vector3f background = Eigen::Vector3f::Ones();
  std::function<void(const VideoProgress&)> on_progress;  // after every frame (on the exporting thread)
  const std::atomic<bool>* cancel = nullptr;              // set: the export stops, nothing is written
};
// From c.project: the export path resolved against the project file, export size (else the render
// size), frames (else one loop), crf, camera and the render background.
ExportRequest export_request(const Cinemagraph& c);

// The path with its extension replaced to give `format` (png: the extension dropped, a folder).
std::filesystem::path with_format(const std::filesystem::path& path, VideoFormat format);
Result<VideoFormat> parse_video_format(const std::string& text, const std::string& what);  // mp4 gif webm png

struct ExportReport {
  std::filesystem::path path;
  VideoFormat format = VideoFormat::mp4;
  int frames = 0, width = 0, height = 0;
  double fps = 0, seconds = 0;
  std::string renderer;
};

// Renders frame f of the export into `out` (the CPU renderer's float image) with `posed` as the
// scratch posed scene (a copy of c.playback, given to renderer.set_scene). What export_loop encodes.
Result<FrameOutput> render_export_frame(const Cinemagraph& c, const ExportRequest& request, const ExportCameraPath& path,
                                        FrameRenderer& renderer, int frame, SplatScene& posed);

// The whole export. `renderer` may be shared with a viewer only on the thread that owns it.
Result<ExportReport> export_loop(const Cinemagraph& c, const ExportRequest& request, FrameRenderer& renderer);
// With a renderer made for the export (FrameRenderer::create(choice) on the calling thread).
Result<ExportReport> export_loop(const Cinemagraph& c, const ExportRequest& request,
                                 RendererChoice choice = RendererChoice::automatic);

}  // namespace cine::gpu
