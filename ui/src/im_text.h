#pragma once
// The panels' two text styles, both wrapped at the panel's edge so that nothing is cut off in a
// narrow side panel: errors in red, hints (what a setting gives, what to do next) greyed.
#include <cstdarg>
#include <imgui.h>
#include <string>

namespace cine::ui {

inline void error_text(const std::string& text) {
  ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.f, 0.45f, 0.45f, 1.f));
  ImGui::TextWrapped("%s", text.c_str());
  ImGui::PopStyleColor();
}

inline void hint_text(const char* fmt, ...) IM_FMTARGS(1);
inline void hint_text(const char* fmt, ...) {
  ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyle().Colors[ImGuiCol_TextDisabled]);
  va_list args;
  va_start(args, fmt);
  ImGui::TextWrappedV(fmt, args);
  va_end(args);
  ImGui::PopStyleColor();
}

}  // namespace cine::ui
