#include "cine/gpu/export_loop.h"

#include <chrono>

namespace cine::gpu {

ExportRequest export_request(const Cinemagraph& c) {
  const Project& p = c.project;
  ExportRequest r;
  r.path = project_relative(c.project_path, p.export_settings.path);
  r.width = p.export_settings.width > 0 ? p.export_settings.width : p.render.width;
  r.height = p.export_settings.height > 0 ? p.export_settings.height : p.render.height;
  r.frames = p.export_settings.frames > 0 ? p.export_settings.frames : c.loop.frames;
  r.crf = p.export_settings.crf;
  r.camera = p.export_settings.camera;
  r.background = p.render.background;
  return r;
}

std::filesystem::path with_format(const std::filesystem::path& path, VideoFormat format) {
  std::filesystem::path out = path;
  std::string s = out.string();
  while (s.size() > 1 && s.back() == '/') s.pop_back();
  out = s;
  if (format == VideoFormat::png_sequence) return out.replace_extension();
  return out.replace_extension(std::string(".") + video_format_name(format));
}

Result<VideoFormat> parse_video_format(const std::string& text, const std::string& what) {
  for (VideoFormat f : {VideoFormat::mp4, VideoFormat::gif, VideoFormat::webm, VideoFormat::png_sequence})
    if (text == video_format_name(f)) return f;
  return fail(what, ": expected mp4, gif, webm or png, found \"", text, "\"");
}

Result<FrameOutput> render_export_frame(const Cinemagraph& c, const ExportRequest& request, const ExportCameraPath& path,
                                        FrameRenderer& renderer, int frame, SplatScene& posed) {
  pose_frame(c, frame % c.loop.frames, posed);
  if (auto st = renderer.update_pose(posed); !st) return st.error();
  return renderer.render(path.camera(frame, request.frames, request.width, request.height), request.background);
}

Result<ExportReport> export_loop(const Cinemagraph& c, const ExportRequest& request, FrameRenderer& renderer) {
  const auto t0 = std::chrono::steady_clock::now();
  if (c.loop.frames < 1 || c.loop.poses.size() < size_t(c.loop.frames)) return fail("export: the loop is not simulated");
  if (request.frames < 1) return fail("export: frames: expected >= 1, found ", request.frames);
  if (request.width < 1 || request.height < 1 || request.width > 16384 || request.height > 16384)
    return fail("export: size: expected 1..16384 x 1..16384, found ", request.width, "x", request.height);
  if (auto st = check_export_camera(request.camera, "export: camera"); !st) return st.error();
  auto format = video_format_for_path(request.path);
  if (!format) return format.error();

  const ExportCameraPath path = export_camera_path(request.camera, c.project.camera, c.scene);
  SplatScene posed = c.playback;
  if (auto st = renderer.set_scene(posed); !st) return st.error();

  VideoOptions vo;
  vo.total_frames = request.frames;
  vo.crf = request.crf;
  vo.on_progress = request.on_progress;
  vo.cancel_flag = request.cancel;
  VideoEncoder encoder;
  Status st = encoder.open(request.path, *format, request.width, request.height, c.loop.fps, vo);
  for (int f = 0; st.ok() && f < request.frames; ++f) {
    if (request.cancel && request.cancel->load()) {
      st = fail("export cancelled");
      break;
    }
    auto frame = render_export_frame(c, request, path, renderer, f, posed);
    if (!frame) {
      st = frame.error();
      break;
    }
    st = encoder.add_frame(frame->color);  // also checks the cancel flag
  }
  if (st.ok()) st = encoder.finish();
  encoder.cancel();  // no-op after a successful finish; removes the temporary otherwise
  if (!st) return st.error();
  ExportReport report;
  report.path = request.path;
  report.format = *format;
  report.frames = request.frames;
  report.width = request.width;
  report.height = request.height;
  report.fps = c.loop.fps;
  report.renderer = renderer.name();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

Result<ExportReport> export_loop(const Cinemagraph& c, const ExportRequest& request, RendererChoice choice) {
  auto renderer = FrameRenderer::create(choice);
  return export_loop(c, request, *renderer);
}

}  // namespace cine::gpu
