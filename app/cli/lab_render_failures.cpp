// Where the renderer fails: the GL renderer against the CPU reference on scenes built to stress
// it. Every case is a 1,000-splat ball (so the image is never blank) plus the stressing splats,
// seen from (0, 0, -3) looking at the origin; the CPU reference culls at view z <= kNearCull.
#include <cmath>
#include <functional>
#include <random>

#include "cine/gpu/splat_renderer.h"
#include "cine/render/splat_constants.h"
#include "lab.h"

namespace cine::lab {
namespace {

// Appends b's splats to a (same SH degree).
void append_scene(SplatScene& a, const SplatScene& b) {
  for (auto [to, from] : {std::pair{&a.positions, &b.positions}, {&a.log_scales, &b.log_scales}, {&a.rotations, &b.rotations},
                          {&a.opacity_logits, &b.opacity_logits}, {&a.sh, &b.sh}})
    to->insert(to->end(), from->begin(), from->end());
}

// Appends n splats: centre from `where`, log-scales from `scales`, random rotation, opaque-ish.
void append(SplatScene& s, size_t n, uint32_t seed, const std::function<Eigen::Vector3f(std::mt19937&)>& where,
            const std::function<Eigen::Vector3f(std::mt19937&)>& scales) {
  SplatScene extra;
  extra.resize(n, s.sh_degree);
  std::mt19937 rng(seed);
  std::normal_distribution<float> g(0.f, 1.f);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f p = where(rng), sc = scales(rng);
    Eigen::Vector4f q(g(rng), g(rng), g(rng), g(rng));
    q.normalize();
    for (size_t a = 0; a < 3; ++a) extra.positions[3 * i + a] = p[int(a)], extra.log_scales[3 * i + a] = std::log(sc[int(a)]);
    for (size_t a = 0; a < 4; ++a) extra.rotations[4 * i + a] = q[int(a)];
    extra.opacity_logits[i] = logit(0.2f + 0.7f * u(rng));
    float* sh = extra.sh_of(i);
    for (int c = 0; c < 3 * sh_coeff_count(s.sh_degree); ++c) sh[c] = (c % sh_coeff_count(s.sh_degree) == 0 ? 1.f : 0.1f) * g(rng);
  }
  append_scene(s, extra);
}

}  // namespace

nlohmann::json render_failure_cases(gpu::SplatRenderer& renderer, const LabOptions& options) {
  const int size = options.quick ? 128 : 256;
  const Camera cam = Camera::look_at({0, 0, -3}, {0, 0, 0}, {0, -1, 0}, 50.f, size, size);
  const float eye_z = -3.f;
  std::normal_distribution<float> g(0.f, 1.f);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  auto iso = [&](float lo, float hi) {  // isotropic, log-uniform in [lo, hi]
    return [=](std::mt19937& r) mutable {
      const float s = lo * std::pow(hi / lo, u(r));
      return Eigen::Vector3f(s, s, s);
    };
  };
  auto ball = [&](float radius) {
    return [=](std::mt19937& r) mutable {
      const float x = g(r), y = g(r), z = g(r);
      return Eigen::Vector3f(radius * x, radius * y, radius * z);
    };
  };
  // Centres at view depth [lo, hi] (the camera looks along +z from eye_z), spread sideways.
  auto at_depth = [&](float lo, float hi, float spread) {
    return [=](std::mt19937& r) mutable {
      const float x = g(r), y = g(r), z = u(r);
      return Eigen::Vector3f(spread * x, spread * y, eye_z + lo + (hi - lo) * z);
    };
  };
  struct Case {
    std::string name, what;
    std::function<void(SplatScene&)> add;
  };
  const size_t huge = options.quick ? 200000 : 1000000;
  const std::vector<Case> cases = {
      {"baseline", "the 1,000-splat ball alone", [](SplatScene&) {}},
      {"very large", "40 splats of scale 0.5 to 3 (screen-filling)", [&](SplatScene& s) { append(s, 40, 2, ball(0.5f), iso(0.5f, 3.f)); }},
      {"huge", "10 splats of scale 20 to 100 (the camera inside them)", [&](SplatScene& s) { append(s, 10, 3, ball(0.5f), iso(20.f, 100.f)); }},
      {"thin discs", "2,000 discs 0.05 x 0.05 x 1e-5",
       [&](SplatScene& s) { append(s, 2000, 4, ball(0.6f), [](std::mt19937&) { return Eigen::Vector3f(0.05f, 0.05f, 1e-5f); }); }},
      {"needles", "2,000 needles 0.2 x 1e-5 x 1e-5",
       [&](SplatScene& s) { append(s, 2000, 5, ball(0.6f), [](std::mt19937&) { return Eigen::Vector3f(0.2f, 1e-5f, 1e-5f); }); }},
      {"at near plane", "300 splats at view depth 0.1 to 0.4 (the near cull is at 0.2)",
       [&](SplatScene& s) { append(s, 300, 6, at_depth(0.1f, 0.4f, 0.05f), iso(0.005f, 0.05f)); }},
      {"behind camera", "300 splats of scale 0.3 to 1 centred 0 to 1 behind the camera",
       [&](SplatScene& s) { append(s, 300, 7, at_depth(-1.f, 0.f, 0.3f), iso(0.3f, 1.f)); }},
      {"huge count", std::to_string(huge) + " splats of scale 0.003 in the ball",
       [&](SplatScene& s) { append_scene(s, synthetic_ball(huge, 0.003f, 8)); }},
  };
  nlohmann::json out = {{"width", size}, {"height", size}, {"near_cull", kNearCull}, {"cases", nlohmann::json::array()}};
  for (const Case& c : cases) {
    SplatScene scene = synthetic_ball(1000, 0.05f, 1);
    c.add(scene);
    const RenderComparison r = compare_renderers(renderer, scene, cam, options.quick ? 2 : 5, 1);
    std::fprintf(stderr, "lab: renderer %-14s %8zu splats PSNR %6.2f dB  max |diff| %.3f\n", c.name.c_str(), scene.size(), r.psnr, r.max_abs);
    out["cases"].push_back({{"name", c.name}, {"what", c.what}, {"splats", scene.size()}, {"psnr_db", r.psnr},
                            {"max_abs_diff", r.max_abs}, {"coverage", r.coverage}, {"gpu_ms", r.gpu_ms}, {"cpu_ms", r.cpu_ms}});
  }
  return out;
}

nlohmann::json render_scaling(gpu::SplatRenderer& renderer, const LabOptions& options) {
  const std::vector<size_t> counts = options.quick ? std::vector<size_t>{1000, 10000, 100000}
                                                   : std::vector<size_t>{1000, 10000, 100000, 1000000};
  const std::vector<int> sizes = options.quick ? std::vector<int>{128, 256} : std::vector<int>{128, 256, 512, 1024};
  nlohmann::json out = {{"points", nlohmann::json::array()}};
  for (size_t n : counts) {
    // Sizes shrink as n^(-1/3): the covered area stays alike, as for denser reconstructions.
    const SplatScene scene = synthetic_ball(n, 0.25f * std::pow(float(n), -1.f / 3.f), 42);
    for (int size : sizes) {
      const Camera cam = Camera::look_at({0.4f, -0.6f, -3.2f}, {0, 0, 0}, {0, -1, 0}, 45.f, size, size);
      const int cpu_runs = options.quick || n >= 1000000 ? 1 : 3;
      const RenderComparison r = compare_renderers(renderer, scene, cam, options.quick ? 2 : 5, cpu_runs);
      std::fprintf(stderr, "lab: renderer %8zu splats %4dx%-4d GL %8.2f ms  CPU %8.2f ms  PSNR %6.2f dB\n", n, size, size,
                   r.gpu_ms, r.cpu_ms, r.psnr);
      out["points"].push_back({{"splats", n}, {"width", size}, {"height", size}, {"psnr_db", r.psnr},
                               {"max_abs_diff", r.max_abs}, {"gpu_ms", r.gpu_ms}, {"cpu_ms", r.cpu_ms},
                               {"cpu_over_gpu", r.gpu_ms > 0 ? r.cpu_ms / r.gpu_ms : 0.0}, {"cpu_runs", cpu_runs}});
    }
  }
  return out;
}

}  // namespace cine::lab
