// The renderer choice and the one FrameRenderer interface: the software-rasterizer rule on known
// GL_RENDERER strings, `auto` on this machine's real EGL context, GPU and CPU through the interface
// within the renderers' 40 dB (colour and alpha, at rest and posed), and the preview camera.
#include "cine/gpu/frame_renderer.h"

#include <gtest/gtest.h>

#include "cine/default_view.h"
#include "cine/gpu/gl_context.h"
#include "cine/io/splat_io.h"
#include "test_support.h"

namespace cine::gpu {
namespace {

TEST(FrameRenderer, SoftwareRasterizerRule) {
  EXPECT_TRUE(is_software_rasterizer("llvmpipe (LLVM 15.0.6, 256 bits)"));
  EXPECT_TRUE(is_software_rasterizer("softpipe"));
  EXPECT_TRUE(is_software_rasterizer("Mesa SWRast"));
  EXPECT_FALSE(is_software_rasterizer("NVIDIA GeForce RTX 4090/PCIe/SSE2"));
  EXPECT_FALSE(is_software_rasterizer("AMD Radeon RX 7900 XTX (radeonsi, navi31, LLVM 15.0.7, DRM 3.54)"));
  EXPECT_FALSE(is_software_rasterizer("Mesa Intel(R) UHD Graphics 620 (KBL GT2)"));
  EXPECT_FALSE(use_gpu(RendererChoice::automatic, "llvmpipe (LLVM 15.0.6, 256 bits)"));
  EXPECT_TRUE(use_gpu(RendererChoice::automatic, "NVIDIA H100 80GB HBM3/PCIe/SSE2"));
  EXPECT_TRUE(use_gpu(RendererChoice::gpu, "llvmpipe"));
  EXPECT_FALSE(use_gpu(RendererChoice::cpu, "NVIDIA H100"));
  EXPECT_EQ(*parse_renderer_choice("auto", "--renderer"), RendererChoice::automatic);
  auto bad = parse_renderer_choice("vulkan", "--renderer");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("--renderer"), std::string::npos);
  EXPECT_NE(bad.message().find("vulkan"), std::string::npos);
}

TEST(FrameRenderer, AutomaticFollowsTheContextsRenderer) {
  auto ctx = create_headless_gl_context();
  if (!ctx) GTEST_SKIP() << "no OpenGL 4.5 context: " << ctx.message();
  const std::string gl_renderer = (*ctx)->info().renderer;
  ctx->reset();
  auto r = FrameRenderer::create(RendererChoice::automatic);
  EXPECT_EQ(r->is_gpu(), !is_software_rasterizer(gl_renderer)) << gl_renderer << " -> " << r->name();
  EXPECT_FALSE(FrameRenderer::create(RendererChoice::cpu)->is_gpu());
}

TEST(FrameRenderer, GpuAndCpuAgreeThroughTheInterface) {
  auto scene = read_splat_file(test::source_path("assets/plant.ply"));
  ASSERT_TRUE(scene.ok()) << scene.message();
  auto gpu = FrameRenderer::create(RendererChoice::gpu);
  if (!gpu->is_gpu()) GTEST_SKIP() << "no GPU renderer here (" << gpu->name() << ")";
  auto cpu = FrameRenderer::create_cpu();
  const Camera cam = three_quarter_view(robust_bounds(*scene), 160, 120);
  const Eigen::Vector3f bg(1, 1, 1);
  SplatScene posed = *scene;
  ASSERT_TRUE(gpu->set_scene(posed).ok());
  ASSERT_TRUE(cpu->set_scene(posed).ok());
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1) {  // a pose: every Gaussian lifted by 2 cm
      for (size_t i = 0; i < posed.size(); ++i) posed.positions[3 * i + 2] += 0.02f;
      ASSERT_TRUE(gpu->update_pose(posed).ok());
      ASSERT_TRUE(cpu->update_pose(posed).ok());
    }
    auto a = gpu->render(cam, bg), b = cpu->render(cam, bg);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_EQ(a->color.width, 160);
    EXPECT_EQ(b->alpha.channels, 1);
    EXPECT_GE(psnr(a->color, b->color), 40.0) << "pass " << pass;
    EXPECT_GE(psnr(a->alpha, b->alpha), 40.0) << "pass " << pass;
  }
}

TEST(FrameRenderer, PreviewCameraIsTheSameViewAtHalfSize) {
  const Camera full = Camera::look_at({3, 3, 2}, {0, 0, 0}, {0, 0, 1}, 40.f, 900, 900);
  const Camera half = preview_camera(full);
  EXPECT_EQ(half.width, 450);
  EXPECT_EQ(half.height, 450);
  EXPECT_FLOAT_EQ(half.fy / half.height, full.fy / full.height);  // same field of view
  EXPECT_EQ(half.R, full.R);
  EXPECT_EQ(preview_camera(full, 1).width, 900);
}

}  // namespace
}  // namespace cine::gpu
