#pragma once
// The OpenGL 4.5 splat renderer: compute projection (as the CPU reference: EWA covariance, clamps,
// SH colour), a stable GPU radix sort by depth, instanced quads composited front to back with the
// reference's alpha clamps, and the background term. Renders into its own offscreen framebuffer of
// any size; the result is read back as float or 8-bit, or shown by the editor (output_texture()).
// Needs a current GL 4.5 context (cine/gpu/gl_context.h) for its whole life.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "cine/camera.h"
#include "cine/image.h"
#include "cine/result.h"
#include "cine/scene.h"

namespace cine::gpu {

// Which pixels a splat's quad covers.
enum class Footprint {
  radius,  // centre +- ceil(3 sigma_max): the tight 3-sigma square (default)
  tiles,   // the 16x16 tiles that square touches: exactly the pixels the CPU reference evaluates
};

// How the quads are drawn (same pixels, same order, same result).
enum class QuadDraw {
  instanced,  // one 4-vertex strip per instance (glDrawArraysIndirect, instanceCount = visible)
  expanded,   // 6 vertices per splat in one non-instanced draw: llvmpipe runs instances serially
};

struct RenderSettings {
  Eigen::Vector3f background = Eigen::Vector3f::Zero();  // rgb in [0,1], added as T * background
  Footprint footprint = Footprint::radius;
  QuadDraw quads = QuadDraw::instanced;
  bool half_float = false;       // RGBA16F accumulation instead of RGBA32F (less memory, less exact)
  bool measure_timings = false;  // glFinish around each pass, so RenderStats has per-pass times
};

struct RenderStats {
  uint64_t frames = 0;        // render() calls
  uint64_t projections = 0;   // times the projection pass ran
  uint64_t sorts = 0;         // times the depth sort ran (only when the camera or the splats moved)
  uint32_t visible = 0;       // splats drawn in the last frame (read only when measuring timings)
  size_t static_upload_bytes = 0;   // bytes of the last upload of static attributes (set_scene)
  size_t dynamic_upload_bytes = 0;  // bytes of the last upload of positions + rotations
  double project_ms = 0, sort_ms = 0, raster_ms = 0;  // last frame, when measure_timings
};

class SplatRenderer {
 public:
  // Compiles the shaders; fails with the compiler log. Needs a current 4.5 context.
  static Result<std::unique_ptr<SplatRenderer>> create();
  ~SplatRenderer();
  SplatRenderer(const SplatRenderer&) = delete;
  SplatRenderer& operator=(const SplatRenderer&) = delete;

  // Uploads a whole scene (static: log-scales, opacity, SH; dynamic: positions, rotations). A scene
  // whose largest buffer is over GL_MAX_SHADER_STORAGE_BLOCK_SIZE (or the cap below), or that the
  // driver cannot allocate (GL_OUT_OF_MEMORY), is refused with a message before anything is
  // uploaded (the renderer keeps the scene it had; after GL_OUT_OF_MEMORY it holds none).
  Status set_scene(const SplatScene& scene);
  // Caps the size of one buffer below the driver's limit (tests force a small one; 0 = no cap).
  void set_max_buffer_bytes(size_t bytes);
  // Per-frame motion: new positions (n x 3) and rotations (n x 4, w x y z, unit) for the scene last
  // given to set_scene. Uploads only these two arrays.
  Status update_dynamic(std::span<const float> positions, std::span<const float> rotations);

  // Renders the scene seen by camera into the offscreen framebuffer (camera.width x camera.height).
  // Projection and sort run only if the camera or the splats changed since the last frame.
  Status render(const Camera& camera, const RenderSettings& settings = {});

  // The last frame: rgb (or rgba, alpha = 1 - T) floats, top row first.
  Image read_image(int channels = 3) const;
  // The last frame as 8-bit RGB or RGBA (clamped, rounded as cine::to_rgb8 does).
  std::vector<uint8_t> read_rgb8() const;
  std::vector<uint8_t> read_rgba8() const;

  // GL name of the RGBA32F texture holding the last frame (row 0 = top), for display.
  unsigned output_texture() const;
  int width() const;
  int height() const;
  size_t splat_count() const;
  const RenderStats& stats() const;

 private:
  SplatRenderer();
  struct Impl;
  std::unique_ptr<Impl> d_;
};

}  // namespace cine::gpu
