#pragma once
// The one renderer interface behind `render`, `orbit`, `animate`, the export engine and the editor's
// viewport: the GPU splat renderer (cine/gpu/splat_renderer.h) or the CPU reference
// (cine/render/raster_cpu.h), which agree to >= 40 dB (tests/gpu/splat_renderer_accuracy_test.cpp).
//
// Which one `automatic` picks (docs/rendering-cpu.md, "Which renderer"): the GPU, unless the GL
// driver is a software rasterizer (GL_RENDERER names llvmpipe, softpipe or swrast), where the CPU
// reference is ~4x faster (it bins and composites tiles on all cores; llvmpipe emulates the
// GPU pipeline), or unless no OpenGL 4.5 context can be made (then with a notice).
#include <memory>
#include <string>

#include "cine/camera.h"
#include "cine/image.h"
#include "cine/result.h"
#include "cine/scene.h"

namespace cine::gpu {

class GlContext;
struct GlInfo;

enum class RendererChoice { automatic, gpu, cpu };
const char* renderer_choice_name(RendererChoice choice);  // "auto", "gpu", "cpu"
// "auto" | "gpu" | "cpu"; the message names `what` (e.g. "--renderer").
Result<RendererChoice> parse_renderer_choice(const std::string& text, const std::string& what);

// True when GL_RENDERER names a software rasterizer (Mesa llvmpipe, softpipe, swrast; any case).
bool is_software_rasterizer(const std::string& gl_renderer);
// What `choice` resolves to for a context with this GL_RENDERER: true = the GPU renderer.
bool use_gpu(RendererChoice choice, const std::string& gl_renderer);

struct FrameOutput {
  Image color;  // (H x W x 3)
  Image alpha;  // (H x W x 1), 1 - T
  size_t visible_splats = 0;  // counted by the CPU reference only (0 from the GPU)
};

class FrameRenderer {
 public:
  // Headless: makes its own EGL context for the GPU renderer when the choice resolves to it.
  // `gpu` that fails falls back to the CPU reference with a notice, as `automatic` does.
  static std::unique_ptr<FrameRenderer> create(RendererChoice choice);
  // In a context the caller owns and keeps current on this thread (the editor's window).
  static std::unique_ptr<FrameRenderer> create_in(GlContext& context, RendererChoice choice);
  static std::unique_ptr<FrameRenderer> create_cpu();
  virtual ~FrameRenderer() = default;
  // The scene must outlive the renderer's use of it (the CPU reference reads it in place).
  virtual Status set_scene(const SplatScene& scene) = 0;
  // New positions and rotations of the scene given to set_scene (same size), as the simulation
  // poses it each frame; the GPU uploads only these, not the static attributes.
  virtual Status update_pose(const SplatScene& posed) = 0;
  virtual Result<FrameOutput> render(const Camera& camera, const Eigen::Vector3f& background) = 0;
  virtual bool is_gpu() const = 0;
  virtual std::string name() const = 0;  // "gpu, llvmpipe (...)" or "cpu reference"
};

// The camera of the fast preview the editor shows while the view or a slider moves: the same view
// at 1/factor of the size (factor 2: a quarter of the pixels, ~4x faster with either renderer).
Camera preview_camera(const Camera& camera, int factor = 2);

}  // namespace cine::gpu
