#pragma once
// The viewer's ImGui panels: one panel = one function over explicit state. Call between
// ImGui::NewFrame() and ImGui::Render().
#include <Eigen/Core>
#include <string>

#include "cine/orbit_camera.h"
#include "cine/scene.h"

namespace cine::ui {

// What the scene panel shows (read only).
struct SceneInfo {
  std::string path;
  size_t splats = 0;
  int sh_degree = 0;
  Aabb bounds;
  std::string renderer;  // GL_RENDERER of the window's context
};
SceneInfo describe_scene(const std::string& path, const SplatScene& scene, const std::string& renderer);

struct ViewSettings {
  Eigen::Vector3f background = Eigen::Vector3f::Zero();
};

// Scene: file, Gaussian count, SH degree, bounds, renderer, frames per second.
void scene_panel(const SceneInfo& info, float fps);
// View: background colour, camera distance / angles with a reset button. Returns true on change.
bool view_panel(ViewSettings& view, OrbitCamera& orbit, const OrbitCamera& home);

}  // namespace cine::ui
