#include "cine/ui/arrow_paint.h"

#include <imgui.h>

#include <algorithm>

namespace cine::ui {

Action add_painted_arrow(const Eigen::Vector3f& tail, const Eigen::Vector3f& head, double extent) {
  return edit("Paint arrow", [tail, head, extent](Project& p) {
    auto& fields = p.model.fields;
    auto it = std::find_if(fields.begin(), fields.end(), [](const FieldSpec& f) { return f.type == FieldType::painted; });
    if (it == fields.end()) {
      FieldSpec f;
      f.type = FieldType::painted;
      f.fit = PaintedFit::rbf;       // fits in microseconds: the live preview stays live
      f.strength = 0.02;             // force per world unit of arrow (the demo wind is ~0.003)
      f.rbf_radius = 0.12 * extent;
      fields.push_back(f);
      it = fields.end() - 1;
    }
    it->arrows.push_back({tail.cast<double>(), (head - tail).cast<double>()});
    // The region: the arrows' bounding sphere, grown so that a single arrow reaches its neighbourhood.
    Vec3d lo = it->arrows[0].position, hi = lo;
    for (const Arrow& a : it->arrows) lo = lo.cwiseMin(a.position), hi = hi.cwiseMax(a.position);
    it->region.global = false;
    it->region.center = 0.5 * (lo + hi);
    it->region.radius = std::max(0.5 * (hi - lo).norm(), 0.1 * extent);
    it->region.falloff = 0.1 * extent;
  });
}

namespace {
ImVec2 im(const Eigen::Vector2f& v) { return ImVec2(v.x(), v.y()); }
void arrow(ImDrawList* d, const Eigen::Vector2f& a, const Eigen::Vector2f& b, ImU32 col) {
  d->AddLine(im(a), im(b), col, 3.f);
  const Eigen::Vector2f dir = (b - a).norm() > 1e-3f ? Eigen::Vector2f((b - a).normalized()) : Eigen::Vector2f(1, 0);
  const Eigen::Vector2f n(-dir.y(), dir.x());
  d->AddTriangleFilled(im(b), im(b - 12 * dir + 6 * n), im(b - 12 * dir - 6 * n), col);
  d->AddCircleFilled(im(a), 3.5f, col);
}
}  // namespace

bool paint_arrows(const EditorState& s, bool tool_on, ArrowStroke& stroke, const ViewProjection& view,
                  const DepthAt& depth_at, bool mouse_in_view, ImDrawList* draw, std::vector<Action>& out) {
  if (!s.has_document()) return false;
  const ImU32 col = IM_COL32(60, 230, 90, 255);
  for (const FieldSpec& f : s.doc.project.model.fields) {
    if (f.type != FieldType::painted) continue;
    for (const Arrow& a : f.arrows) {
      auto t = view.to_window(a.position.cast<float>()), h = view.to_window((a.position + a.force).cast<float>());
      if (t && h) arrow(draw, *t, *h, col);
    }
  }
  const ImGuiIO& io = ImGui::GetIO();
  const Eigen::Vector2f mouse(io.MousePos.x, io.MousePos.y);
  if (stroke.refused) {
    stroke.refused = io.MouseDown[0];
    return true;
  }
  if (stroke.active) {
    const Eigen::Vector3f head = view.to_world(mouse, stroke.depth);
    if (auto t = view.to_window(stroke.tail)) arrow(draw, *t, mouse, IM_COL32(160, 255, 170, 255));
    if (!io.MouseDown[0]) {
      stroke.active = false;
      if ((head - stroke.tail).norm() > 1e-6f) {
        const double extent = std::max(1e-6, double(s.scene->bounds().size().norm()));
        out.push_back(add_painted_arrow(stroke.tail, head, extent));
      }
    }
    return true;
  }
  if (!tool_on || !mouse_in_view || io.WantCaptureMouse || !ImGui::IsMouseClicked(0)) return false;
  const std::optional<float> z = depth_at(mouse);
  if (!z) {
    out.push_back(show_message("Arrow off the scene: start the stroke on the splats", true));
    stroke.refused = true;
    return true;
  }
  stroke.active = true;
  stroke.depth = *z;
  stroke.tail = view.to_world(mouse, *z);
  return true;
}

}  // namespace cine::ui
