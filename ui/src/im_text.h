#pragma once
// The panels' text styles, all wrapped at the panel's edge so that nothing is cut off in a narrow
// side panel: errors in red, a finished job's message in green, hints (what a setting gives, what
// to do next) greyed.
#include <cstdarg>
#include <imgui.h>
#include <string>

namespace cine::ui {

inline void coloured_text(const std::string& text, const ImVec4& colour) {
  ImGui::PushStyleColor(ImGuiCol_Text, colour);
  ImGui::TextWrapped("%s", text.c_str());
  ImGui::PopStyleColor();
}
inline void error_text(const std::string& text) { coloured_text(text, ImVec4(1.f, 0.45f, 0.45f, 1.f)); }
inline void done_text(const std::string& text) { coloured_text(text, ImVec4(0.6f, 0.9f, 0.6f, 1.f)); }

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
