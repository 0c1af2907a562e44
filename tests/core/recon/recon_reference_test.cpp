// The training rasterizer's forward pass against the CPU reference renderer (raster_cpu.h): the same
// 3DGS model, so every pixel agrees to 1e-5, and the same Gaussians are rendered with the same radii.
#include <gtest/gtest.h>

#include <cmath>

#include "cine/render/raster_cpu.h"
#include "cine/recon/rasterizer.h"
#include "core/recon/recon_test_scenes.h"

namespace {

void expect_matches_reference(const cine::SplatScene& scene, const cine::Camera& cam, const cine::Vec3f& bg) {
  cine::RenderOptions ro;
  ro.background = bg;
  const cine::RenderResult ref = cine::render_cpu(scene, cam, ro);
  cine::recon::ForwardState st;
  cine::recon::RasterSettings rs;
  rs.background = bg;
  cine::recon::render_forward(scene, cam, rs, st);
  ASSERT_EQ(st.image.pixels.size(), ref.color.pixels.size());
  double worst = 0;
  for (size_t k = 0; k < ref.color.pixels.size(); ++k)
    worst = std::max(worst, double(std::abs(st.image.pixels[k] - ref.color.pixels[k])));
  EXPECT_LE(worst, 1e-5) << "largest per-pixel difference";
  std::vector<cine::ProjectedSplat> splats;
  cine::preprocess_splats(scene, cam, splats);
  for (size_t i = 0; i < scene.size(); ++i)
    if (st.radius[i] > 0) {  // (ours also skips splats that can never reach alpha 1/255)
      EXPECT_EQ(st.radius[i], splats[i].radius) << i;
    }
}

TEST(ReconReference, ForwardMatchesReferenceRenderer) {
  // Dense overlapping scene (early termination, clamped alphas, off-screen and behind-camera splats).
  cine::SplatScene scene = cine::test::random_scene(1500, 21, 1.2f, 0.08f, 3);
  for (size_t i = 0; i < scene.size(); i += 7) scene.opacity_logits[i] = 6.f;  // opacity ~0.9975 -> alpha clamp
  for (size_t i = 0; i < scene.size(); ++i) {  // SplatScene holds unit quaternions (the trainer normalises itself)
    float* q = &scene.rotations[4 * i];
    const float n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (int a = 0; a < 4; ++a) q[a] /= n;
  }
  const cine::Vec3f bg(0.3f, 0.6f, 0.1f);
  for (const cine::Camera& cam : cine::test::ring_cameras(3, 72, 2.2f)) expect_matches_reference(scene, cam, bg);
  // A non-square image whose size is not a multiple of the tile size, off-centre principal point.
  cine::Camera cam = cine::Camera::look_at(cine::Vec3f(0.3f, 0.5f, 2.5f), cine::Vec3f::Zero(), cine::Vec3f(0, 1, 0), 55.f, 61, 37);
  cam.cx += 3.5f;
  expect_matches_reference(scene, cam, bg);
}

}  // namespace
