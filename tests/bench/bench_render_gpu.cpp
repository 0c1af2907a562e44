// Frames per second of the GPU splat renderer vs the number of splats (10k, 100k, 1M) at 900x900
// and 1920x1080, split into project / sort / raster (glFinish-bracketed wall time per pass), with
// the CPU reference renderer measured in the same run on the same scenes and cameras.
//   bench_render_gpu [--json PATH] [--runs N] [--cpu-runs N] [--max-splats N]
// GPU: median of N moving-camera frames (projection + sort + raster every frame), plus the median of
// a still frame (nothing moved: raster only) and of a dynamic upload (positions + rotations).
// CPU reference: median of --cpu-runs frames (default 3; 1 for 1M splats, it is slow).
#include <glad/gl.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "cine/gpu/gl_context.h"
#include "cine/gpu/splat_renderer.h"
#include "cine/orbit_camera.h"
#include "cine/render/raster_cpu.h"
#include "test_support.h"

namespace {
using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// n splats in a ball of radius 1 with SH degree 3; sizes shrink as n^(-1/3) so that the covered
// area stays similar (as denser reconstructions of the same object do).
cine::SplatScene synthetic_scene(size_t n) {
  cine::SplatScene s;
  s.resize(n, 3);
  std::mt19937 rng(42);
  std::normal_distribution<float> g(0.f, 1.f);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  const float base = 0.25f * std::pow(float(n), -1.f / 3.f);
  for (size_t i = 0; i < n; ++i) {
    Eigen::Vector3f p(g(rng), g(rng), g(rng));
    p *= std::cbrt(u(rng)) / std::max(p.norm(), 1e-6f);
    for (int a = 0; a < 3; ++a) {
      s.positions[3 * i + size_t(a)] = p[a];
      s.log_scales[3 * i + size_t(a)] = std::log(base * std::exp(0.5f * g(rng)));
    }
    Eigen::Vector4f q(g(rng), g(rng), g(rng), g(rng));
    q.normalize();
    for (int a = 0; a < 4; ++a) s.rotations[4 * i + size_t(a)] = q[a];
    s.opacity_logits[i] = cine::logit(0.1f + 0.85f * u(rng));
    float* sh = s.sh_of(i);
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 16; ++k) sh[c * 16 + k] = (k == 0 ? 1.f : 0.1f) * g(rng);
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  std::string json_path;
  int runs = 5, cpu_runs = 3;
  size_t max_splats = 1000000;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--json") && i + 1 < argc) json_path = argv[++i];
    else if (!std::strcmp(argv[i], "--runs") && i + 1 < argc) runs = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--cpu-runs") && i + 1 < argc) cpu_runs = std::max(0, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--max-splats") && i + 1 < argc) max_splats = size_t(std::atoll(argv[++i]));
    else {
      std::fprintf(stderr, "usage: %s [--json PATH] [--runs N] [--cpu-runs N] [--max-splats N]\n", argv[0]);
      return 2;
    }
  }
  auto ctx = cine::gpu::create_headless_gl_context();
  if (!ctx) {
    std::fprintf(stderr, "bench_render_gpu: %s\n", ctx.message().c_str());
    return 1;
  }
  auto renderer = cine::gpu::SplatRenderer::create();
  if (!renderer) {
    std::fprintf(stderr, "bench_render_gpu: %s\n", renderer.message().c_str());
    return 1;
  }
  const auto& info = (*ctx)->info();
  std::printf("GPU renderer on %s (%s); CPU reference with %s threads\n", info.renderer.c_str(), info.version.c_str(),
              std::getenv("CINE_THREADS") ? std::getenv("CINE_THREADS") : "all");
  std::printf("%9s %10s | %8s %8s %8s %9s %7s %8s %8s %8s | %9s %7s | %7s\n", "splats", "size", "project", "sort",
              "raster", "gpu total", "gpu fps", "still", "still-x", "upload", "cpu total", "cpu fps", "cpu/gpu");
  nlohmann::json out = nlohmann::json::array();
  for (size_t n : {size_t(10000), size_t(100000), size_t(1000000)}) {
    if (n > max_splats) continue;
    const cine::SplatScene scene = synthetic_scene(n);
    if (auto st = (*renderer)->set_scene(scene); !st) {
      std::fprintf(stderr, "bench_render_gpu: %s\n", st.message().c_str());
      return 1;
    }
    for (auto [w, h] : {std::pair{900, 900}, std::pair{1920, 1080}}) {
      cine::Aabb box;
      box.min = Eigen::Vector3f::Constant(-1.f);
      box.max = Eigen::Vector3f::Constant(1.f);
      const cine::OrbitCamera orbit = cine::OrbitCamera::framing(box, w, h);
      cine::gpu::RenderSettings settings;
      settings.measure_timings = true;
      std::vector<double> project, sort, raster, total, still, still_expanded, upload;
      for (int r = 0; r <= runs; ++r) {  // r = 0 warms up (shader caches, first allocation)
        const cine::Camera cam = cine::turntable_camera(orbit, r, 360, w, h);  // moves every frame
        (void)(*renderer)->render(cam, settings);
        const auto& s = (*renderer)->stats();
        if (r == 0) continue;
        project.push_back(s.project_ms);
        sort.push_back(s.sort_ms);
        raster.push_back(s.raster_ms);
        total.push_back(s.project_ms + s.sort_ms + s.raster_ms);
        // Same camera again: nothing moved, raster only.
        (void)(*renderer)->render(cam, settings);
        still.push_back((*renderer)->stats().raster_ms);
        // The same still frame with the quads expanded into one non-instanced draw.
        cine::gpu::RenderSettings exp_settings = settings;
        exp_settings.quads = cine::gpu::QuadDraw::expanded;
        (void)(*renderer)->render(cam, exp_settings);
        still_expanded.push_back((*renderer)->stats().raster_ms);
        // One dynamic upload (what the simulation sends per frame).
        glFinish();
        const auto t0 = Clock::now();
        (void)(*renderer)->update_dynamic(scene.positions, scene.rotations);
        glFinish();
        upload.push_back(ms_since(t0));
      }
      std::vector<double> cpu_total;
      const int cr = n >= 1000000 ? std::min(cpu_runs, 1) : cpu_runs;
      for (int r = 0; r < cr; ++r) {
        const auto t0 = Clock::now();
        const cine::RenderResult res = cine::render_cpu(scene, cine::turntable_camera(orbit, r + 1, 360, w, h));
        cpu_total.push_back(ms_since(t0));
      }
      using cine::test::median;
      const double gpu_ms = median(total), cpu_ms = cpu_total.empty() ? 0 : median(cpu_total);
      std::printf("%9zu %4dx%-5d | %8.1f %8.1f %8.1f %9.1f %7.2f %8.1f %8.1f %8.1f | %9.1f %7.2f | %6.2fx\n", n, w, h,
                  median(project), median(sort), median(raster), gpu_ms, 1000.0 / gpu_ms, median(still),
                  median(still_expanded), median(upload), cpu_ms, cpu_ms > 0 ? 1000.0 / cpu_ms : 0.0, cpu_ms > 0 ? cpu_ms / gpu_ms : 0.0);
      std::fflush(stdout);
      out.push_back({{"splats", n}, {"width", w}, {"height", h}, {"gpu_runs", runs}, {"cpu_runs", cr},
                     {"gpu_project_ms", median(project)}, {"gpu_sort_ms", median(sort)},
                     {"gpu_raster_ms", median(raster)}, {"gpu_total_ms", gpu_ms}, {"gpu_fps", 1000.0 / gpu_ms},
                     {"gpu_still_frame_ms", median(still)},
                     {"gpu_still_frame_expanded_ms", median(still_expanded)}, {"gpu_dynamic_upload_ms", median(upload)},
                     {"cpu_total_ms", cpu_ms}, {"cpu_fps", cpu_ms > 0 ? 1000.0 / cpu_ms : 0.0},
                     {"cpu_over_gpu", cpu_ms > 0 ? cpu_ms / gpu_ms : 0.0}, {"gl_renderer", info.renderer}});
    }
  }
  std::printf("medians; gpu total = project + sort + raster of a moving-camera frame; still = a frame where\n"
              "nothing moved (raster + resolve only); still-x = the same with expanded (non-instanced) quads;\n"
              "upload = positions + rotations of all splats.\n");
  if (!json_path.empty()) {
    std::ofstream f(json_path);
    f << out.dump(2) << "\n";
    if (!f) {
      std::fprintf(stderr, "bench_render_gpu: cannot write %s\n", json_path.c_str());
      return 1;
    }
  }
  return 0;
}
