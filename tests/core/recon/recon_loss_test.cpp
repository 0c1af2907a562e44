// Loss gradients against finite differences: D-SSIM (with its blur adjoint), L2, the shape penalty.
#include <gtest/gtest.h>

#include <cmath>

#include "cine/recon/losses.h"
#include "cine/rng.h"
#include "core/recon/recon_test_scenes.h"

namespace {

namespace r = cine::recon;

cine::Image noise(int w, int h, uint64_t seed) {
  cine::Image im(w, h, 3);
  cine::Rng rng(seed);
  for (float& p : im.pixels) p = float(rng.uniform(0.1, 0.9));
  return im;
}

TEST(ReconLoss, SsimOfIdenticalImagesIsOne) {
  const cine::Image a = noise(20, 14, 1);
  EXPECT_NEAR(r::ssim(a, a), 1.0, 1e-6);
  EXPECT_LT(r::ssim(a, noise(20, 14, 2)), 0.5);
}

TEST(ReconLoss, DssimGradientMatchesFiniteDifferences) {
  cine::Image a = noise(13, 11, 3);
  const cine::Image b = noise(13, 11, 4);
  std::vector<float> g(a.pixels.size(), 0.f);
  r::SsimWorkspace ws;
  r::dssim_loss(a, b, g, 1.f, ws);
  int checked = 0;
  for (size_t k = 0; k < a.pixels.size(); k += 7) {
    const float h = 1e-2f, v = a.pixels[k];
    a.pixels[k] = v + h;
    std::vector<float> tmp(a.pixels.size(), 0.f);
    const double lp = r::dssim_loss(a, b, tmp, 1.f, ws);
    a.pixels[k] = v - h;
    const double lm = r::dssim_loss(a, b, tmp, 1.f, ws);
    a.pixels[k] = v;
    const double fd = (lp - lm) / (2.0 * h);
    EXPECT_NEAR(g[k], fd, 1e-2 * std::abs(fd) + 2e-6) << k;
    ++checked;
  }
  EXPECT_GT(checked, 50);
}

TEST(ReconLoss, L2AndShapeGradients) {
  const cine::Image a = noise(8, 8, 5), b = noise(8, 8, 6);
  std::vector<float> g;
  const double l = r::l2_loss(a, b, g);
  double direct = 0;
  for (size_t k = 0; k < a.pixels.size(); ++k) direct += double(a.pixels[k] - b.pixels[k]) * (a.pixels[k] - b.pixels[k]);
  EXPECT_NEAR(l, direct / double(a.pixels.size()), 1e-9);
  EXPECT_FLOAT_EQ(g[5], 2.f * (a.pixels[5] - b.pixels[5]) / float(a.pixels.size()));

  cine::SplatScene s = cine::test::random_scene(6, 2, 0.5f, 0.2f, 0);
  std::vector<float> gs(s.log_scales.size(), 0.f);
  const double v = r::shape_loss(s, gs, 2.f);
  EXPECT_GT(v, 0.0);
  EXPECT_LT(v, 1.0);
  for (size_t k = 0; k < gs.size(); ++k) {
    const float h = 1e-3f, x = s.log_scales[k];
    std::vector<float> tmp(gs.size(), 0.f);
    s.log_scales[k] = x + h;
    const double lp = r::shape_loss(s, tmp, 2.f);
    s.log_scales[k] = x - h;
    const double lm = r::shape_loss(s, tmp, 2.f);
    s.log_scales[k] = x;
    EXPECT_NEAR(gs[k], 2.0 * (lp - lm) / (2.0 * h), 1e-3) << k;
  }
}

}  // namespace
