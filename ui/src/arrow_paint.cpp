#include "cine/ui/arrow_paint.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "cine/physics/force_scale.h"
#include "im_vec.h"

namespace cine::ui {

namespace {

// The region of a painted field: its arrows' bounding sphere, grown so that a single arrow reaches
// its neighbourhood.
void fit_region(FieldSpec& f, double extent) {
  if (f.arrows.empty()) return;
  Vec3d lo = f.arrows[0].position, hi = lo;
  for (const Arrow& a : f.arrows) lo = lo.cwiseMin(a.position), hi = hi.cwiseMax(a.position);
  f.region.global = false;
  f.region.center = 0.5 * (lo + hi);
  f.region.radius = std::max(0.5 * (hi - lo).norm(), 0.1 * extent);
  f.region.falloff = 0.1 * extent;
}

bool valid(const Project& p, int field, int arrow) {
  return field >= 0 && field < int(p.model.fields.size()) && p.model.fields[size_t(field)].type == FieldType::painted &&
         arrow >= 0 && arrow < int(p.model.fields[size_t(field)].arrows.size());
}

float segment_distance(const Eigen::Vector2f& p, const Eigen::Vector2f& a, const Eigen::Vector2f& b) {
  const Eigen::Vector2f ab = b - a;
  const float t = ab.squaredNorm() > 1e-9f ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.f, 1.f) : 0.f;
  return (p - (a + t * ab)).norm();
}

}  // namespace

Action add_painted_arrow(const Eigen::Vector3f& tail, const Eigen::Vector3f& head, double extent, uint64_t gesture) {
  return {"Paint arrow", [tail, head, extent, gesture](EditorState& s) {
            edit("Paint arrow", [tail, head, extent, scene = s.scene](Project& p) {
              auto& fields = p.model.fields;
              auto it = std::find_if(fields.begin(), fields.end(),
                                     [](const FieldSpec& f) { return f.type == FieldType::painted; });
              if (it == fields.end()) {
                FieldSpec f;
                f.type = FieldType::painted;
                f.fit = PaintedFit::rbf;  // fits in microseconds: the live preview stays live
                // Force per world unit of arrow, following the project's reading and density
                // (cine/physics/force_scale.h): an arrow deflects the scene by a fifth of its
                // length. Only a new field needs it: the masses are a pass over the whole scene,
                // which every arrow of a stroke would otherwise repeat.
                const PhysicsParams& physics = p.model.physics;
                f.strength = painted_arrow_strength(physics, scene ? mean_gaussian_mass(*scene, physics.mass) : 0.0);
                f.rbf_radius = 0.12 * extent;
                fields.push_back(f);
                it = fields.end() - 1;
              }
              it->arrows.push_back({tail.cast<double>(), (head - tail).cast<double>()});
              fit_region(*it, extent);
            }, gesture).apply(s);
          }};
}

Action add_painted_arrows(const std::vector<ArrowSpan>& arrows, double extent, uint64_t gesture) {
  return {"Paint arrow stroke", [arrows, extent, gesture](EditorState& s) {
            for (const auto& [tail, head] : arrows) add_painted_arrow(tail, head, extent, gesture).apply(s);
            end_gesture().apply(s);
          }};
}

Action scale_arrow(int field, int arrow, double factor, double extent) {
  return edit(factor >= 1 ? "Lengthen arrow" : "Shorten arrow", [field, arrow, factor, extent](Project& p) {
    if (!valid(p, field, arrow) || !(factor > 0)) return;
    FieldSpec& f = p.model.fields[size_t(field)];
    f.arrows[size_t(arrow)].force *= factor;
    fit_region(f, extent);
  });
}

const char* arrow_axis_name(ArrowAxis a) {
  switch (a) {
    case ArrowAxis::x: return "X";
    case ArrowAxis::y: return "Y";
    case ArrowAxis::z: return "Z";
    default: return "view plane";
  }
}

Eigen::Vector3f constrained_point(const ViewProjection& view, const Eigen::Vector2f& mouse, const Eigen::Vector3f& origin,
                                  ArrowAxis axis, float depth) {
  if (axis == ArrowAxis::view) return view.to_world(mouse, depth);
  const Eigen::Vector3f a = Eigen::Vector3f::Unit(int(axis) - 1);
  // The point of the line origin + t a nearest the ray from the eye through the mouse.
  const Eigen::Vector3f eye = view.camera.center(), r = (view.to_world(mouse, 1.f) - eye).normalized();
  const Eigen::Vector3f w = origin - eye;
  const float b = a.dot(r), d = a.dot(w), e = r.dot(w), denom = 1.f - b * b;
  if (denom < 1e-6f) return origin;  // the axis points along the ray: no point is nearer than another
  return origin + ((b * e - d) / denom) * a;
}

float StrokePath::length() const {
  float l = 0;
  for (size_t i = 1; i < points.size(); ++i) l += (points[i] - points[i - 1]).norm();
  return l;
}

Eigen::Vector2f StrokePath::at(float s) const {
  if (points.empty()) return Eigen::Vector2f::Zero();
  for (size_t i = 1; i < points.size(); ++i) {
    const float seg = (points[i] - points[i - 1]).norm();
    if (s <= seg && seg > 0) return points[i - 1] + (points[i] - points[i - 1]) * (s / seg);
    s -= seg;
  }
  return points.back();
}

ArrowSpan stroke_arrow(const ViewProjection& view, const DepthAt& depth_at, const Eigen::Vector2f& a, float tail_depth,
                       const Eigen::Vector2f& b, bool on_surface) {
  const Eigen::Vector3f tail = view.to_world(a, tail_depth), flat = view.to_world(b, tail_depth);
  if (on_surface && depth_at)
    if (const std::optional<float> z = depth_at(b); z && std::abs(*z - tail_depth) <= 2.f * (flat - tail).norm())
      return {tail, view.to_world(b, *z)};
  return {tail, flat};
}

std::optional<ArrowGrab> grab_arrow(const Project& p, const ViewProjection& view, const Eigen::Vector2f& mouse,
                                    float max_px) {
  std::optional<ArrowGrab> best;
  float best_d = max_px;
  // Heads win over tails and shafts at the same distance: a short arrow's head stays reachable.
  for (int pass = 0; pass < 2; ++pass) {
    for (int fi = 0; fi < int(p.model.fields.size()); ++fi) {
      const FieldSpec& f = p.model.fields[size_t(fi)];
      if (f.type != FieldType::painted) continue;
      for (int ai = 0; ai < int(f.arrows.size()); ++ai) {
        const Arrow& a = f.arrows[size_t(ai)];
        auto t = view.to_window(a.position.cast<float>()), h = view.to_window((a.position + a.force).cast<float>());
        if (!t || !h) continue;
        const float d = pass == 0 ? (*h - mouse).norm() : segment_distance(mouse, *t, *h);
        if (d < best_d) best_d = d, best = ArrowGrab{fi, ai, pass == 0 ? ArrowEnd::head : ArrowEnd::tail};
      }
    }
    if (best) return best;
  }
  return best;
}

Eigen::Vector3f arrow_end(const Project& p, const ArrowGrab& g) {
  if (!valid(p, g.field, g.arrow)) return Eigen::Vector3f::Zero();
  const Arrow& a = p.model.fields[size_t(g.field)].arrows[size_t(g.arrow)];
  return (g.end == ArrowEnd::tail ? a.position : Vec3d(a.position + a.force)).cast<float>();
}

Action move_arrow(const ArrowGrab& g, const Eigen::Vector3f& world, double extent, uint64_t gesture) {
  const char* label = g.end == ArrowEnd::tail ? "Move arrow" : "Aim arrow";
  return edit(label, [g, world, extent](Project& p) {
    if (!valid(p, g.field, g.arrow)) return;
    FieldSpec& f = p.model.fields[size_t(g.field)];
    Arrow& a = f.arrows[size_t(g.arrow)];
    if (g.end == ArrowEnd::tail) a.position = world.cast<double>();
    else a.force = world.cast<double>() - a.position;
    fit_region(f, extent);
  }, gesture);
}

Action delete_arrow(int field, int arrow, double extent) {
  return {"Delete arrow", [field, arrow, extent](EditorState& s) {
            if (!valid(s.doc.project, field, arrow)) return;
            edit("Delete arrow", [field, arrow, extent](Project& p) {
              auto& fields = p.model.fields;
              FieldSpec& f = fields[size_t(field)];
              f.arrows.erase(f.arrows.begin() + arrow);
              if (f.arrows.empty()) fields.erase(fields.begin() + field);  // a painted field needs arrows
              else fit_region(f, extent);
            }).apply(s);
            s.doc.selection = {};
          }};
}

bool behind_surface(const ViewProjection& view, const DepthAt& depth_at, const Eigen::Vector3f& p) {
  if (!depth_at) return false;
  auto w = view.to_window(p);
  if (!w) return false;
  const std::optional<float> z = depth_at(*w);
  return z && view.depth(p) > *z * 1.03f;
}

void draw_arrow_3d(ImDrawList* d, const ViewProjection& view, const DepthAt& depth_at, const Eigen::Vector3f& tail,
                   const Eigen::Vector3f& head, float head_length, uint32_t colour, float thickness) {
  const Eigen::Vector3f axis = head - tail;
  const float len = axis.norm();
  if (!(len > 1e-9f)) return;
  const Eigen::Vector3f dir = axis / len;
  const float hl = std::min(head_length, 0.5f * len);
  const Eigen::Vector3f base = head - hl * dir;
  auto hidden = [&](const Eigen::Vector3f& p) { return behind_surface(view, depth_at, p); };
  const ImU32 dim = (colour & 0x00FFFFFFu) | (uint32_t(((colour >> 24) & 0xFF) * 0.3f) << 24);
  constexpr int kSegments = 16;
  for (int i = 0; i < kSegments; ++i) {
    const Eigen::Vector3f a = tail + (base - tail) * (float(i) / kSegments);
    const Eigen::Vector3f b = tail + (base - tail) * (float(i + 1) / kSegments);
    auto wa = view.to_window(a), wb = view.to_window(b);
    if (!wa || !wb) continue;
    const bool h = hidden(0.5f * (a + b));
    d->AddLine(im(*wa), im(*wb), h ? dim : colour, h ? 0.6f * thickness : thickness);
  }
  // The head: a triangle in the plane through the arrow that faces the camera.
  Eigen::Vector3f side = dir.cross(head - view.camera.center());
  if (side.norm() < 1e-9f) side = dir.unitOrthogonal();
  side.normalize();
  auto tip = view.to_window(head), l = view.to_window(base + 0.3f * hl * side), r = view.to_window(base - 0.3f * hl * side);
  if (tip && l && r) {
    const ImU32 col = hidden(head - 0.5f * hl * dir) ? dim : colour;
    d->AddTriangleFilled(im(*tip), im(*l), im(*r), col);
    d->AddTriangle(im(*tip), im(*l), im(*r), IM_COL32(20, 20, 20, (col >> 24) & 0xFF), 1.f);
  }
  if (auto t = view.to_window(tail)) d->AddCircleFilled(im(*t), 0.5f * thickness + 1.5f, hidden(tail) ? dim : colour);
}

bool paint_arrows(const EditorState& s, bool tool_on, const ArrowTool& tool, bool mouse_free, ArrowStroke& stroke,
                  uint64_t& next_gesture, const ViewProjection& view, const DepthAt& depth_at, bool mouse_in_view,
                  ImDrawList* draw, std::vector<Action>& out) {
  if (!s.has_document()) return false;
  const float extent = std::max(1e-6f, s.scene->bounds().size().norm());
  const float head = 0.035f * extent;
  const ImGuiIO& io = ImGui::GetIO();
  const Eigen::Vector2f mouse(io.MousePos.x, io.MousePos.y);
  const Project& p = s.doc.project;
  // = / - scale the selected arrow (its tail stays).
  const Selection sel = s.doc.selection;
  if (sel.kind == Selection::Kind::arrow && valid(p, sel.index, sel.arrow) && !io.WantTextInput && !io.KeyCtrl) {
    if (ImGui::IsKeyPressed('=', false)) out.push_back(scale_arrow(sel.index, sel.arrow, 1.25, extent));
    if (ImGui::IsKeyPressed('-', false)) out.push_back(scale_arrow(sel.index, sel.arrow, 0.8, extent));
  }
  // X / Y / Z while an end is dragged: hold it to that world axis (the same key again: the view plane).
  if ((stroke.active || stroke.editing) && !io.KeyCtrl && !io.WantTextInput)
    for (int k = 0; k < 3; ++k)
      if (ImGui::IsKeyPressed('X' + k, false))
        stroke.axis = stroke.axis == ArrowAxis(k + 1) ? ArrowAxis::view : ArrowAxis(k + 1);
  auto draw_axis = [&](const Eigen::Vector3f& origin) {
    if (stroke.axis == ArrowAxis::view) return;
    const Eigen::Vector3f a = Eigen::Vector3f::Unit(int(stroke.axis) - 1);
    static const ImU32 kAxisColours[] = {IM_COL32(255, 80, 80, 220), IM_COL32(120, 255, 90, 220), IM_COL32(90, 150, 255, 220)};
    auto lo = view.to_window(origin - extent * a), hi = view.to_window(origin + extent * a);
    if (lo && hi) draw->AddLine(im(*lo), im(*hi), kAxisColours[int(stroke.axis) - 1], 1.5f);
    const std::string label = std::string("along ") + arrow_axis_name(stroke.axis) + " (press it again: view plane)";
    draw->AddText(ImVec2(mouse.x() + 14, mouse.y() + 10), IM_COL32(255, 255, 255, 230), label.c_str());
  };
  // Arrows take a press, not a drag of another button or one that started elsewhere passing over them.
  const bool idle_or_press = ImGui::IsMouseClicked(0) || (!io.MouseDown[0] && !io.MouseDown[1] && !io.MouseDown[2]);
  const std::optional<ArrowGrab> hover = idle_or_press && mouse_free && mouse_in_view && !io.WantCaptureMouse && !stroke.active
                                             ? grab_arrow(p, view, mouse)
                                             : std::nullopt;
  for (int fi = 0; fi < int(p.model.fields.size()); ++fi) {
    const FieldSpec& f = p.model.fields[size_t(fi)];
    if (f.type != FieldType::painted) continue;
    for (int ai = 0; ai < int(f.arrows.size()); ++ai) {
      const Arrow& a = f.arrows[size_t(ai)];
      const bool selected = s.doc.selection == Selection{Selection::Kind::arrow, fi, ai};
      const bool hot = (hover && hover->field == fi && hover->arrow == ai) ||
                       (stroke.editing && stroke.grab.field == fi && stroke.grab.arrow == ai);
      const ImU32 col = selected ? IM_COL32(255, 220, 60, 255) : hot ? IM_COL32(150, 255, 160, 255) : IM_COL32(60, 230, 90, 255);
      const Eigen::Vector3f t = a.position.cast<float>(), h = (a.position + a.force).cast<float>();
      draw_arrow_3d(draw, view, depth_at, t, h, head, col, selected ? 4.f : 3.f);
      if (selected || hot)
        for (const Eigen::Vector3f& e : {t, h})
          if (auto w = view.to_window(e)) {
            draw->AddCircleFilled(im(*w), 5.f, IM_COL32(255, 255, 255, 230));
            draw->AddCircle(im(*w), 5.f, IM_COL32(20, 20, 20, 255), 16, 1.5f);
          }
    }
  }
  // A right click (no drag) on an arrow: its context menu.
  if (mouse_free && mouse_in_view && !io.WantCaptureMouse && ImGui::IsMouseReleased(1) && io.MouseDragMaxDistanceSqr[1] < 16.f)
    if (auto g = grab_arrow(p, view, mouse)) stroke.context = *g, ImGui::OpenPopup("arrow context");
  if (ImGui::BeginPopup("arrow context")) {
    const ArrowGrab g = stroke.context;
    ImGui::TextDisabled("arrow %d of field %d", g.arrow, g.field);
    if (ImGui::MenuItem("Delete arrow", "Delete")) out.push_back(delete_arrow(g.field, g.arrow, extent));
    if (ImGui::MenuItem("Select")) out.push_back(select({Selection::Kind::arrow, g.field, g.arrow}));
    ImGui::EndPopup();
  }
  if (stroke.refused) {
    stroke.refused = io.MouseDown[0];
    return true;
  }
  if (stroke.editing) {  // dragging an existing arrow's end
    if (!io.MouseDown[0]) {
      stroke.editing = false;
      out.push_back(end_gesture());
      return true;
    }
    draw_axis(stroke.origin);
    if ((mouse - stroke.press).norm() > 0.5f || stroke.axis != ArrowAxis::view)
      out.push_back(move_arrow(stroke.grab, constrained_point(view, mouse, stroke.origin, stroke.axis, stroke.depth), extent,
                               stroke.gesture));
    return true;
  }
  if (stroke.active && tool.stroke) {  // a stroke: an arrow every `spacing` pixels of its path
    if (stroke.path.points.empty() || (mouse - stroke.path.points.back()).norm() > 0.25f) stroke.path.points.push_back(mouse);
    const float spacing = std::clamp(tool.spacing, kArrowSpacingMin, kArrowSpacingMax);
    for (; float(stroke.samples + 1) * spacing <= stroke.path.length(); ++stroke.samples) {
      const Eigen::Vector2f a = stroke.path.at(float(stroke.samples) * spacing), b = stroke.path.at(float(stroke.samples + 1) * spacing);
      if (const std::optional<float> z = depth_at(a))  // a tail off the scene places nothing there
        stroke.placed.push_back(stroke_arrow(view, depth_at, a, *z, b, tool.on_surface));
    }
    for (size_t i = 1; i < stroke.path.points.size(); ++i)
      draw->AddLine(im(stroke.path.points[i - 1]), im(stroke.path.points[i]), IM_COL32(160, 255, 170, 110), 1.f);
    for (const auto& [t, h] : stroke.placed) draw_arrow_3d(draw, view, {}, t, h, head, IM_COL32(160, 255, 170, 255));
    if (!io.MouseDown[0]) {
      stroke.active = false;
      // A stroke shorter than the spacing: one arrow from the press to the release.
      if (stroke.placed.empty() && stroke.path.length() > 2.f)
        stroke.placed.push_back(stroke_arrow(view, depth_at, stroke.path.points.front(), stroke.depth, mouse, tool.on_surface));
      if (stroke.placed.empty()) out.push_back(show_message("The stroke placed no arrows: drag along the splats", true));
      else out.push_back(add_painted_arrows(stroke.placed, extent, next_gesture++));
      stroke.placed.clear(), stroke.path.points.clear();
    }
    return true;
  }
  if (stroke.active) {
    const Eigen::Vector3f head_at = constrained_point(view, mouse, stroke.tail, stroke.axis, stroke.depth);
    draw_axis(stroke.tail);
    draw_arrow_3d(draw, view, {}, stroke.tail, head_at, head, IM_COL32(160, 255, 170, 255));
    if (!io.MouseDown[0]) {
      stroke.active = false;
      if ((head_at - stroke.tail).norm() > 1e-6f) out.push_back(add_painted_arrow(stroke.tail, head_at, extent));
    }
    return true;
  }
  if (hover && ImGui::IsMouseClicked(0)) {  // select the arrow and drag the end it was grabbed by
    stroke.editing = true;
    stroke.grab = *hover;
    stroke.press = mouse;
    stroke.depth = view.depth(arrow_end(p, *hover));
    stroke.origin = arrow_end(p, {hover->field, hover->arrow, ArrowEnd::tail});
    stroke.axis = ArrowAxis::view;
    stroke.gesture = next_gesture++;
    out.push_back(select({Selection::Kind::arrow, hover->field, hover->arrow}));
    return true;
  }
  if (hover) return true;
  if (!tool_on || !mouse_free || !mouse_in_view || io.WantCaptureMouse || !ImGui::IsMouseClicked(0)) return false;
  const std::optional<float> z = depth_at(mouse);
  if (!z) {
    out.push_back(show_message("Arrow off the scene: start the stroke on the splats", true));
    stroke.refused = true;
    return true;
  }
  stroke.active = true;
  stroke.axis = ArrowAxis::view;
  stroke.depth = *z;
  stroke.tail = view.to_world(mouse, *z);
  stroke.path.points = {mouse};
  stroke.placed.clear();
  stroke.samples = 0;
  return true;
}

std::vector<Action> arrow_panel(const EditorState& s) {
  std::vector<Action> out;
  const Selection sel = s.doc.selection;
  if (sel.kind != Selection::Kind::arrow || !valid(s.doc.project, sel.index, sel.arrow)) return out;
  const Arrow& a = s.doc.project.model.fields[size_t(sel.index)].arrows[size_t(sel.arrow)];
  ImGui::Separator();
  ImGui::Text("Arrow %d of field %d (painted)", sel.arrow, sel.index);
  ImGui::Text("tail  %.3f %.3f %.3f", a.position.x(), a.position.y(), a.position.z());
  ImGui::Text("force %.3f %.3f %.3f", a.force.x(), a.force.y(), a.force.z());
  ImGui::TextDisabled("drag the tail: move; the head: aim, scale\nX / Y / Z while dragging: along that axis");
  const double extent = s.scene ? double(s.scene->bounds().size().norm()) : 1.0;
  if (ImGui::Button("shorter (-)")) out.push_back(scale_arrow(sel.index, sel.arrow, 0.8, extent));
  ImGui::SameLine();
  if (ImGui::Button("longer (=)")) out.push_back(scale_arrow(sel.index, sel.arrow, 1.25, extent));
  ImGui::SameLine();
  if (ImGui::Button("Delete arrow")) out.push_back(delete_arrow(sel.index, sel.arrow, extent));
  return out;
}

}  // namespace cine::ui
