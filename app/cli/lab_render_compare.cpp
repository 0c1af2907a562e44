// The GL renderer against the CPU reference on one frame, and the synthetic scenes the renderer lab draws.
#include <cmath>
#include <random>

#include "cine/gpu/splat_renderer.h"
#include "cine/render/raster_cpu.h"
#include "lab.h"

namespace cine::lab {

SplatScene synthetic_ball(size_t n, float scale, uint32_t seed) {
  SplatScene s;
  s.resize(n, 3);
  std::mt19937 rng(seed);
  std::normal_distribution<float> g(0.f, 1.f);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  for (size_t i = 0; i < n; ++i) {
    Eigen::Vector3f p(g(rng), g(rng), g(rng));
    p *= std::cbrt(u(rng)) / std::max(p.norm(), 1e-6f);
    for (size_t a = 0; a < 3; ++a) {
      s.positions[3 * i + a] = p[int(a)];
      s.log_scales[3 * i + a] = std::log(scale * std::exp(0.5f * g(rng)));
    }
    Eigen::Vector4f q(g(rng), g(rng), g(rng), g(rng));
    q.normalize();
    for (size_t a = 0; a < 4; ++a) s.rotations[4 * i + a] = q[int(a)];
    s.opacity_logits[i] = logit(0.1f + 0.85f * u(rng));
    float* sh = s.sh_of(i);
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 16; ++k) sh[c * 16 + k] = (k == 0 ? 1.f : 0.1f) * g(rng);
  }
  return s;
}

RenderComparison compare_renderers(gpu::SplatRenderer& renderer, const SplatScene& scene, const Camera& camera,
                                   int gpu_runs, int cpu_runs) {
  RenderComparison c;
  const Eigen::Vector3f bg(1, 1, 1);
  RenderOptions ref_opt;
  ref_opt.background = bg;
  std::vector<double> cpu_ms, gpu_ms;
  Image ref;
  for (int r = 0; r < std::max(1, cpu_runs); ++r) {
    const auto t0 = Clock::now();
    ref = render_cpu(scene, camera, ref_opt).color;
    cpu_ms.push_back(1e3 * seconds_since(t0));
  }
  gpu::RenderSettings settings;
  settings.background = bg;
  settings.measure_timings = true;
  if (!renderer.set_scene(scene)) return c;
  for (int r = 0; r <= gpu_runs; ++r) {  // r = 0 warms up; every frame projects and sorts again
    (void)renderer.update_dynamic(scene.positions, scene.rotations);
    (void)renderer.render(camera, settings);
    const auto& s = renderer.stats();
    if (r > 0) gpu_ms.push_back(s.project_ms + s.sort_ms + s.raster_ms);
  }
  const Image gl = renderer.read_image(3);
  c.psnr = std::min(kPsnrCap, psnr(gl, ref));
  size_t covered = 0;
  for (size_t i = 0; i < ref.pixels.size(); ++i) {
    c.max_abs = std::max(c.max_abs, double(std::abs(gl.pixels[i] - ref.pixels[i])));
    covered += std::abs(ref.pixels[i] - bg[int(i % 3)]) > 0.02f;
  }
  c.coverage = ref.pixels.empty() ? 0.0 : double(covered) / double(ref.pixels.size());
  c.gpu_ms = median(gpu_ms);
  c.cpu_ms = median(cpu_ms);
  return c;
}

}  // namespace cine::lab
