// The default project's export (assets/plant.cine.json: 48 frames at 900x900 to MP4) through the
// export engine with each renderer, in one run: the GL renderer (llvmpipe here) and the CPU
// reference, which `--renderer auto` picks where GL is a software rasterizer. Also one frame at full
// and at preview (half) size per renderer, median of runs. Wall seconds and the CPU seconds of this
// process and of ffmpeg (the machine is shared: compare ratios).
// Usage: bench_export [--json out.json] [--frames N] [--runs N]
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "cine/gpu/export_loop.h"
#include "cine/parallel.h"
#include "test_support.h"

namespace {

double cpu_seconds(int who) {
  rusage u{};
  getrusage(who, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Row {
  std::string renderer;
  double export_wall = 0, export_cpu_self = 0, export_cpu_ffmpeg = 0, frame_full = 0, frame_preview = 0;
};

double median_frame(cine::gpu::FrameRenderer& r, const cine::Camera& cam, const Eigen::Vector3f& bg, int runs) {
  (void)r.render(cam, bg);  // first frame: allocations, shader warm-up
  std::vector<double> t;
  for (int i = 0; i < runs; ++i) {
    const double t0 = now_s();
    (void)r.render(cam, bg);
    t.push_back(now_s() - t0);
  }
  return cine::test::median(t);
}

}  // namespace

int main(int argc, char** argv) {
  std::string json_path;
  int frames = 48, runs = 3;
  for (int i = 1; i + 1 < argc; ++i) {
    if (!std::strcmp(argv[i], "--json")) json_path = argv[++i];
    else if (!std::strcmp(argv[i], "--frames")) frames = std::max(2, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--runs")) runs = std::max(1, std::atoi(argv[++i]));
  }
  const double t0 = now_s();
  auto c = cine::run_project(cine::test::source_path("assets/plant.cine.json"), frames);
  if (!c) {
    std::fprintf(stderr, "bench_export: %s\n", c.message().c_str());
    return 1;
  }
  const double pipeline_s = now_s() - t0;
  const std::filesystem::path dir = cine::test::scratch_dir("bench_export");
  cine::gpu::ExportRequest request = cine::gpu::export_request(*c);
  const cine::Camera cam =
      cine::export_camera_path(request.camera, c->project.camera, c->scene).camera(0, request.frames, request.width, request.height);

  std::vector<Row> rows;
  for (cine::gpu::RendererChoice choice : {cine::gpu::RendererChoice::gpu, cine::gpu::RendererChoice::cpu}) {
    auto renderer = cine::gpu::FrameRenderer::create(choice);
    if (choice == cine::gpu::RendererChoice::gpu && !renderer->is_gpu()) continue;  // no GL here
    Row row;
    row.renderer = renderer->name();
    request.path = dir / (std::string(cine::gpu::renderer_choice_name(choice)) + ".mp4");
    const double self0 = cpu_seconds(RUSAGE_SELF), child0 = cpu_seconds(RUSAGE_CHILDREN), w0 = now_s();
    auto report = cine::gpu::export_loop(*c, request, *renderer);
    row.export_wall = now_s() - w0;
    row.export_cpu_self = cpu_seconds(RUSAGE_SELF) - self0;
    row.export_cpu_ffmpeg = cpu_seconds(RUSAGE_CHILDREN) - child0;
    if (!report) {
      std::fprintf(stderr, "bench_export: %s\n", report.message().c_str());
      return 1;
    }
    if (auto st = renderer->set_scene(c->playback); !st) return 1;
    row.frame_full = median_frame(*renderer, cam, request.background, runs);
    row.frame_preview = median_frame(*renderer, cine::gpu::preview_camera(cam), request.background, runs);
    rows.push_back(row);
  }

  std::printf("export of assets/plant.cine.json: %d frames %dx%d mp4, %d threads; load + model + simulate %.2f s\n", frames,
              request.width, request.height, cine::thread_count(), pipeline_s);
  std::printf("%-44s %10s %10s %11s %11s %12s\n", "renderer", "export-s", "cpu-self-s", "cpu-ffmpeg", "frame-900-s",
              "frame-450-s");
  for (const Row& r : rows)
    std::printf("%-44s %10.2f %10.2f %11.2f %11.4f %12.4f\n", r.renderer.c_str(), r.export_wall, r.export_cpu_self,
                r.export_cpu_ffmpeg, r.frame_full, r.frame_preview);
  if (rows.size() == 2)
    std::printf("ratio gpu / cpu: export %.2f, frame %.2f, preview %.2f; cpu preview / full frame %.2f\n",
                rows[0].export_wall / rows[1].export_wall, rows[0].frame_full / rows[1].frame_full,
                rows[0].frame_preview / rows[1].frame_preview, rows[1].frame_preview / rows[1].frame_full);
  std::printf("animate with the chosen renderer (load + simulate + export): %.2f s\n", pipeline_s + rows.back().export_wall);

  if (!json_path.empty()) {
    std::ofstream out(json_path);
    out << "{\n  \"benchmark\": \"export\",\n  \"frames\": " << frames << ",\n  \"width\": " << request.width
        << ",\n  \"height\": " << request.height << ",\n  \"pipeline_s\": " << pipeline_s << ",\n  \"renderers\": [\n";
    for (size_t i = 0; i < rows.size(); ++i) {
      const Row& r = rows[i];
      out << "    {\"name\": \"" << r.renderer << "\", \"export_s\": " << r.export_wall << ", \"cpu_self_s\": " << r.export_cpu_self
          << ", \"cpu_ffmpeg_s\": " << r.export_cpu_ffmpeg << ", \"median_frame_s\": " << r.frame_full
          << ", \"median_preview_frame_s\": " << r.frame_preview << "}" << (i + 1 < rows.size() ? "," : "") << "\n";
    }
    out << "  ]\n}\n";
  }
  return 0;
}
