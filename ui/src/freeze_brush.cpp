#include "cine/ui/freeze_brush.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "im_vec.h"

namespace cine::ui {

float brush_radius_step(float radius, int steps) {
  return std::clamp(radius * std::pow(1.25f, float(steps)), kBrushRadiusMin, kBrushRadiusMax);
}

Action freeze_gaussians(std::vector<uint32_t> indices, bool erase) {
  const std::string label = erase ? "Erase frozen" : "Freeze brush";
  return {label, [label, indices = std::move(indices), erase](EditorState& s) {
            if (!s.has_document()) return;
            if (indices.empty()) {
              s.message = {"Nothing under the brush: the stroke changed nothing (paint over the splats)", true};
              return;
            }
            const int n = int(s.scene->size());
            const AnchorMask& mask = s.doc.project.model.anchor_mask;
            const size_t changed = changed_by(mask, n, indices, erase);
            if (changed == 0) {
              s.message = {erase ? "The stroke erased nothing: none of its Gaussians was frozen"
                                 : "The stroke froze nothing new: its Gaussians were frozen already",
                           false};
              return;
            }
            AnchorMask next = with_indices(mask, n, indices, erase);
            const size_t total = next.count();
            edit(label, [next = std::move(next)](Project& p) { p.model.anchor_mask = next; }).apply(s);
            char text[160];
            std::snprintf(text, sizeof text, "%s %zu Gaussians (%zu frozen by the brush)", erase ? "Erased" : "Froze",
                          changed, total);
            s.message = {text, false};
          }};
}

Action clear_frozen() {
  return {"Clear frozen", [](EditorState& s) {
            if (!s.has_document() || s.doc.project.model.anchor_mask.empty()) return;
            edit("Clear frozen", [](Project& p) { p.model.anchor_mask = {}; }).apply(s);
          }};
}

namespace {

// Render pixel-index coordinates of a window point (pixel (x, y) is sampled at (x, y)).
Eigen::Vector2f render_point(const ViewProjection& view, const Eigen::Vector2f& w) {
  return (w - view.origin) / view.scale - Eigen::Vector2f(0.5f, 0.5f);
}

// Dabs from the last one to `to`, at most half a radius apart, so a fast drag leaves no gaps.
void dab_to(BrushStroke& stroke, const Eigen::Vector2f& to, float radius) {
  const float gap = (to - stroke.last).norm();
  const int steps = std::max(1, int(std::ceil(gap / std::max(0.5f, 0.5f * radius))));
  for (int i = 1; i <= steps; ++i) {
    const Eigen::Vector2f p = stroke.last + (to - stroke.last) * (float(i) / float(steps));
    brush_dab(stroke.canvas, p.x(), p.y(), radius, stroke.chosen);
  }
  stroke.last = to;
}

// The frozen Gaussians as dots where they are not behind the surface shown; at most `limit` dots
// (a stride through the mask beyond that).
void draw_frozen(const EditorState& s, const ViewProjection& view, const DepthAt& depth_at, ImDrawList* draw) {
  const AnchorMask& mask = s.doc.project.model.anchor_mask;
  if (mask.empty() || size_t(mask.gaussians) != s.scene->size()) return;
  constexpr size_t limit = 60000;
  const size_t stride = std::max<size_t>(1, mask.count() / limit);
  const float slack = 0.004f * std::max(1e-6f, s.scene->bounds().size().norm());
  const ImU32 col = IM_COL32(40, 190, 255, 200);
  size_t k = 0;
  for (const IndexRange& r : mask.ranges)
    for (uint32_t i = r.begin; i < r.end; ++i, ++k) {
      if (k % stride) continue;
      const Eigen::Vector3f p = s.scene->position(i);
      const auto w = view.to_window(p);
      if (!w) continue;
      const auto surface = depth_at(*w);
      if (!surface || view.depth(p) > *surface * 1.004f + slack) continue;  // off the frame, or hidden
      draw->AddRectFilled(ImVec2(w->x() - 1, w->y() - 1), ImVec2(w->x() + 1, w->y() + 1), col);
    }
}

void draw_stroke(const BrushStroke& stroke, const ViewProjection& view, ImDrawList* draw) {
  const ImU32 col = stroke.erase ? IM_COL32(255, 80, 80, 220) : IM_COL32(255, 170, 40, 220);
  for (size_t i = 0; i < stroke.chosen.size(); ++i) {
    if (!stroke.chosen[i]) continue;
    const ProjectedSplat& sp = stroke.canvas.splats[i];
    const Eigen::Vector2f w = view.origin + view.scale * Eigen::Vector2f(sp.mean2d[0] + 0.5f, sp.mean2d[1] + 0.5f);
    draw->AddRectFilled(ImVec2(w.x() - 1, w.y() - 1), ImVec2(w.x() + 1, w.y() + 1), col);
  }
}

void draw_brush(const Eigen::Vector2f& at, float radius, bool erase, ImDrawList* draw) {
  draw->AddCircle(im(at), radius + 1, IM_COL32(0, 0, 0, 160), 48, 3.f);
  draw->AddCircle(im(at), radius, erase ? IM_COL32(255, 90, 90, 255) : IM_COL32(255, 255, 255, 255), 48, 1.5f);
  if (erase) draw->AddLine(im(at - Eigen::Vector2f(5, 0)), im(at + Eigen::Vector2f(5, 0)), IM_COL32(255, 90, 90, 255), 2.f);
  else draw->AddCircleFilled(im(at), 2.f, IM_COL32(255, 255, 255, 255));
}

}  // namespace

bool freeze_brush(const EditorState& s, const BrushTool& tool, BrushStroke& stroke, const ShownSceneFn& shown,
                  const ViewProjection& view, const DepthAt& depth_at, bool mouse_in_view, ImDrawList* draw,
                  std::vector<Action>& out) {
  if (!s.has_document()) {
    stroke.active = false;
    return false;
  }
  if (tool.on || stroke.active) draw_frozen(s, view, depth_at, draw);
  const ImGuiIO& io = ImGui::GetIO();
  const Eigen::Vector2f mouse(io.MousePos.x, io.MousePos.y);
  const float radius = view.scale > 0 ? tool.radius / view.scale : tool.radius;  // render pixels
  if (stroke.active) {
    if (io.MouseDown[0]) dab_to(stroke, render_point(view, mouse), radius);
    draw_stroke(stroke, view, draw);
    draw_brush(mouse, tool.radius, stroke.erase, draw);
    if (!io.MouseDown[0]) {
      stroke.active = false;
      std::vector<uint32_t> indices;
      for (size_t i = 0; i < stroke.chosen.size(); ++i)
        if (stroke.chosen[i]) indices.push_back(stroke.file_index.empty() ? uint32_t(i) : stroke.file_index[i]);
      std::sort(indices.begin(), indices.end());
      out.push_back(freeze_gaussians(std::move(indices), stroke.erase));
      stroke.chosen.clear(), stroke.canvas = {};
    }
    return true;
  }
  if (!tool.on || !mouse_in_view || io.WantCaptureMouse) return false;
  draw_brush(mouse, tool.radius, tool.erase != io.KeyAlt, draw);
  if (!ImGui::IsMouseClicked(0) || io.KeyShift) return false;
  const ShownScene target = shown ? shown() : ShownScene{s.scene.get(), nullptr};
  if (!target.scene) return false;
  stroke.active = true;
  stroke.erase = tool.erase != io.KeyAlt;
  stroke.canvas = brush_canvas(*target.scene, view.camera);
  stroke.file_index = target.file_index ? *target.file_index : std::vector<uint32_t>{};
  stroke.chosen.assign(target.scene->size(), 0);
  stroke.last = render_point(view, mouse);
  brush_dab(stroke.canvas, stroke.last.x(), stroke.last.y(), radius, stroke.chosen);
  return true;
}

}  // namespace cine::ui
