#pragma once
// Eigen's 2-vectors as Dear ImGui's, for the overlays that draw on ImGui's draw lists.
#include <Eigen/Core>
#include <imgui.h>

namespace cine::ui {

inline ImVec2 im(const Eigen::Vector2f& v) { return ImVec2(v.x(), v.y()); }

}  // namespace cine::ui
