#include "render_backend.h"

#include "cine/gpu/gl_context.h"
#include "cine/gpu/splat_renderer.h"
#include "cine/log.h"
#include "cine/render/raster_cpu.h"

namespace cine::cli {
namespace {

class CpuRenderer final : public FrameRenderer {
 public:
  Status set_scene(const SplatScene& scene) override {
    scene_ = &scene;
    return ok_status();
  }
  Status update_pose(const SplatScene& posed) override { return set_scene(posed); }
  Result<FrameOutput> render(const Camera& camera, const Eigen::Vector3f& background) override {
    RenderOptions opt;
    opt.background = background;
    RenderResult r = render_cpu(*scene_, camera, opt);
    FrameOutput out;
    out.color = std::move(r.color);
    out.alpha = std::move(r.alpha);
    out.visible_splats = r.visible_splats;
    return out;
  }
  std::string name() const override { return "cpu reference"; }

 private:
  const SplatScene* scene_ = nullptr;
};

class GpuRenderer final : public FrameRenderer {
 public:
  GpuRenderer(std::unique_ptr<gpu::GlContext> ctx, std::unique_ptr<gpu::SplatRenderer> r)
      : ctx_(std::move(ctx)), renderer_(std::move(r)) {}
  Status set_scene(const SplatScene& scene) override { return renderer_->set_scene(scene); }
  Status update_pose(const SplatScene& posed) override {
    return renderer_->update_dynamic(posed.positions, posed.rotations);
  }
  Result<FrameOutput> render(const Camera& camera, const Eigen::Vector3f& background) override {
    gpu::RenderSettings s;
    s.background = background;
    Status st = renderer_->render(camera, s);
    if (!st) return st.error();
    const Image rgba = renderer_->read_image(4);
    FrameOutput out;
    out.color = Image(rgba.width, rgba.height, 3);
    out.alpha = Image(rgba.width, rgba.height, 1);
    const size_t n = size_t(rgba.width) * size_t(rgba.height);
    for (size_t i = 0; i < n; ++i) {
      for (int c = 0; c < 3; ++c) out.color.pixels[3 * i + size_t(c)] = rgba.pixels[4 * i + size_t(c)];
      out.alpha.pixels[i] = rgba.pixels[4 * i + 3];
    }
    return out;
  }
  std::string name() const override { return "gpu, " + ctx_->info().renderer; }

 private:
  std::unique_ptr<gpu::GlContext> ctx_;
  std::unique_ptr<gpu::SplatRenderer> renderer_;
};

}  // namespace

std::unique_ptr<FrameRenderer> FrameRenderer::create(bool force_cpu) {
  if (force_cpu) return std::make_unique<CpuRenderer>();
  auto ctx = gpu::create_headless_gl_context();
  if (!ctx) {
    log::warning(ctx.message() + "; using the CPU reference renderer instead");
    return std::make_unique<CpuRenderer>();
  }
  auto r = gpu::SplatRenderer::create();
  if (!r) {
    log::warning(r.message() + "; using the CPU reference renderer instead");
    return std::make_unique<CpuRenderer>();
  }
  return std::make_unique<GpuRenderer>(std::move(*ctx), std::move(*r));
}

}  // namespace cine::cli
