// Behaviour of the GPU splat renderer that needs no reference image: sort only on motion, upload
// sizes of static vs dynamic attributes, depth order, background term, any size, readback formats.
#include "cine/gpu/splat_renderer.h"

#include <gtest/gtest.h>

#include "cine/gpu/gl_context.h"

namespace {
using cine::Camera;
using cine::SplatScene;
using cine::gpu::SplatRenderer;

// Two large, nearly opaque splats on the optical axis: red at z = 3, green behind it at z = 4.
SplatScene two_splats() {
  SplatScene s;
  s.resize(2, 1);
  const float pos[2][3] = {{0, 0, 0}, {0, 0, 1}};
  const float rgb[2][3] = {{1, 0, 0}, {0, 1, 0}};
  for (size_t i = 0; i < 2; ++i) {
    for (int a = 0; a < 3; ++a) {
      s.positions[3 * i + size_t(a)] = pos[i][a];
      s.log_scales[3 * i + size_t(a)] = std::log(0.5f);
      // DC term so that colour = C0 * dc + 0.5 = rgb.
      s.sh_of(i)[a * s.sh_per_channel()] = (rgb[i][a] - 0.5f) / 0.28209479177387814f;
    }
    s.opacity_logits[i] = cine::logit(0.995f);
  }
  return s;
}

Camera front_camera(int w, int h) {
  return Camera::look_at({0, 0, -3}, {0, 0, 0}, {0, -1, 0}, 40.f, w, h);
}

struct Gl : ::testing::Test {
  void SetUp() override {
    auto c = cine::gpu::create_headless_gl_context();
    ASSERT_TRUE(c.ok()) << c.message();
    ctx = std::move(*c);
    auto r = SplatRenderer::create();
    ASSERT_TRUE(r.ok()) << r.message();
    renderer = std::move(*r);
  }
  std::unique_ptr<cine::gpu::GlContext> ctx;
  std::unique_ptr<SplatRenderer> renderer;
};

TEST_F(Gl, FrontSplatCoversTheOneBehindAndBackgroundFillsTheRest) {
  ASSERT_TRUE(renderer->set_scene(two_splats()).ok());
  cine::gpu::RenderSettings settings;
  settings.background = {0.f, 0.f, 1.f};
  ASSERT_TRUE(renderer->render(front_camera(64, 48), settings).ok());
  const cine::Image img = renderer->read_image(3);
  ASSERT_EQ(img.width, 64);
  ASSERT_EQ(img.height, 48);
  // Centre: red in front (alpha 0.99), green behind gets 1% of what is left.
  EXPECT_GT(img.at(32, 24, 0), 0.95f);
  EXPECT_LT(img.at(32, 24, 1), 0.02f);
  // Corner: nothing there, pure background.
  EXPECT_FLOAT_EQ(img.at(0, 0, 0), 0.f);
  EXPECT_FLOAT_EQ(img.at(0, 0, 2), 1.f);

  // Swap the depths through the dynamic upload: now green is in front.
  SplatScene s = two_splats();
  std::swap_ranges(s.positions.begin(), s.positions.begin() + 3, s.positions.begin() + 3);
  ASSERT_TRUE(renderer->update_dynamic(s.positions, s.rotations).ok());
  ASSERT_TRUE(renderer->render(front_camera(64, 48), settings).ok());
  const cine::Image swapped = renderer->read_image(3);
  EXPECT_GT(swapped.at(32, 24, 1), 0.95f);
  EXPECT_LT(swapped.at(32, 24, 0), 0.02f);
}

TEST_F(Gl, SortsOnlyWhenTheCameraOrTheSplatsMove) {
  const SplatScene scene = two_splats();
  ASSERT_TRUE(renderer->set_scene(scene).ok());
  const Camera cam = front_camera(32, 32);
  cine::gpu::RenderSettings settings;
  ASSERT_TRUE(renderer->render(cam, settings).ok());
  EXPECT_EQ(renderer->stats().sorts, 1u);
  const auto first = renderer->read_rgba8();
  // Same camera, same splats: nothing is projected or sorted again; a new background only resolves.
  ASSERT_TRUE(renderer->render(cam, settings).ok());
  settings.background = {1, 1, 1};
  ASSERT_TRUE(renderer->render(cam, settings).ok());
  EXPECT_EQ(renderer->stats().sorts, 1u);
  EXPECT_EQ(renderer->stats().projections, 1u);
  EXPECT_EQ(renderer->stats().frames, 3u);
  settings.background = {0, 0, 0};
  ASSERT_TRUE(renderer->render(cam, settings).ok());
  EXPECT_EQ(renderer->read_rgba8(), first);
  // The camera moves: sorted again.
  Camera moved = cam;
  moved.t.x() += 0.01f;
  ASSERT_TRUE(renderer->render(moved, settings).ok());
  EXPECT_EQ(renderer->stats().sorts, 2u);
  // The splats move: sorted again.
  ASSERT_TRUE(renderer->update_dynamic(scene.positions, scene.rotations).ok());
  ASSERT_TRUE(renderer->render(moved, settings).ok());
  EXPECT_EQ(renderer->stats().sorts, 3u);
}

TEST_F(Gl, DynamicUpdatesUploadOnlyPositionsAndRotations) {
  SplatScene scene;
  scene.resize(1000, 3);  // K = 16 SH coefficients per channel
  for (size_t i = 0; i < scene.size(); ++i) scene.positions[3 * i + 2] = 1.f + float(i) * 1e-3f;
  ASSERT_TRUE(renderer->set_scene(scene).ok());
  EXPECT_EQ(renderer->stats().static_upload_bytes, 1000u * (3 + 1 + 3 * 16) * 4);
  EXPECT_EQ(renderer->stats().dynamic_upload_bytes, 1000u * (3 + 4) * 4);
  ASSERT_TRUE(renderer->update_dynamic(scene.positions, scene.rotations).ok());
  EXPECT_EQ(renderer->stats().dynamic_upload_bytes, 1000u * (3 + 4) * 4);
  // A wrong size is refused with the expected counts in the message.
  std::vector<float> short_positions(10);
  auto bad = renderer->update_dynamic(short_positions, scene.rotations);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("expected 3000"), std::string::npos) << bad.message();
}

TEST_F(Gl, AnySizeAndBothFootprintsAndFormats) {
  ASSERT_TRUE(renderer->set_scene(two_splats()).ok());
  for (auto [w, h] : {std::pair{1, 1}, std::pair{17, 5}, std::pair{33, 70}}) {
    for (bool half : {false, true}) {
      cine::gpu::RenderSettings s;
      s.half_float = half;
      s.footprint = half ? cine::gpu::Footprint::tiles : cine::gpu::Footprint::radius;
      ASSERT_TRUE(renderer->render(front_camera(w, h), s).ok());
      EXPECT_EQ(renderer->read_rgb8().size(), size_t(w) * h * 3);
      const cine::Image rgba = renderer->read_image(4);
      ASSERT_EQ(rgba.channels, 4);
      // The centre is covered by the front splat: alpha = 1 - T = 1 - 0.01 * 0.01.
      EXPECT_NEAR(rgba.at(w / 2, h / 2, 3), 1.f - 0.01f * 0.01f, half ? 1e-3 : 1e-5);
    }
  }
  auto bad = renderer->render(front_camera(0, 10));
  EXPECT_FALSE(bad.ok());
}

TEST_F(Gl, InstancedAndExpandedQuadsGiveTheSameImage) {
  SplatScene scene;
  scene.resize(500, 0);
  for (size_t i = 0; i < scene.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      scene.positions[3 * i + size_t(a)] = 0.3f * std::sin(float(i * 3 + size_t(a)) * 1.7f);
      scene.log_scales[3 * i + size_t(a)] = std::log(0.02f + 0.02f * std::cos(float(i + size_t(a))));
      scene.sh_of(i)[a] = std::sin(float(i) * 0.37f + float(a));
    }
    scene.opacity_logits[i] = std::sin(float(i) * 0.11f) * 3.f;
  }
  ASSERT_TRUE(renderer->set_scene(scene).ok());
  cine::gpu::RenderSettings s;
  s.background = {0.1f, 0.2f, 0.3f};
  ASSERT_TRUE(renderer->render(front_camera(80, 60), s).ok());
  const cine::Image instanced = renderer->read_image(4);
  s.quads = cine::gpu::QuadDraw::expanded;
  ASSERT_TRUE(renderer->render(front_camera(80, 60), s).ok());
  const cine::Image expanded = renderer->read_image(4);
  EXPECT_EQ(instanced.pixels, expanded.pixels);  // same fragments, same blending order
}

TEST_F(Gl, NonFiniteSplatsAreCulledLikeTheReference) {
  const SplatScene good = two_splats();
  ASSERT_TRUE(renderer->set_scene(good).ok());
  ASSERT_TRUE(renderer->render(front_camera(40, 30)).ok());
  const cine::Image expected = renderer->read_image(4);
  // The same two splats plus three broken ones: NaN position, NaN opacity, infinite scale.
  SplatScene bad;
  bad.resize(5, 1);
  for (size_t i = 0; i < 5; ++i) {
    const size_t src = i % 2;
    std::copy_n(&good.positions[3 * src], 3, &bad.positions[3 * i]);
    std::copy_n(&good.log_scales[3 * src], 3, &bad.log_scales[3 * i]);
    std::copy_n(good.sh_of(src), 3 * good.sh_per_channel(), bad.sh_of(i));
    bad.opacity_logits[i] = good.opacity_logits[src];
  }
  bad.positions[3 * 2] = std::nanf("");
  bad.opacity_logits[3] = std::nanf("");
  bad.log_scales[3 * 4] = INFINITY;
  ASSERT_TRUE(renderer->set_scene(bad).ok());
  ASSERT_TRUE(renderer->render(front_camera(40, 30)).ok());
  const cine::Image got = renderer->read_image(4);
  for (float v : got.pixels) ASSERT_TRUE(std::isfinite(v));
  // Splats 0 and 1 are the good pair; the copies 2..4 are culled, so the image matches up to the
  // order of equal-depth duplicates (none survive).
  for (size_t i = 0; i < got.pixels.size(); ++i) ASSERT_NEAR(got.pixels[i], expected.pixels[i], 1e-6f) << i;
}

TEST_F(Gl, EmptySceneIsBackground) {
  ASSERT_TRUE(renderer->set_scene(SplatScene{}).ok());
  cine::gpu::RenderSettings s;
  s.background = {0.25f, 0.5f, 0.75f};
  ASSERT_TRUE(renderer->render(front_camera(8, 8), s).ok());
  const cine::Image img = renderer->read_image(3);
  EXPECT_FLOAT_EQ(img.at(3, 3, 0), 0.25f);
  EXPECT_FLOAT_EQ(img.at(3, 3, 2), 0.75f);
}

}  // namespace

namespace {

// A scene over the largest buffer the renderer may use is refused with a message before anything is
// uploaded, and the renderer goes on drawing the scene it had (no crash, no black frame). The limit
// is forced small here; the real one (GL_MAX_SHADER_STORAGE_BLOCK_SIZE) is checked the same way.
TEST_F(Gl, SceneOverTheBufferLimitIsRefusedWithAMessageAndTheOldSceneStays) {
  ASSERT_TRUE(renderer->set_scene(two_splats()).ok());
  renderer->set_max_buffer_bytes(1 << 20);
  SplatScene big;
  big.resize(30000, 3);  // 30000 x 48 bytes projected = 1.4 MiB
  const cine::Status st = renderer->set_scene(big);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("30000 splats at SH degree 3 need a 2 MiB buffer, over the renderer's buffer cap of 1 MiB"),
            std::string::npos)
      << st.message();
  EXPECT_NE(st.message().find("--renderer cpu"), std::string::npos) << st.message();
  ASSERT_TRUE(renderer->render(front_camera(64, 48)).ok());
  const cine::Image img = renderer->read_image(3);
  EXPECT_GT(img.at(32, 24, 0), 0.95f);  // still the red splat in front
  // Under the cap, the same renderer takes a scene again.
  SplatScene fits;
  fits.resize(1000, 3);
  EXPECT_TRUE(renderer->set_scene(fits).ok());
}

}  // namespace
