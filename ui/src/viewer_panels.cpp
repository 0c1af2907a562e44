#include "cine/ui/viewer_panels.h"

#include <imgui.h>

namespace cine::ui {

SceneInfo describe_scene(const std::string& path, const SplatScene& scene, const std::string& renderer) {
  SceneInfo info;
  info.path = path;
  info.splats = scene.size();
  info.sh_degree = scene.sh_degree;
  info.bounds = scene.bounds();
  info.renderer = renderer;
  return info;
}

void scene_panel(const SceneInfo& info, float fps) {
  ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(330, 0), ImGuiCond_FirstUseEver);
  ImGui::Begin("Scene");
  ImGui::TextWrapped("%s", info.path.empty() ? "(no scene: cinesplat SCENE.ply)" : info.path.c_str());
  ImGui::Text("Gaussians: %zu", info.splats);
  ImGui::Text("SH degree: %d", info.sh_degree);
  const Aabb& b = info.bounds;
  ImGui::Text("Bounds: [%.2f %.2f %.2f]", b.min.x(), b.min.y(), b.min.z());
  ImGui::Text("     .. [%.2f %.2f %.2f]", b.max.x(), b.max.y(), b.max.z());
  ImGui::TextWrapped("Renderer: %s", info.renderer.c_str());
  ImGui::Text("%.1f fps (%.1f ms)", fps, fps > 0 ? 1000.f / fps : 0.f);
  ImGui::End();
}

bool view_panel(ViewSettings& view, OrbitCamera& orbit, const OrbitCamera& home) {
  ImGui::SetNextWindowPos(ImVec2(10, 200), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(330, 0), ImGuiCond_FirstUseEver);
  ImGui::Begin("View");
  bool changed = ImGui::ColorEdit3("Background", view.background.data());
  changed |= ImGui::SliderFloat("Azimuth", &orbit.azimuth_deg, -360.f, 360.f, "%.1f deg");
  changed |= ImGui::SliderFloat("Elevation", &orbit.elevation_deg, -89.f, 89.f, "%.1f deg");
  changed |= ImGui::DragFloat("Distance", &orbit.distance, 0.01f * home.distance, 1e-3f, 1e5f, "%.3f");
  changed |= ImGui::SliderFloat("Field of view", &orbit.fov_y_deg, 10.f, 120.f, "%.0f deg");
  if (ImGui::Button("Reset camera")) {
    orbit = home;
    changed = true;
  }
  ImGui::TextDisabled("Drag: rotate   Wheel: zoom");
  ImGui::End();
  return changed;
}

}  // namespace cine::ui
