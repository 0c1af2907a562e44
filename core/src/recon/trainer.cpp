#include "cine/recon/trainer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "cine/assert.h"
#include "cine/log.h"
#include "cine/parallel.h"
#include "cine/recon/checkpoint.h"

namespace cine::recon {

std::string describe_options(const TrainConfig& c) {
  std::string out;
  char line[96];
  auto put = [&](const char* name, double v) {
    std::snprintf(line, sizeof line, "%s=%.9g\n", name, v);
    out += line;
  };
  put("iterations", c.iterations);
  put("background.r", c.background.x()), put("background.g", c.background.y()), put("background.b", c.background.z());
  out += c.loss == PhotoLoss::l2 ? "loss=l2\n" : "loss=l1ssim\n";
  put("ssim_weight", c.ssim_weight), put("shape_lambda", c.shape_lambda);
  put("sh_degree", c.sh_degree), put("sh_interval", c.sh_interval);
  put("lr.position", c.lr.position), put("lr.sh_dc", c.lr.sh_dc), put("lr.sh_rest", c.lr.sh_rest);
  put("lr.opacity", c.lr.opacity), put("lr.scaling", c.lr.scaling), put("lr.rotation", c.lr.rotation);
  put("position_lr_final", c.position_lr_final);
  put("densify_from", c.densify_from), put("densify_until", c.densify_until), put("densify_interval", c.densify_interval);
  put("opacity_reset_interval", c.opacity_reset_interval), put("densify_grad_threshold", c.densify_grad_threshold);
  put("percent_dense", c.densify.percent_dense), put("min_opacity", c.densify.min_opacity);
  put("max_screen_size", c.densify.max_screen_size), put("max_world_scale", c.densify.max_world_scale);
  put("max_gaussians", double(c.densify.max_gaussians)), put("extent", c.extent);
  put("coarse_factor", c.coarse_factor), put("coarse_fraction", c.coarse_fraction), put("seed", double(c.seed));
  if (c.time_budget_seconds > 0) put("time_budget_seconds", c.time_budget_seconds);  // absent: older checkpoints match
  if (c.max_iterations > 0) put("max_iterations", c.max_iterations);
  if (c.random_background) put("random_background", 1);  // absent: older checkpoints match
  if (c.opacity_reset_value != 0.01f) put("opacity_reset_value", c.opacity_reset_value);  // absent: older checkpoints match
  if (c.exposure) put("exposure", 1), put("exposure_lr", c.exposure_lr), put("exposure_lr_final", c.exposure_lr_final);
  return out;
}

Schedule resolve_schedule(const TrainConfig& c) {
  const int it = std::max(1, c.iterations);
  Schedule s;
  s.sh_interval = c.sh_interval > 0 ? c.sh_interval : std::max(1, it / 30);
  s.densify_interval = std::max(1, c.densify_interval);
  s.densify_from = c.densify_from >= 0 ? c.densify_from : std::min(500, std::max(s.densify_interval, it / 20));
  s.densify_until = c.densify_until >= 0 ? c.densify_until : it / 2;
  s.opacity_reset_interval = c.opacity_reset_interval >= 0 ? c.opacity_reset_interval : std::max(1000, it / 10);
  return s;
}

float camera_extent(const std::vector<TrainView>& views) {
  if (views.empty()) return 1.f;
  Vec3f mean = Vec3f::Zero();
  for (const auto& v : views) mean += v.camera.center();
  mean /= float(views.size());
  float r = 0.f;
  for (const auto& v : views) r = std::max(r, (v.camera.center() - mean).norm());
  return 1.1f * std::max(r, 1e-6f);
}

Trainer make_trainer(SplatScene initial, const std::vector<TrainView>& views, const TrainConfig& config) {
  Trainer t;
  t.config = config;
  t.schedule = resolve_schedule(config);
  // Widen (or narrow) SH storage to the final degree.
  const int K0 = initial.sh_per_channel();
  SplatScene p = initial;
  p.resize(initial.size(), config.sh_degree);
  const int K = p.sh_per_channel();
  for (size_t i = 0; i < initial.size(); ++i)
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < K; ++k) p.sh[(i * 3 + c) * K + k] = k < K0 ? initial.sh[(i * 3 + c) * K0 + k] : 0.f;
  t.params = std::move(p);
  t.adam.reset_like(t.params);
  t.stats.reset(t.params.size());
  t.rng = Rng(config.seed);
  t.extent = config.extent > 0.f ? config.extent : camera_extent(views);
  if (config.exposure) t.exposure.reset(views.size());
  return t;
}

bool is_timed(const TrainConfig& c) { return c.time_budget_seconds > 0; }

double run_fraction(const Trainer& t) {
  if (is_timed(t.config)) {
    double f = t.elapsed_seconds / t.config.time_budget_seconds;
    // The clock counted in steps of budget / max_iterations: while the iterations keep ahead of it
    // the fraction is theirs alone, and the run the same bits at any speed.
    if (const double cap = t.config.max_iterations; cap > 0) f = std::max(std::floor(f * cap) / cap, t.iteration / cap);
    return std::clamp(f, 0.0, 1.0);
  }
  return std::clamp(double(t.iteration) / std::max(1, t.config.iterations), 0.0, 1.0);
}

bool run_finished(const Trainer& t) {
  if (!is_timed(t.config)) return t.iteration >= t.config.iterations;
  return t.elapsed_seconds >= t.config.time_budget_seconds || (t.config.max_iterations > 0 && t.iteration >= t.config.max_iterations);
}

double seconds_left(const Trainer& t, double its) {
  const double rate = std::max(its, 1e-9);
  if (!is_timed(t.config)) return std::max(0, t.config.iterations - t.iteration) / rate;
  double left = std::max(0.0, t.config.time_budget_seconds - t.elapsed_seconds);
  if (t.config.max_iterations > 0) left = std::min(left, std::max(0, t.config.max_iterations - t.iteration) / rate);
  return left;
}

int active_sh_degree(const Trainer& t) {
  if (is_timed(t.config) && t.config.sh_interval <= 0)
    return std::min(t.config.sh_degree, int(30.0 * run_fraction(t)));
  return std::min(t.config.sh_degree, t.iteration / t.schedule.sh_interval);
}

namespace {

// What the schedule does at one step (1-based), on iterations or on the clock.
struct StepPlan {
  bool coarse = false, collect_stats = false, densify = false, screen_prune = false, opacity_reset = false;
  double lr_fraction = 0;
};

StepPlan plan_step(const Trainer& t, int step) {
  const TrainConfig& c = t.config;
  const Schedule& s = t.schedule;
  StepPlan p;
  if (!is_timed(c)) {
    p.coarse = c.coarse_factor > 1 && step <= int(c.coarse_fraction * float(c.iterations));
    p.collect_stats = step < s.densify_until;
    p.densify = p.collect_stats && step > s.densify_from && step % s.densify_interval == 0;
    p.screen_prune = step > s.opacity_reset_interval;
    p.opacity_reset = p.collect_stats && step % s.opacity_reset_interval == 0;
    p.lr_fraction = double(step) / c.iterations;
    return p;
  }
  const double f = run_fraction(t);
  p.coarse = c.coarse_factor > 1 && f < c.coarse_fraction;
  p.collect_stats = c.densify_until >= 0 ? step < c.densify_until : f < 0.5;
  const bool started = c.densify_from >= 0 ? step > c.densify_from : (step > 500 || f >= 0.05);
  p.densify = p.collect_stats && started && step % s.densify_interval == 0;
  p.screen_prune = t.opacity_resets > 0;
  const int min_gap = c.opacity_reset_interval >= 0 ? std::max(1, c.opacity_reset_interval) : 1000;
  p.opacity_reset = p.collect_stats && step - t.last_reset_step >= min_gap && f - t.last_reset_fraction >= 0.1;
  p.lr_fraction = f;
  return p;
}

}  // namespace

StepInfo train_step(Trainer& t, const std::vector<TrainView>& views) {
  StepInfo info;
  const TrainConfig& c = t.config;
  // 1. The next view of a random permutation per epoch (Fisher-Yates on our RNG).
  if (t.order_pos >= t.order.size()) {
    t.order.resize(views.size());
    for (size_t i = 0; i < views.size(); ++i) t.order[i] = uint32_t(i);
    for (size_t i = views.size(); i > 1; --i) std::swap(t.order[i - 1], t.order[t.rng.below(i)]);
    t.order_pos = 0;
  }
  const uint32_t view_index = t.order[t.order_pos++];
  const int step = t.iteration + 1;  // 1-based as in 3DGS
  const StepPlan plan = plan_step(t, step);
  const bool coarse = plan.coarse;
  info.coarse = coarse;
  if (coarse && t.coarse_views.size() != views.size()) {
    t.coarse_views.resize(views.size());
    parallel_for(views.size(), 1, [&](size_t b, size_t e) {
      for (size_t i = b; i < e; ++i)
        t.coarse_views[i] = TrainView{views[i].name, views[i].camera.downscaled(c.coarse_factor),
                                      downscale(views[i].image, c.coarse_factor),
                                      views[i].weight.empty() ? Image() : downscale(views[i].weight, c.coarse_factor)};
    });
  }
  if (!coarse && !t.coarse_views.empty()) t.coarse_views = {};
  const TrainView& view = coarse ? t.coarse_views[view_index] : views[view_index];
  // 2. Forward, loss, backward.
  RasterSettings rs;
  rs.background = c.background;
  if (c.random_background)
    for (int ch = 0; ch < 3; ++ch) rs.background[ch] = float(t.rng.uniform());
  rs.sh_degree = info.sh_degree = active_sh_degree(t);
  render_forward(t.params, view.camera, rs, t.forward);
  const bool exposure = c.exposure;
  CINE_ASSERT(!exposure || t.exposure.views() == views.size());
  if (exposure) apply_exposure(t.exposure.of(view_index), t.forward.image, t.exposed);
  const Image& img = exposure ? t.exposed : t.forward.image;
  // Weighted pixels: the target is blended towards the render (so a pixel of weight 0 has no error,
  // also inside SSIM's windows) and the gradient scaled by the weight.
  const Image* target = &view.image;
  if (!view.weight.empty()) {
    t.weighted_target = view.image;
    for (size_t p = 0; p < view.weight.pixels.size(); ++p) {
      const float w = view.weight.pixels[p];
      for (int ch = 0; ch < 3; ++ch) {
        float& v = t.weighted_target.pixels[3 * p + size_t(ch)];
        v = w * v + (1.f - w) * img.pixels[3 * p + size_t(ch)];
      }
    }
    target = &t.weighted_target;
  }
  double loss = 0;
  if (c.loss == PhotoLoss::l2) {
    loss = l2_loss(img, *target, t.dl_dimage);
    info.psnr = loss > 0 ? -10.0 * std::log10(loss) : 99.0;
  } else {
    t.dl_dimage.assign(img.pixels.size(), 0.f);
    loss = (1.0 - c.ssim_weight) * l1_loss(img, *target, t.dl_dimage, 1.f - c.ssim_weight);
    loss += c.ssim_weight * dssim_loss(img, *target, t.dl_dimage, c.ssim_weight, t.ssim_ws);
    info.psnr = psnr(img, *target);
  }
  if (!view.weight.empty())
    for (size_t p = 0; p < view.weight.pixels.size(); ++p)
      for (int ch = 0; ch < 3; ++ch) t.dl_dimage[3 * p + size_t(ch)] *= view.weight.pixels[p];
  float exposure_grad[kExposureParams] = {};
  if (exposure) exposure_backward(t.exposure.of(view_index), t.forward.image, t.dl_dimage, exposure_grad);
  render_backward(t.params, view.camera, rs, t.forward, t.dl_dimage, t.grads, &t.mean2d_grad);
  if (c.shape_lambda > 0.f) loss += c.shape_lambda * shape_loss(t.params, t.grads.log_scales, c.shape_lambda);
  info.loss = loss;
  // 3. Densification statistics (before the parameters move, as 3DGS).
  if (plan.collect_stats) t.stats.add_view(t.mean2d_grad, t.forward.radius, view.camera.width, view.camera.height);
  // 4. Adam.
  LearningRates lr = c.lr;
  lr.position = exponential_lr(c.lr.position * t.extent, c.position_lr_final * t.extent, plan.lr_fraction);
  adam_step(t.params, t.grads, t.adam, lr);
  if (exposure)
    exposure_adam_step(t.exposure, view_index, exposure_grad, exponential_lr(c.exposure_lr, c.exposure_lr_final, plan.lr_fraction));
  // 5. Density control.
  if (plan.densify) {
    DensifyConfig dc = c.densify;
    dc.extent = t.extent;
    dc.grad_threshold = c.densify_grad_threshold > 0.f ? c.densify_grad_threshold
                        : c.loss == PhotoLoss::l2 ? 2e-5f : 2e-4f;
    if (!plan.screen_prune) dc.max_screen_size = 0.f;
    else if (dc.max_screen_size <= 0.f) dc.max_screen_size = 20.f;
    info.densify = densify_and_prune(t.params, t.adam, t.stats, dc, t.rng);
    info.densified = true;
  }
  if (plan.opacity_reset) {
    reset_opacity(t.params, t.adam, c.opacity_reset_value);
    info.opacity_reset = true;
    t.last_reset_step = step, t.last_reset_fraction = run_fraction(t), ++t.opacity_resets;
  }
  t.iteration = step;
  return info;
}

SplatScene exported_scene(const Trainer& t) {
  SplatScene s = t.params;
  for (size_t i = 0; i < s.size(); ++i) {
    float* q = &s.rotations[4 * i];
    const float n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (n > 0.f) for (int a = 0; a < 4; ++a) q[a] /= n;
    else q[0] = 1.f;
  }
  return s;
}

Status train(Trainer& t, const std::vector<TrainView>& views, const TrainLoopOptions& o) {
  if (views.empty()) return fail("reconstruct: no training views");
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  const double elapsed_before = t.elapsed_seconds;
  const bool timed = is_timed(t.config);
  auto seconds = [&] { return std::chrono::duration<double>(clock::now() - start).count(); };
  const int first = t.iteration;
  double loss_sum = 0, psnr_sum = 0;
  int window = 0;
  for (;;) {
    if (timed) t.elapsed_seconds = elapsed_before + seconds();
    if (run_finished(t)) break;
    if (o.stop && o.stop->load()) break;
    const StepInfo info = train_step(t, views);
    if (!std::isfinite(info.loss)) return fail("reconstruct: loss became ", info.loss, " at iteration ", t.iteration);
    loss_sum += info.loss, psnr_sum += info.psnr, ++window;
    if (o.after_step) o.after_step(t, info);
    if (timed) t.elapsed_seconds = elapsed_before + seconds();
    const bool last = run_finished(t);
    if (o.progress_every > 0 && (t.iteration % o.progress_every == 0 || last)) {
      const double secs = seconds();
      const double its = double(t.iteration - first) / std::max(secs, 1e-9);
      char line[256];
      if (timed) {
        const double left = seconds_left(t, its);
        std::snprintf(line, sizeof line, "iteration %d (%.0f%%)  loss %.5f  psnr %.2f dB  gaussians %zu  %.2f it/s  %.0f s left",
                      t.iteration, 100.0 * run_fraction(t),
                      loss_sum / window, psnr_sum / window, t.params.size(), its, left);
      } else {
        const double eta = seconds_left(t, its);
        std::snprintf(line, sizeof line, "iteration %d/%d  loss %.5f  psnr %.2f dB  gaussians %zu  %.2f it/s  %.0f s left",
                      t.iteration, t.config.iterations, loss_sum / window, psnr_sum / window, t.params.size(), its, eta);
      }
      log::info(line);
      loss_sum = psnr_sum = 0, window = 0;
    }
    if (o.checkpoint_every > 0 && !o.checkpoint_path.empty() && t.iteration % o.checkpoint_every == 0) {
      Status s = save_checkpoint(o.checkpoint_path, t);
      if (!s) return s;
    }
  }
  if (timed) t.elapsed_seconds = elapsed_before + seconds();
  return ok_status();
}

}  // namespace cine::recon
