#pragma once
// The renderer behind `render`, `orbit` and `animate`: the GPU splat renderer on a headless EGL context by
// default, the CPU reference with --cpu, and the CPU reference with a notice when no OpenGL 4.5
// context can be made (no libEGL, no display device, an old driver).
#include <memory>
#include <string>

#include "cine/camera.h"
#include "cine/image.h"
#include "cine/result.h"
#include "cine/scene.h"

namespace cine::cli {

struct FrameOutput {
  Image color;  // (H x W x 3)
  Image alpha;  // (H x W x 1), 1 - T
  size_t visible_splats = 0;  // counted by the CPU reference only (0 from the GPU)
};

class FrameRenderer {
 public:
  // force_cpu: the reference renderer. Otherwise tries the GPU and falls back with a notice.
  static std::unique_ptr<FrameRenderer> create(bool force_cpu);
  virtual ~FrameRenderer() = default;
  // The scene must outlive the renderer's use of it (the CPU reference reads it in place).
  virtual Status set_scene(const SplatScene& scene) = 0;
  // New positions and rotations of the scene given to set_scene (same size), as the simulation
  // poses it each frame; the GPU uploads only these, not the static attributes.
  virtual Status update_pose(const SplatScene& posed) = 0;
  virtual Result<FrameOutput> render(const Camera& camera, const Eigen::Vector3f& background) = 0;
  virtual std::string name() const = 0;  // "gpu (llvmpipe ...)" or "cpu reference"
};

}  // namespace cine::cli
