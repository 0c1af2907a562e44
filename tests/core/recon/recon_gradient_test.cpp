// The analytic backward pass of the training rasterizer against central finite differences, one
// parameter group at a time, on a tiny scene (4 Gaussians, 32x32).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "cine/recon/rasterizer.h"
#include "core/recon/recon_test_scenes.h"

namespace {

using namespace cine;
using namespace cine::recon;

struct Fixture {
  SplatScene scene = test::random_scene(4, 7, 0.4f, 0.3f, 3);
  Camera camera = test::ring_cameras(1, 32)[0];
  RasterSettings settings;
  std::vector<float> weights;  // dL/dimage: the loss is sum(weights * image)
  Fixture() {
    settings.background = Vec3f(0.2f, 0.5f, 0.9f);
    Rng rng(99);
    weights.resize(32 * 32 * 3);
    for (float& w : weights) w = float(rng.uniform(-1.0, 1.0));
  }
  double loss(const SplatScene& s) {
    ForwardState st;
    render_forward(s, camera, settings, st);
    double l = 0;
    for (size_t k = 0; k < weights.size(); ++k) l += double(weights[k]) * st.image.pixels[k];
    return l;
  }
};

// Checks every entry of one parameter array; an entry passes if one of four step sizes agrees (a step
// can cross the 1/255 cut-off or a tile edge, where the forward model is discontinuous).
void check_group(Fixture& f, std::vector<float> SplatScene::*member, std::vector<float> SplatGradients::*gmember,
                 const std::string& name, double step) {
  ForwardState st;
  render_forward(f.scene, f.camera, f.settings, st);
  SplatGradients g;
  render_backward(f.scene, f.camera, f.settings, st, f.weights, g);
  const std::vector<float>& analytic = g.*gmember;
  double max_abs = 0;
  for (float v : analytic) max_abs = std::max(max_abs, double(std::abs(v)));
  ASSERT_GT(max_abs, 0.0) << name;
  int checked = 0;
  for (size_t k = 0; k < analytic.size(); ++k) {
    const double a = analytic[k];
    if (std::abs(a) < 1e-2 * max_abs) continue;  // tiny: finite differences are noise there
    bool ok = false;
    double best = 1e9, fd_best = 0;
    for (double h : {step, step / 3, step / 30, step / 100}) {
      SplatScene plus = f.scene, minus = f.scene;
      (plus.*member)[k] += float(h);
      (minus.*member)[k] -= float(h);
      const double hp = double((plus.*member)[k]) - double((f.scene.*member)[k]);
      const double hm = double((f.scene.*member)[k]) - double((minus.*member)[k]);
      const double fd = (f.loss(plus) - f.loss(minus)) / (hp + hm);
      const double rel = std::abs(fd - a) / std::max(std::abs(fd), std::abs(a));
      if (rel < best) best = rel, fd_best = fd;
      if (rel < 1e-2) { ok = true; break; }
    }
    EXPECT_TRUE(ok) << name << "[" << k << "]: analytic " << a << " vs finite difference " << fd_best
                    << " (relative error " << best << ")";
    ++checked;
  }
  EXPECT_GT(checked, 0) << name;
}

TEST(ReconGradient, Positions) { Fixture f; check_group(f, &SplatScene::positions, &SplatGradients::positions, "positions", 1e-2); }
TEST(ReconGradient, LogScales) { Fixture f; check_group(f, &SplatScene::log_scales, &SplatGradients::log_scales, "log_scales", 1e-2); }
TEST(ReconGradient, Rotations) { Fixture f; check_group(f, &SplatScene::rotations, &SplatGradients::rotations, "rotations", 1e-2); }
TEST(ReconGradient, Opacity) { Fixture f; check_group(f, &SplatScene::opacity_logits, &SplatGradients::opacity_logits, "opacity", 1e-2); }
TEST(ReconGradient, SphericalHarmonics) { Fixture f; check_group(f, &SplatScene::sh, &SplatGradients::sh, "sh", 1e-2); }

}  // namespace
