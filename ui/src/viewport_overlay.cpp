#include "cine/ui/viewport_overlay.h"

#include <imgui.h>

#include <algorithm>

namespace cine::ui {

namespace {
ImU32 rgb(const Eigen::Vector3f& c, int alpha = 255) {
  auto b = [](float v) { return int(std::clamp(v, 0.f, 1.f) * 255.f + 0.5f); };
  return IM_COL32(b(c.x()), b(c.y()), b(c.z()), alpha);
}
}  // namespace

FlyInput fly_input(const ImGuiIO& io, float scene_extent) {
  FlyInput in;
  if (!io.MouseDown[ImGuiMouseButton_Right]) return in;
  // The GLFW backend indexes KeysDown by GLFW key codes, which are ASCII for letters.
  auto down = [&io](char k) { return io.KeysDown[int(k)] ? 1.f : 0.f; };
  in.look_dx = io.MouseDelta.x, in.look_dy = io.MouseDelta.y;
  in.forward = down('W') - down('S');
  in.right = down('D') - down('A');
  in.up = down('E') - down('Q');
  in.fast = io.KeyShift;
  in.dt = io.DeltaTime;
  in.scene_extent = scene_extent;
  return in;
}

void draw_legend(ImDrawList* d, float x, float y, ViewMode mode, const std::vector<LegendLine>& lines, const char* note) {
  const float line_h = ImGui::GetTextLineHeight() + 4.f, pad = 6.f, swatch = 14.f, ramp_w = 70.f;
  auto key_width = [&](const LegendLine& l) { return l.ramp ? ramp_w : l.hi != l.lo ? 2 * swatch + 4.f : swatch; };
  std::vector<std::string> texts{std::string("View: ") + view_mode_name(mode)};
  float w = ImGui::CalcTextSize(texts[0].c_str()).x;
  for (const LegendLine& l : lines) w = std::max(w, key_width(l) + 8.f + ImGui::CalcTextSize(l.text.c_str()).x);
  if (note && *note) w = std::max(w, ImGui::CalcTextSize(note).x);
  const int rows = 1 + int(lines.size()) + (note && *note ? 1 : 0);
  const ImVec2 a(x + 8.f, y + 8.f), b(a.x + w + 2 * pad, a.y + rows * line_h + 2 * pad - 4.f);
  d->AddRectFilled(a, b, IM_COL32(20, 20, 24, 200), 4.f);
  float ty = a.y + pad;
  d->AddText(ImVec2(a.x + pad, ty), IM_COL32(255, 255, 255, 255), texts[0].c_str());
  for (const LegendLine& l : lines) {
    ty += line_h;
    const ImVec2 s0(a.x + pad, ty + 1.f);
    if (l.ramp) {
      constexpr int kSteps = 14;
      for (int i = 0; i < kSteps; ++i) {
        const Eigen::Vector3f c = heat_colour(float(i) / (kSteps - 1));
        d->AddRectFilled(ImVec2(s0.x + ramp_w * i / kSteps, s0.y), ImVec2(s0.x + ramp_w * (i + 1) / kSteps, s0.y + swatch), rgb(c));
      }
    } else {
      d->AddRectFilled(s0, ImVec2(s0.x + swatch, s0.y + swatch), rgb(l.lo));
      if (l.hi != l.lo) d->AddRectFilled(ImVec2(s0.x + swatch + 4, s0.y), ImVec2(s0.x + 2 * swatch + 4, s0.y + swatch), rgb(l.hi));
    }
    d->AddText(ImVec2(a.x + pad + key_width(l) + 8.f, ty), IM_COL32(235, 235, 235, 255), l.text.c_str());
  }
  if (note && *note) d->AddText(ImVec2(a.x + pad, ty + line_h), IM_COL32(255, 210, 120, 255), note);
}

void draw_glyphs(ImDrawList* d, const ViewProjection& view, const DepthAt& depth_at,
                 const std::vector<FieldGlyph>& glyphs, float head_length) {
  float top = 0;
  for (const FieldGlyph& g : glyphs) top = std::max(top, g.magnitude);
  for (const FieldGlyph& g : glyphs)
    draw_arrow_3d(d, view, depth_at, g.start, g.end, head_length, rgb(heat_colour(top > 0 ? 0.25f + 0.75f * g.magnitude / top : 1.f)),
                  2.f);
}

}  // namespace cine::ui
