// The lab's scenes (assets/lab/scenes.json): each a project and the subsample the lab simulates.
#include <fstream>

#include "cine/io/splat_io.h"
#include "cine/physics/cluster_order.h"
#include "lab.h"

namespace cine::lab {

Result<std::vector<LabScene>> load_lab_scenes(const LabOptions& options, std::vector<std::string>& skipped) {
  const std::filesystem::path list_path = options.assets / "lab" / "scenes.json";
  std::ifstream f(list_path);
  if (!f) return cine::fail(list_path.string() + ": cannot open the lab's scene list");
  nlohmann::json list;
  try {
    list = nlohmann::json::parse(f);
  } catch (const std::exception& e) {
    return cine::fail(list_path.string() + ": not JSON: " + e.what());
  }
  if (!list.contains("scenes") || !list["scenes"].is_array())
    return cine::fail(list_path.string() + ": expected an array \"scenes\"");
  // Small enough that the per-Gaussian reference (every Gaussian a body, 10 sub-steps) stays affordable.
  const size_t target = options.quick ? 1000 : 4500;
  std::vector<LabScene> scenes;
  for (size_t i = 0; i < list["scenes"].size(); ++i) {
    const nlohmann::json& s = list["scenes"][i];
    const std::string where = list_path.string() + ": scenes/" + std::to_string(i);
    if (!s.contains("name") || !s["name"].is_string() || !s.contains("project") || !s["project"].is_string() ||
        !s.contains("field_setup") || !s["field_setup"].is_string())
      return cine::fail(where + ": expected strings \"name\", \"project\" and \"field_setup\"");
    LabScene scene;
    scene.name = s["name"].get<std::string>();
    scene.field_setup = s["field_setup"].get<std::string>();
    scene.project_path = (list_path.parent_path() / s["project"].get<std::string>()).lexically_normal();
    auto project = read_project(scene.project_path);
    if (!project) return cine::fail(where + ": " + project.message());
    scene.project = std::move(*project);
    const auto scene_path = project_relative(scene.project_path, scene.project.scene);
    if (!std::filesystem::exists(scene_path)) {
      skipped.push_back(scene.name + ": " + scene_path.string() + " is absent (shared data not here)");
      continue;
    }
    auto full = read_splat_file(scene_path);
    if (!full) return cine::fail(where + ": " + full.message());
    scene.full_count = full->size();
    scene.stride = std::max<size_t>(1, scene.full_count / target);
    std::vector<uint32_t> keep;
    for (size_t g = 0; g < full->size(); g += scene.stride) keep.push_back(uint32_t(g));
    scene.scene = gathered(*full, keep);
    scene.full = std::move(*full);
    scenes.push_back(std::move(scene));
  }
  return scenes;
}

}  // namespace cine::lab
