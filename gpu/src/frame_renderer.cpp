#include "cine/gpu/frame_renderer.h"

#include <algorithm>
#include <cctype>

#include "cine/gpu/gl_context.h"
#include "cine/gpu/splat_renderer.h"
#include "cine/log.h"
#include "cine/render/raster_cpu.h"

namespace cine::gpu {
namespace {

class CpuRenderer final : public FrameRenderer {
 public:
  Status set_scene(const SplatScene& scene) override {
    scene_ = &scene;
    return ok_status();
  }
  Status update_pose(const SplatScene& posed) override { return set_scene(posed); }
  Result<FrameOutput> render(const Camera& camera, const Eigen::Vector3f& background) override {
    if (!scene_) return fail("cpu renderer: render before set_scene");
    RenderOptions opt;
    opt.background = background;
    RenderResult r = render_cpu(*scene_, camera, opt, workspace_);
    FrameOutput out;
    out.color = std::move(r.color);
    out.alpha = std::move(r.alpha);
    out.visible_splats = r.visible_splats;
    return out;
  }
  bool is_gpu() const override { return false; }
  std::string name() const override { return "cpu reference"; }

 private:
  const SplatScene* scene_ = nullptr;
  RenderWorkspace workspace_;  // stage 1-2 buffers kept between frames (same bits)
};

class GpuRenderer final : public FrameRenderer {
 public:
  // `owned` is null when the caller owns the context (the editor's window).
  GpuRenderer(std::unique_ptr<GlContext> owned, const GlInfo& info, std::unique_ptr<SplatRenderer> r)
      : owned_(std::move(owned)), gl_renderer_(info.renderer), renderer_(std::move(r)) {}
  Status set_scene(const SplatScene& scene) override { return renderer_->set_scene(scene); }
  Status update_pose(const SplatScene& posed) override {
    return renderer_->update_dynamic(posed.positions, posed.rotations);
  }
  Result<FrameOutput> render(const Camera& camera, const Eigen::Vector3f& background) override {
    RenderSettings s;
    s.background = background;
    Status st = renderer_->render(camera, s);
    if (!st) return st.error();
    const Image rgba = renderer_->read_image(4);
    FrameOutput out;
    out.color = Image(rgba.width, rgba.height, 3);
    out.alpha = Image(rgba.width, rgba.height, 1);
    const size_t n = size_t(rgba.width) * size_t(rgba.height);
    for (size_t i = 0; i < n; ++i) {
      for (size_t c = 0; c < 3; ++c) out.color.pixels[3 * i + c] = rgba.pixels[4 * i + c];
      out.alpha.pixels[i] = rgba.pixels[4 * i + 3];
    }
    return out;
  }
  bool is_gpu() const override { return true; }
  std::string name() const override { return "gpu, " + gl_renderer_; }

 private:
  std::unique_ptr<GlContext> owned_;
  std::string gl_renderer_;
  std::unique_ptr<SplatRenderer> renderer_;
};

// The GPU renderer in the current context, or the CPU reference with a notice if its shaders fail.
std::unique_ptr<FrameRenderer> gpu_or_cpu(std::unique_ptr<GlContext> owned, const GlInfo& info) {
  auto r = SplatRenderer::create();
  if (!r) {
    log::warning(r.message() + "; using the CPU reference renderer instead");
    return FrameRenderer::create_cpu();
  }
  return std::make_unique<GpuRenderer>(std::move(owned), info, std::move(*r));
}

void note_software_choice(const GlInfo& info) {
  log::info("renderer: the GL driver is a software rasterizer (" + info.renderer +
            "); the CPU reference renderer is faster here (--renderer gpu to use GL anyway)");
}

}  // namespace

const char* renderer_choice_name(RendererChoice choice) {
  switch (choice) {
    case RendererChoice::automatic: return "auto";
    case RendererChoice::gpu: return "gpu";
    case RendererChoice::cpu: return "cpu";
  }
  return "?";
}

Result<RendererChoice> parse_renderer_choice(const std::string& text, const std::string& what) {
  for (RendererChoice c : {RendererChoice::automatic, RendererChoice::gpu, RendererChoice::cpu})
    if (text == renderer_choice_name(c)) return c;
  return fail(what, ": expected \"auto\", \"gpu\" or \"cpu\", found \"", text, "\"");
}

bool is_software_rasterizer(const std::string& gl_renderer) {
  std::string lower = gl_renderer;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  for (const char* name : {"llvmpipe", "softpipe", "swrast"})
    if (lower.find(name) != std::string::npos) return true;
  return false;
}

bool use_gpu(RendererChoice choice, const std::string& gl_renderer) {
  switch (choice) {
    case RendererChoice::gpu: return true;
    case RendererChoice::cpu: return false;
    case RendererChoice::automatic: return !is_software_rasterizer(gl_renderer);
  }
  return false;
}

std::unique_ptr<FrameRenderer> FrameRenderer::create_cpu() { return std::make_unique<CpuRenderer>(); }

std::unique_ptr<FrameRenderer> FrameRenderer::create(RendererChoice choice) {
  if (choice == RendererChoice::cpu) return create_cpu();
  auto ctx = create_headless_gl_context();
  if (!ctx) {
    log::warning(ctx.message() + "; using the CPU reference renderer instead");
    return create_cpu();
  }
  const GlInfo info = (*ctx)->info();
  if (!use_gpu(choice, info.renderer)) {
    note_software_choice(info);
    return create_cpu();  // the context goes away with *ctx
  }
  return gpu_or_cpu(std::move(*ctx), info);
}

std::unique_ptr<FrameRenderer> FrameRenderer::create_in(GlContext& context, RendererChoice choice) {
  if (!use_gpu(choice, context.info().renderer)) {
    if (choice == RendererChoice::automatic) note_software_choice(context.info());
    return create_cpu();
  }
  context.make_current();
  return gpu_or_cpu(nullptr, context.info());
}

Camera preview_camera(const Camera& camera, int factor) { return camera.downscaled(std::max(1, factor)); }

}  // namespace cine::gpu
