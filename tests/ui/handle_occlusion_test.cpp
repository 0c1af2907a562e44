// Handles behind the surface the frame shows are drawn dimmed, as painted arrows are: the draw
// list viewport_handles fills (a real ImGui context, no window) holds only faint colours when a
// depth map puts a surface in front of every handle, and full ones when the surface is behind.
#include <imgui.h>

#include <gtest/gtest.h>

#include <algorithm>

#include "cine/ui/field_handles.h"
#include "two_gaussian_state.h"

namespace {

using namespace cine::ui;

// The largest alpha among the vertices viewport_handles draws with the given depth map.
int max_alpha(const DepthAt& depth_at) {
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(300, 200);
  io.DeltaTime = 1.f / 60.f;
  unsigned char* pixels = nullptr;
  int w = 0, h = 0;
  io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);
  ImGui::NewFrame();

  EditorState s = cine::test::two_gaussian_state();
  cine::FieldSpec spiral;  // centre, axis, region sphere: dots, an arrow, circles
  spiral.type = cine::FieldType::spiral;
  spiral.region.global = false;
  spiral.region.radius = 0.5;
  s.doc.project.model.fields = {spiral};
  cine::AnchorRegion box;  // an anchor box: edges and dots
  box.min = {-0.3, -0.3, -0.3}, box.max = {0.3, 0.3, 0.3};
  s.doc.project.model.anchors = {box};

  ViewProjection view;
  view.camera = cine::Camera::look_at({0, -5, 0}, {0, 0, 0}, {0, 0, 1}, 40.f, 300, 200);
  HandleDrag drag;
  uint64_t gesture = 1;
  std::vector<Action> out;
  ImDrawList* draw = ImGui::GetBackgroundDrawList();
  viewport_handles(s, {}, drag, gesture, view, depth_at, draw, out);
  int alpha = 0;
  for (const ImDrawVert& v : draw->VtxBuffer) alpha = std::max(alpha, int((v.col >> IM_COL32_A_SHIFT) & 0xFF));
  EXPECT_GT(draw->VtxBuffer.Size, 100);
  ImGui::EndFrame();
  ImGui::DestroyContext();
  return alpha;
}

TEST(HandleOcclusion, HandlesBehindTheSurfaceAreDimmed) {
  // No depth map, or a surface behind everything (depth 20; the handles are at ~5): full colour.
  EXPECT_EQ(max_alpha({}), 255);
  EXPECT_EQ(max_alpha([](const Eigen::Vector2f&) { return std::optional<float>(20.f); }), 255);
  // A surface in front of everything (depth 2): only the dimmed alpha (0.3 of at most 255).
  EXPECT_LE(max_alpha([](const Eigen::Vector2f&) { return std::optional<float>(2.f); }), 77);
  // Off the scene (no depth there): nothing hides them.
  EXPECT_EQ(max_alpha([](const Eigen::Vector2f&) { return std::optional<float>(); }), 255);
}

}  // namespace
