// The GPU renderer against the CPU reference renderer (cine/render/raster_cpu.h), same scene, same camera:
// PSNR >= 40 dB on the default scene (assets/plant.ply), on ../shared/data/ply/train-1000.ply and on
// a synthetic degree-3 scene. Small images keep it quick on llvmpipe. Prints the per-pixel error
// statistics that docs/rendering-gpu.md quotes (both quad footprints).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cine/default_view.h"
#include "cine/gpu/gl_context.h"
#include "cine/gpu/splat_renderer.h"
#include "cine/io/ply.h"
#include "cine/render/raster_cpu.h"
#include "test_support.h"

namespace {
using cine::Camera;
using cine::Image;
using cine::SplatScene;

struct Diff {
  double psnr = 0, max_abs = 0, frac_over_1_255 = 0;
};

Diff compare(const Image& a, const Image& b) {
  Diff d;
  d.psnr = cine::psnr(a, b);
  size_t over = 0;
  for (size_t i = 0; i < a.pixels.size(); ++i) {
    const double e = std::abs(double(a.pixels[i]) - double(b.pixels[i]));
    d.max_abs = std::max(d.max_abs, e);
    over += e > 1.0 / 255.0;
  }
  d.frac_over_1_255 = double(over) / double(a.pixels.size());
  return d;
}

// A scene with overlapping anisotropic splats of all sizes, SH degree 3, some behind the near plane.
SplatScene synthetic_scene(size_t n, uint32_t seed) {
  SplatScene s;
  s.resize(n, 3);
  std::mt19937 rng(seed);
  std::normal_distribution<float> g(0.f, 1.f);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  for (size_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) {
      s.positions[3 * i + size_t(a)] = 0.6f * g(rng);
      s.log_scales[3 * i + size_t(a)] = std::log(0.01f + 0.08f * u(rng));
    }
    float q[4] = {g(rng), g(rng), g(rng), g(rng)};
    const float len = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (int a = 0; a < 4; ++a) s.rotations[4 * i + size_t(a)] = q[a] / len;
    s.opacity_logits[i] = cine::logit(0.05f + 0.94f * u(rng));
    float* sh = s.sh_of(i);
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 16; ++k) sh[c * 16 + k] = (k == 0 ? 1.2f : 0.25f) * g(rng);
  }
  return s;
}

struct Accuracy : ::testing::Test {
  void SetUp() override {
    auto c = cine::gpu::create_headless_gl_context();
    ASSERT_TRUE(c.ok()) << c.message();
    ctx = std::move(*c);
    auto r = cine::gpu::SplatRenderer::create();
    ASSERT_TRUE(r.ok()) << r.message();
    renderer = std::move(*r);
  }

  // Renders with both footprints and checks PSNR against the CPU reference.
  void check(const std::string& name, const SplatScene& scene, const Camera& cam, const Eigen::Vector3f& bg) {
    ASSERT_TRUE(renderer->set_scene(scene).ok());
    cine::RenderOptions ref_opt;
    ref_opt.background = bg;
    const Image ref = cine::render_cpu(scene, cam, ref_opt).color;
    // The comparison means something only if splats cover part of the image.
    size_t covered = 0;
    for (size_t i = 0; i < ref.pixels.size(); ++i) covered += std::abs(ref.pixels[i] - bg[int(i % 3)]) > 0.02f;
    const double coverage = double(covered) / double(ref.pixels.size());
    std::printf("%-22s covers %.1f%% of the image\n", name.c_str(), 100 * coverage);
    EXPECT_GT(coverage, 0.005) << name << ": the view shows (almost) nothing";
    for (auto fp : {cine::gpu::Footprint::radius, cine::gpu::Footprint::tiles}) {
      cine::gpu::RenderSettings s;
      s.background = bg;
      s.footprint = fp;
      ASSERT_TRUE(renderer->render(cam, s).ok());
      const Image gpu = renderer->read_image(3);
      const Diff d = compare(gpu, ref);
      std::printf("%-22s %4dx%-4d footprint %-6s PSNR %6.2f dB  max |diff| %.4f  pixels > 1/255: %.4f%%\n",
                  name.c_str(), cam.width, cam.height, fp == cine::gpu::Footprint::tiles ? "tiles" : "radius",
                  d.psnr, d.max_abs, 100 * d.frac_over_1_255);
      EXPECT_GE(d.psnr, 40.0) << name;
    }
  }

  std::unique_ptr<cine::gpu::GlContext> ctx;
  std::unique_ptr<cine::gpu::SplatRenderer> renderer;
};

TEST_F(Accuracy, SyntheticDegree3Scene) {
  const SplatScene scene = synthetic_scene(3000, 11);
  const Camera front = Camera::look_at({0.3f, -0.4f, -2.5f}, {0, 0, 0}, {0, -1, 0}, 50.f, 256, 192);
  check("synthetic front", scene, front, {0.2f, 0.3f, 0.4f});
  // Close up: many splats cross the frustum clamp and the near plane; odd size, off-centre principal point.
  Camera close = Camera::look_at({0.1f, 0.1f, -0.9f}, {0, 0, 0}, {0, -1, 0}, 70.f, 131, 97);
  close.cx += 7.5f;
  check("synthetic close", scene, close, {1, 1, 1});
}

TEST_F(Accuracy, Train1000) {
  CINE_REQUIRE_SHARED(path, "ply/train-1000.ply");
  auto scene = cine::read_splat_ply(path);
  ASSERT_TRUE(scene.ok()) << scene.message();
  const Camera cam = cine::three_quarter_view(cine::robust_bounds(*scene), 256, 256);
  check("train-1000 3/4", *scene, cam, {0, 0, 0});
  const Camera other = cine::three_quarter_view(cine::robust_bounds(*scene), 200, 160, 60.f, {0, -1, 0});
  check("train-1000 y-up", *scene, other, {1, 1, 1});
}

// A dense real scene (90k Gaussians): most pixels see hundreds of overlapping splats.
TEST_F(Accuracy, GuitarDense) {
  CINE_REQUIRE_SHARED(path, "ply/guitar.compressed.ply");
  auto scene = cine::read_splat_ply(path);
  ASSERT_TRUE(scene.ok()) << scene.message();
  const Camera cam = cine::three_quarter_view(cine::robust_bounds(*scene), 256, 160);
  check("guitar 3/4", *scene, cam, {0, 0, 0});
}

TEST_F(Accuracy, DefaultScenePlant) {
  const auto path = cine::test::source_path("assets/plant.ply");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent (the default scene)";
  auto scene = cine::read_splat_ply(path);
  ASSERT_TRUE(scene.ok()) << scene.message();
  const Camera cam = cine::three_quarter_view(cine::robust_bounds(*scene), 256, 256);
  check("plant 3/4", *scene, cam, {0, 0, 0});
}

}  // namespace
