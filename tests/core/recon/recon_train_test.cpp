// Training behaviour: determinism across thread counts, a tiny fit improves PSNR, per-image exposure
// compensation learns a darkened photo, checkpoint/resume equals an uninterrupted run, density control changes counts as designed, evaluation JSON.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cine/parallel.h"
#include "cine/recon/checkpoint.h"
#include "cine/recon/evaluate.h"
#include "cine/recon/initialize.h"
#include "cine/recon/trainer.h"
#include "core/recon/recon_test_scenes.h"
#include "test_support.h"

namespace {

namespace r = cine::recon;
using cine::Camera;
using cine::SplatScene;
using cine::Vec3f;

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

// Views of a known random scene: the target a fit should reach.
std::vector<r::TrainView> synthetic_views(int count, int size, const Vec3f& bg) {
  const SplatScene truth = cine::test::random_scene(40, 3, 0.5f, 0.12f, 1);
  std::vector<r::TrainView> views;
  r::ForwardState st;
  r::RasterSettings rs;
  rs.background = bg;
  int k = 0;
  for (const Camera& cam : cine::test::ring_cameras(count, size)) {
    r::render_forward(truth, cam, rs, st);
    views.push_back({"view" + std::to_string(k++), cam, st.image});
  }
  return views;
}

r::TrainConfig tiny_config(int iterations) {
  r::TrainConfig c;
  c.iterations = iterations;
  c.background = Vec3f(1, 1, 1);
  c.sh_degree = 1;
  c.densify_from = 10;
  c.densify_interval = 15;
  c.densify_until = iterations - 5;
  c.opacity_reset_interval = 1000000;
  c.densify_grad_threshold = 1e-4f;
  c.densify.max_gaussians = 600;
  c.lr.position = 1.6e-3f;  // a tiny scene moves its points far relative to its extent
  c.seed = 5;
  return c;
}

TEST(ReconRasterizer, BitwiseIdenticalAtAnyThreadCount) {
  const SplatScene scene = cine::test::random_scene(400, 11, 0.8f, 0.06f, 3);
  const Camera cam = cine::test::ring_cameras(1, 80)[0];
  r::RasterSettings rs;
  rs.background = Vec3f(0.1f, 0.2f, 0.3f);
  std::vector<float> w(80 * 80 * 3);
  cine::Rng rng(3);
  for (float& x : w) x = float(rng.uniform(-1.0, 1.0));
  std::vector<float> image[3];
  r::SplatGradients grads[3];
  std::vector<float> m2d[3];
  const int saved = cine::thread_count();
  const int threads[3] = {1, 2, 5};
  for (int k = 0; k < 3; ++k) {
    cine::set_thread_count(threads[k]);
    r::ForwardState st;
    r::render_forward(scene, cam, rs, st);
    r::render_backward(scene, cam, rs, st, w, grads[k], &m2d[k]);
    image[k] = st.image.pixels;
  }
  cine::set_thread_count(saved);
  for (int k = 1; k < 3; ++k) {
    EXPECT_TRUE(same_bits(image[0], image[k])) << threads[k] << " threads";
    EXPECT_TRUE(same_bits(grads[0].positions, grads[k].positions));
    EXPECT_TRUE(same_bits(grads[0].log_scales, grads[k].log_scales));
    EXPECT_TRUE(same_bits(grads[0].rotations, grads[k].rotations));
    EXPECT_TRUE(same_bits(grads[0].opacity_logits, grads[k].opacity_logits));
    EXPECT_TRUE(same_bits(grads[0].sh, grads[k].sh));
    EXPECT_TRUE(same_bits(m2d[0], m2d[k]));
  }
}

TEST(ReconTrain, TinyFitRaisesPsnr) {
  const auto views = synthetic_views(3, 32, Vec3f(1, 1, 1));
  cine::Aabb box;
  box.min = Vec3f::Constant(-0.6f), box.max = Vec3f::Constant(0.6f);
  r::Trainer t = r::make_trainer(r::random_scene_in_box(box, 150, 0, 9), views, tiny_config(120));
  const double before = r::evaluate(t.params, views, t.config.background, 0, false).mean_psnr;
  r::TrainLoopOptions o;
  o.progress_every = 0;
  ASSERT_TRUE(r::train(t, views, o).ok());
  const double after = r::evaluate(r::exported_scene(t), views, t.config.background, -1, false).mean_psnr;
  EXPECT_GT(after, before + 6.0) << "before " << before << " dB, after " << after << " dB";
  EXPECT_NE(t.params.size(), size_t(150)) << "density control never changed the count";
}

// A timed run: the schedule follows the clock, every phase happens, the run ends on time.
TEST(ReconTrain, TimeBudgetEndsOnTimeAfterEveryPhase) {
  const auto views = synthetic_views(3, 32, Vec3f(1, 1, 1));
  cine::Aabb box;
  box.min = Vec3f::Constant(-0.6f), box.max = Vec3f::Constant(0.6f);
  r::TrainConfig c = tiny_config(0);
  // An instrumented build runs each iteration several times slower: at 1.5 s TSan got 10 iterations
  // and no densification, so the budget (and the overshoot allowed, about an iteration) scale with it.
  const double budget = 1.5 * cine::test::build_slowdown(), overshoot = 0.5 * cine::test::build_slowdown();
  c.time_budget_seconds = budget;
  c.densify_until = -1;          // on the clock: densification stops at half the budget
  c.opacity_reset_interval = 20;  // resets every 10% of the run, at least 20 iterations apart
  r::Trainer t = r::make_trainer(r::random_scene_in_box(box, 150, 0, 9), views, c);
  const double before = r::evaluate(t.params, views, c.background, 0, false).mean_psnr;
  int coarse = 0, fine = 0, densified = 0, resets = 0, max_sh = 0;
  double last_densify = -1, first_fine = 2, last_coarse = -1, last_lr_check = 0;
  r::TrainLoopOptions o;
  o.progress_every = 0;
  o.after_step = [&](const r::Trainer& tr, const r::StepInfo& info) {
    const double f = r::run_fraction(tr);
    if (info.coarse) ++coarse, last_coarse = f;
    else ++fine, first_fine = std::min(first_fine, f);
    if (info.densified) ++densified, last_densify = f;
    resets += info.opacity_reset;
    max_sh = std::max(max_sh, info.sh_degree);
    last_lr_check = f;
  };
  const auto start = std::chrono::steady_clock::now();
  ASSERT_TRUE(r::train(t, views, o).ok());
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_GE(wall, budget);
  EXPECT_LT(wall, budget + overshoot) << "ran past its budget";
  EXPECT_GE(t.elapsed_seconds, budget);
  EXPECT_TRUE(r::run_finished(t));
  EXPECT_GT(coarse, 0);
  EXPECT_GT(fine, 0);
  EXPECT_LE(last_coarse, 0.3 + 1e-9) << "coarse-to-fine ends at 30% of the budget";
  EXPECT_GE(first_fine, 0.3 - 0.05);
  EXPECT_GT(densified, 0);
  EXPECT_LT(last_densify, 0.5) << "densification stops at half the budget";
  EXPECT_GE(resets, 1);
  EXPECT_LE(resets, 5);  // every 10% of the run while densifying: at f = 0.1 .. 0.4
  EXPECT_EQ(max_sh, 1);
  // Steps go on into the last part of the budget (a loaded machine can stall a step for ~0.2 s,
  // which at 0.9 failed one run in six beside two builds).
  EXPECT_GT(last_lr_check, 0.75);
  EXPECT_GT(r::evaluate(r::exported_scene(t), views, c.background, -1, false).mean_psnr, before + 4.0);
  std::printf("timed run: %d iterations in %.3f s (budget %.1f s): %d coarse, %d densifications, %d opacity resets\n",
              t.iteration, wall, budget, coarse, densified, resets);
}

// A timed run with max_iterations ends there, long before its budget, at 100% of its schedule; while
// the cap is ahead of the clock the schedule follows iterations only, so two such runs give the same bits.
TEST(ReconTrain, TimedRunEndsAtMaxIterationsWhenThatComesFirst) {
  const auto views = synthetic_views(3, 32, Vec3f(1, 1, 1));
  cine::Aabb box;
  box.min = Vec3f::Constant(-0.6f), box.max = Vec3f::Constant(0.6f);
  r::TrainConfig c = tiny_config(0);
  c.time_budget_seconds = 600;  // far more than 120 tiny iterations take
  c.max_iterations = 120;
  c.densify_until = -1, c.densify_from = 10;  // on the run's fraction: densification stops at half of it
  auto run = [&](int* last_densify) {
    r::Trainer t = r::make_trainer(r::random_scene_in_box(box, 150, 0, 9), views, c);
    r::TrainLoopOptions o;
    o.progress_every = 0;
    *last_densify = 0;
    o.after_step = [&](const r::Trainer& tr, const r::StepInfo& info) {
      if (info.densified) *last_densify = tr.iteration;
    };
    EXPECT_TRUE(r::train(t, views, o).ok());
    return t;
  };
  int last_a = 0, last_b = 0;
  const r::Trainer a = run(&last_a), b = run(&last_b);
  EXPECT_EQ(a.iteration, 120);
  EXPECT_TRUE(r::run_finished(a));
  EXPECT_DOUBLE_EQ(r::run_fraction(a), 1.0);
  EXPECT_LT(a.elapsed_seconds, 0.5 * c.time_budget_seconds);
  EXPECT_EQ(r::seconds_left(a, 10.0), 0.0);
  EXPECT_GT(last_a, 0);
  EXPECT_LE(last_a, 60) << "densification stops at half of the 120 iterations";
  EXPECT_EQ(last_a, last_b);
  EXPECT_TRUE(same_bits(a.params.positions, b.params.positions));
  EXPECT_TRUE(same_bits(a.params.sh, b.params.sh));
}

// The opacity reset caps at opacity_reset_value: 3DGS's 0.01 by default, splatfacto's 0.2 when asked.
TEST(ReconTrain, OpacityResetCapsAtItsValue) {
  const auto views = synthetic_views(3, 32, Vec3f(1, 1, 1));
  cine::Aabb box;
  box.min = Vec3f::Constant(-0.6f), box.max = Vec3f::Constant(0.6f);
  for (float value : {0.01f, 0.2f}) {
    r::TrainConfig c = tiny_config(40);
    c.opacity_reset_interval = 40;  // one reset, at the last step
    c.densify_until = 41;
    c.opacity_reset_value = value;
    SplatScene init = r::random_scene_in_box(box, 150, 0, 9);
    for (size_t i = 0; i < init.size(); ++i) init.opacity_logits[i] = cine::logit(i % 2 ? 0.9f : 0.05f);
    r::Trainer t = r::make_trainer(init, views, c);
    bool reset = false;
    while (!r::run_finished(t)) reset |= r::train_step(t, views).opacity_reset;
    ASSERT_TRUE(reset);
    float top = 0.f;
    size_t at_cap = 0;
    for (float l : t.params.opacity_logits) {
      top = std::max(top, cine::sigmoid(l));
      at_cap += std::abs(cine::sigmoid(l) - value) < 1e-5f;
    }
    EXPECT_LE(top, value + 1e-6f);
    EXPECT_GT(at_cap, t.params.size() / 4) << "the opaque half sits at the cap " << value;
  }
}

// Masked pixels take no loss: a view whose right half is garbage trains as well as a clean one
// when that half has weight 0, and a step on a view with weight 0 everywhere moves nothing.
TEST(ReconTrain, MaskedPixelsTakeNoLoss) {
  const auto clean = synthetic_views(3, 32, Vec3f(1, 1, 1));
  auto garbage = clean, masked = clean;
  for (size_t v = 0; v < clean.size(); ++v) {
    masked[v].weight = cine::Image(32, 32, 1, 1.f);
    for (int y = 0; y < 32; ++y)
      for (int x = 16; x < 32; ++x) {
        for (int c = 0; c < 3; ++c) garbage[v].image.at(x, y, c) = masked[v].image.at(x, y, c) = c == 0 ? 1.f : 0.f;
        masked[v].weight.at(x, y, 0) = 0.f;
      }
  }
  cine::Aabb box;
  box.min = Vec3f::Constant(-0.6f), box.max = Vec3f::Constant(0.6f);
  auto fit = [&](const std::vector<r::TrainView>& views) {
    r::Trainer t = r::make_trainer(r::random_scene_in_box(box, 150, 0, 9), views, tiny_config(120));
    r::TrainLoopOptions o;
    o.progress_every = 0;
    EXPECT_TRUE(r::train(t, views, o).ok());
    // Scored on the left half of the clean views, which every run saw as it is.
    auto left = clean;
    for (auto& v : left) {
      v.image = cine::Image(16, 32, 3);
      v.camera.width = 16;
    }
    for (size_t k = 0; k < left.size(); ++k)
      for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 16; ++x)
          for (int c = 0; c < 3; ++c) left[k].image.at(x, y, c) = clean[k].image.at(x, y, c);
    return r::evaluate(r::exported_scene(t), left, t.config.background, -1, false).mean_psnr;
  };
  const double on_clean = fit(clean), on_masked = fit(masked), on_garbage = fit(garbage);
  EXPECT_GT(on_masked, on_clean - 2.0) << "clean " << on_clean << " dB, masked " << on_masked << " dB";
  EXPECT_GT(on_masked, on_garbage + 2.0) << "garbage " << on_garbage << " dB, masked " << on_masked << " dB";
  // Scoring a masked view counts only its unmasked pixels: a render that is right there but wrong
  // under the mask scores as if the mask were the whole image.
  auto scored = clean;
  for (auto& v : scored) {
    v.weight = cine::Image(32, 32, 1, 1.f);
    for (int y = 0; y < 32; ++y)
      for (int x = 16; x < 32; ++x) v.weight.at(x, y, 0) = 0.f;
  }
  const SplatScene truth = cine::test::random_scene(40, 3, 0.5f, 0.12f, 1);
  EXPECT_GT(r::evaluate(truth, scored, Vec3f(1, 1, 1)).mean_psnr, 90.0);
  auto wrong = scored;
  for (auto& v : wrong)
    for (int y = 0; y < 32; ++y)
      for (int x = 16; x < 32; ++x) v.image.at(x, y, 1) = 0.f;
  EXPECT_GT(r::evaluate(truth, wrong, Vec3f(1, 1, 1)).mean_psnr, 90.0) << "a masked error counted";
  for (auto& v : wrong) v.weight.at(3, 3, 0) = 1.f, v.image.at(3, 3, 1) += 0.5f;
  EXPECT_LT(r::evaluate(truth, wrong, Vec3f(1, 1, 1)).mean_psnr, 40.0) << "an unmasked error did not count";
  std::printf("left half: clean %.2f dB, right half garbage and masked %.2f dB, unmasked %.2f dB\n", on_clean, on_masked,
              on_garbage);

  auto unseen = clean;
  for (auto& v : unseen) v.weight = cine::Image(32, 32, 1, 0.f);
  r::TrainConfig c = tiny_config(10);
  c.densify_from = 1000;
  r::Trainer t = r::make_trainer(cine::test::random_scene(20, 4, 0.5f, 0.12f, 1), unseen, c);
  const SplatScene before = t.params;
  r::train_step(t, unseen);
  EXPECT_TRUE(same_bits(before.positions, t.params.positions));
  EXPECT_TRUE(same_bits(before.sh, t.params.sh));
}

// Photos of an opaque white wall: on a white training background, transparency is as good as white
// paint, so the fit stays see-through; on a random background every step it has to turn opaque.
TEST(ReconTrain, RandomBackgroundMakesWhatThePhotosSeeOpaque) {
  std::vector<r::TrainView> wall;
  for (const Camera& cam : cine::test::ring_cameras(3, 32)) wall.push_back({"wall", cam, cine::Image(32, 32, 3, 1.f)});
  cine::Aabb box;
  box.min = Vec3f::Constant(-0.6f), box.max = Vec3f::Constant(0.6f);
  auto fit = [&](bool random_background, double* alpha) {
    r::TrainConfig c = tiny_config(150);
    c.random_background = random_background;
    r::Trainer t = r::make_trainer(r::random_scene_in_box(box, 150, 0, 9), wall, c);
    r::TrainLoopOptions o;
    o.progress_every = 0;
    EXPECT_TRUE(r::train(t, wall, o).ok());
    const SplatScene s = r::exported_scene(t);
    r::ForwardState st;
    r::RasterSettings rs;
    rs.sh_degree = r::active_sh_degree(t);
    *alpha = 0;
    for (const auto& v : wall) {
      r::render_forward(s, v.camera, rs, st);
      for (float T : st.final_T) *alpha += (1.0 - T) / double(st.final_T.size() * wall.size());
    }
    return r::evaluate(s, wall, Vec3f(0, 0, 0), -1, false).mean_psnr;  // the wall shown on black
  };
  double alpha_fixed = 0, alpha_random = 0;
  const double on_black_fixed = fit(false, &alpha_fixed), on_black_random = fit(true, &alpha_random);
  std::printf("mean opacity of the render: white background %.3f, random %.3f; on black %.2f / %.2f dB\n", alpha_fixed,
              alpha_random, on_black_fixed, on_black_random);
  EXPECT_GT(alpha_random, alpha_fixed + 0.1);
  EXPECT_GT(on_black_random, on_black_fixed + 1.0);
}

// One photo of four taken darker (× 0.6; black background, which darkening leaves black): with
// exposure compensation its transform learns the darkening and the others stay alike, so the scene
// explains every photo; without it the scene can only compromise between them.
TEST(ReconTrain, ExposureOfADarkenedPhotoConvergesDarker) {
  const Vec3f black(0, 0, 0);
  const auto clean = synthetic_views(4, 32, black);
  auto photos = clean;
  for (float& v : photos[1].image.pixels) v *= 0.6f;
  cine::Aabb box;
  box.min = Vec3f::Constant(-0.6f), box.max = Vec3f::Constant(0.6f);
  // Mean PSNR of each photo against the scene's render seen through that photo's transform (the
  // identity without exposure compensation).
  auto fit = [&](bool exposure, double* photo_psnr) {
    r::TrainConfig c = tiny_config(240);
    c.background = black;
    c.exposure = exposure;
    r::Trainer t = r::make_trainer(r::random_scene_in_box(box, 150, 0, 9), photos, c);
    r::TrainLoopOptions o;
    o.progress_every = 0;
    EXPECT_TRUE(r::train(t, photos, o).ok());
    r::ForwardState st;
    r::RasterSettings rs;
    rs.background = black;
    rs.sh_degree = r::active_sh_degree(t);
    cine::Image seen;
    *photo_psnr = 0;
    for (size_t i = 0; i < photos.size(); ++i) {
      r::render_forward(t.params, photos[i].camera, rs, st);
      if (exposure) r::apply_exposure(t.exposure.of(i), st.image, seen);
      *photo_psnr += cine::psnr(exposure ? seen : st.image, photos[i].image) / double(photos.size());
    }
    return t;
  };
  double with_psnr = 0, without_psnr = 0;
  const r::Trainer with = fit(true, &with_psnr);
  fit(false, &without_psnr);
  ASSERT_EQ(with.exposure.views(), photos.size());
  double gain[4], others = 0, mean = 0;
  for (size_t i = 0; i < 4; ++i) gain[i] = r::exposure_gain(with.exposure.of(i)), mean += gain[i] / 4;
  for (size_t i : {0, 2, 3}) others += gain[i] / 3;
  std::printf("exposure gains %.3f %.3f %.3f %.3f; photos explained %.2f dB with, %.2f dB without\n", gain[0], gain[1],
              gain[2], gain[3], with_psnr, without_psnr);
  EXPECT_LT(gain[1], 0.8 * others) << "the darkened photo's transform did not learn the darkening";
  EXPECT_GT(gain[1], 0.4 * others);
  for (size_t i : {0, 2, 3}) EXPECT_NEAR(gain[i], others, 0.1) << "view " << i;
  EXPECT_NEAR(mean, 1.0, 1e-4) << "the transforms are kept centred on the identity";
  EXPECT_GT(with_psnr, without_psnr + 1.0);
}

// exposure_backward is the adjoint of apply_exposure, in the pixels and in the parameters
// (the transform is linear in both, so central differences are exact up to rounding).
TEST(ReconTrain, ExposureGradientsMatchFiniteDifferences) {
  cine::Rng rng(7);
  cine::Image x(5, 4, 3);
  std::vector<float> w(x.pixels.size());
  for (float& v : x.pixels) v = float(rng.uniform());
  for (float& v : w) v = float(rng.uniform(-1.0, 1.0));
  float p[r::kExposureParams];
  for (float& v : p) v = float(rng.uniform(-0.5, 1.5));
  auto loss = [&](const float* q, const cine::Image& in) {
    cine::Image out;
    r::apply_exposure(q, in, out);
    double s = 0;
    for (size_t i = 0; i < w.size(); ++i) s += double(w[i]) * out.pixels[i];
    return s;
  };
  std::vector<float> grad = w;
  float grad_p[r::kExposureParams] = {};
  r::exposure_backward(p, x, grad, grad_p);
  const float h = 1e-2f;
  for (int k = 0; k < r::kExposureParams; ++k) {
    float a[r::kExposureParams], b[r::kExposureParams];
    std::copy(p, p + r::kExposureParams, a), std::copy(p, p + r::kExposureParams, b);
    a[k] += h, b[k] -= h;
    EXPECT_NEAR(grad_p[k], (loss(a, x) - loss(b, x)) / (2 * h), 1e-3) << "parameter " << k;
  }
  for (size_t i = 0; i < x.pixels.size(); i += 7) {
    cine::Image a = x, b = x;
    a.pixels[i] += h, b.pixels[i] -= h;
    EXPECT_NEAR(grad[i], (loss(p, a) - loss(p, b)) / (2 * h), 1e-3) << "pixel value " << i;
  }
}

TEST(ReconTrain, L1SsimLossAlsoFits) {
  const auto views = synthetic_views(3, 32, Vec3f(1, 1, 1));
  cine::Aabb box;
  box.min = Vec3f::Constant(-0.6f), box.max = Vec3f::Constant(0.6f);
  r::TrainConfig c = tiny_config(80);
  c.loss = r::PhotoLoss::l1_ssim;
  c.shape_lambda = 0.1f;
  r::Trainer t = r::make_trainer(r::random_scene_in_box(box, 150, 0, 9), views, c);
  const double before = r::evaluate(t.params, views, c.background, 0, false).mean_psnr;
  r::TrainLoopOptions o;
  o.progress_every = 0;
  ASSERT_TRUE(r::train(t, views, o).ok());
  EXPECT_GT(r::evaluate(t.params, views, c.background, -1, false).mean_psnr, before + 4.0);
}

TEST(ReconTrain, ResumeFromCheckpointEqualsUninterruptedRun) {
  const auto views = synthetic_views(3, 32, Vec3f(1, 1, 1));
  cine::Aabb box;
  box.min = Vec3f::Constant(-0.6f), box.max = Vec3f::Constant(0.6f);
  const SplatScene init = r::random_scene_in_box(box, 120, 0, 4);
  const r::TrainConfig c = tiny_config(50);
  r::TrainLoopOptions o;
  o.progress_every = 0;
  r::Trainer straight = r::make_trainer(init, views, c);
  ASSERT_TRUE(r::train(straight, views, o).ok());

  const auto dir = cine::test::scratch_dir("recon_resume");
  r::Trainer first = r::make_trainer(init, views, c);
  // Interrupted mid-epoch, between densifications, the way SIGINT stops a run.
  std::atomic<bool> stop{false};
  r::TrainLoopOptions interrupted = o;
  interrupted.stop = &stop;
  interrupted.after_step = [&](const r::Trainer& t, const r::StepInfo&) { stop = t.iteration == 23; };
  ASSERT_TRUE(r::train(first, views, interrupted).ok());
  ASSERT_EQ(first.iteration, 23);
  ASSERT_TRUE(r::save_checkpoint(dir / "ckpt.bin", first).ok());
  r::Trainer resumed = r::make_trainer(init, views, c);
  ASSERT_TRUE(r::load_checkpoint(dir / "ckpt.bin", resumed).ok());
  EXPECT_EQ(resumed.iteration, 23);
  ASSERT_TRUE(r::train(resumed, views, o).ok());
  EXPECT_EQ(resumed.params.size(), straight.params.size());
  EXPECT_TRUE(same_bits(resumed.params.positions, straight.params.positions));
  EXPECT_TRUE(same_bits(resumed.params.sh, straight.params.sh));
  EXPECT_TRUE(same_bits(resumed.params.opacity_logits, straight.params.opacity_logits));
  EXPECT_TRUE(same_bits(resumed.adam.v.log_scales, straight.adam.v.log_scales));

  // A damaged checkpoint is refused with the file and byte offset named, leaving the trainer as it was.
  std::ofstream(dir / "bad.bin", std::ios::binary) << "CINECKPT\x02\x00\x00\x00garbage";
  const auto bad = r::load_checkpoint(dir / "bad.bin", resumed);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("bad.bin: byte"), std::string::npos) << bad.message();
  EXPECT_EQ(resumed.iteration, 50);

  // Other training options would silently give another result: refused, naming each option.
  r::TrainConfig other = c;
  other.loss = r::PhotoLoss::l1_ssim;
  other.seed = 9;
  r::Trainer mismatched = r::make_trainer(init, views, other);
  const auto refused = r::load_checkpoint(dir / "ckpt.bin", mismatched);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.message().find("loss: checkpoint l2, this run l1ssim"), std::string::npos) << refused.message();
  EXPECT_NE(refused.message().find("seed: checkpoint " + std::to_string(c.seed) + ", this run 9"), std::string::npos) << refused.message();
  EXPECT_EQ(mismatched.iteration, 0);
  // A longer run is allowed (with a warning): the schedule then follows the new count.
  r::TrainConfig longer = c;
  longer.iterations = 80;
  r::Trainer extended = r::make_trainer(init, views, longer);
  ASSERT_TRUE(r::load_checkpoint(dir / "ckpt.bin", extended).ok());
  EXPECT_EQ(extended.iteration, 23);
}

// The exposure transforms and their Adam moments travel in the checkpoint: resuming a run with
// exposure compensation gives the same bits as not stopping it.
TEST(ReconTrain, ResumeWithExposureEqualsUninterruptedRun) {
  const auto views = synthetic_views(3, 32, Vec3f(1, 1, 1));
  cine::Aabb box;
  box.min = Vec3f::Constant(-0.6f), box.max = Vec3f::Constant(0.6f);
  const SplatScene init = r::random_scene_in_box(box, 120, 0, 4);
  r::TrainConfig c = tiny_config(30);
  c.exposure = true;
  r::TrainLoopOptions o;
  o.progress_every = 0;
  r::Trainer straight = r::make_trainer(init, views, c);
  ASSERT_TRUE(r::train(straight, views, o).ok());
  r::Trainer first = r::make_trainer(init, views, c);
  std::atomic<bool> stop{false};
  r::TrainLoopOptions interrupted = o;
  interrupted.stop = &stop;
  interrupted.after_step = [&](const r::Trainer& t, const r::StepInfo&) { stop = t.iteration == 13; };
  ASSERT_TRUE(r::train(first, views, interrupted).ok());
  const auto path = cine::test::scratch_dir("recon_resume_exposure") / "ckpt.bin";
  ASSERT_TRUE(r::save_checkpoint(path, first).ok());
  r::Trainer resumed = r::make_trainer(init, views, c);
  ASSERT_TRUE(r::load_checkpoint(path, resumed).ok());
  ASSERT_TRUE(r::train(resumed, views, o).ok());
  EXPECT_FALSE(same_bits(straight.exposure.params, first.exposure.params)) << "the transforms never moved after the stop";
  EXPECT_TRUE(same_bits(resumed.exposure.params, straight.exposure.params));
  EXPECT_TRUE(same_bits(resumed.exposure.v, straight.exposure.v));
  EXPECT_TRUE(same_bits(resumed.params.positions, straight.params.positions));
  r::TrainConfig plain = c;
  plain.exposure = false;
  r::Trainer other = r::make_trainer(init, views, plain);
  const auto refused = r::load_checkpoint(path, other);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.message().find("exposure: checkpoint 1, this run (absent)"), std::string::npos) << refused.message();
}

TEST(ReconDensify, CloneSplitPruneCounts) {
  // Five Gaussians: 0 small + large gradient (clone), 1 large + large gradient (split), 2 transparent
  // (pruned), 3 and 4 quiet.
  SplatScene s;
  s.resize(5, 0);
  for (size_t i = 0; i < 5; ++i) {
    s.positions[3 * i] = float(i);
    for (int a = 0; a < 3; ++a) s.log_scales[3 * i + a] = std::log(0.005f);
    s.opacity_logits[i] = cine::logit(0.5f);
  }
  for (int a = 0; a < 3; ++a) s.log_scales[3 + a] = std::log(0.2f);
  s.opacity_logits[2] = cine::logit(0.001f);
  r::AdamState adam;
  adam.reset_like(s);
  adam.m.positions[3 * 3] = 7.f;  // moments follow their Gaussian
  r::DensifyStats stats;
  stats.reset(5);
  for (size_t i : {0, 1}) stats.grad_accum[i] = 1.f, stats.denom[i] = 2.f;
  r::DensifyConfig dc;
  dc.extent = 1.f;
  cine::Rng rng(1);
  const r::DensifyReport rep = r::densify_and_prune(s, adam, stats, dc, rng);
  EXPECT_EQ(rep.cloned, 1u);
  EXPECT_EQ(rep.split, 1u);
  EXPECT_EQ(rep.pruned, 1u);
  ASSERT_EQ(s.size(), 6u);  // kept 0, 3, 4; clone of 0; two halves of 1
  EXPECT_FLOAT_EQ(s.positions[3 * 1], 3.f);
  EXPECT_FLOAT_EQ(adam.m.positions[3 * 1], 7.f);
  EXPECT_FLOAT_EQ(s.positions[3 * 3], 0.f);  // the clone sits on its source
  EXPECT_NEAR(std::exp(s.log_scales[3 * 4]), 0.2f / 1.6f, 1e-6);
  EXPECT_EQ(stats.grad_accum.size(), 6u);

  // The cap: with room for one more Gaussian only the stronger candidate is densified.
  SplatScene c;
  c.resize(3, 0);
  for (size_t i = 0; i < 3; ++i) {
    for (int a = 0; a < 3; ++a) c.log_scales[3 * i + a] = std::log(0.005f);
    c.opacity_logits[i] = 0.f;
  }
  adam.reset_like(c);
  stats.reset(3);
  stats.grad_accum = {1.f, 3.f, 2.f};
  stats.denom = {1.f, 1.f, 1.f};
  dc.max_gaussians = 4;
  const r::DensifyReport capped = r::densify_and_prune(c, adam, stats, dc, rng);
  EXPECT_EQ(capped.cloned, 1u);
  EXPECT_EQ(c.size(), 4u);

  r::reset_opacity(c, adam, 0.01f);
  for (float l : c.opacity_logits) EXPECT_LE(cine::sigmoid(l), 0.0100001f);
}

TEST(ReconEvaluate, WritesJsonWithPerViewScores) {
  const auto views = synthetic_views(2, 32, Vec3f(1, 1, 1));
  const SplatScene truth = cine::test::random_scene(40, 3, 0.5f, 0.12f, 1);
  const r::Evaluation e = r::evaluate(truth, views, Vec3f(1, 1, 1));
  EXPECT_GT(e.mean_psnr, 60.0);  // the views were rendered from this scene
  EXPECT_NEAR(e.mean_ssim, 1.0, 1e-4);
  const auto dir = cine::test::scratch_dir("recon_eval");
  ASSERT_TRUE(r::write_evaluation_json(dir / "eval.json", e, "\"split\": \"test\"").ok());
  std::ifstream in(dir / "eval.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["views"].size(), 2u);
  EXPECT_EQ(j["split"], "test");
  EXPECT_DOUBLE_EQ(j["mean_psnr"].get<double>(), e.mean_psnr);
}

}  // namespace
