#include "cine/ui/field_handles.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "im_vec.h"

namespace cine::ui {

namespace {

Eigen::Vector3f f3(const Vec3d& v) { return v.cast<float>(); }
Vec3d d3(const Eigen::Vector3f& v) { return v.cast<double>(); }

Eigen::Vector3f unit_or(const Vec3d& v, const Eigen::Vector3f& fallback) {
  return v.norm() > 1e-12 ? f3(v.normalized()) : fallback;
}

}  // namespace

std::vector<Handle> handles_of(const Project& p, const std::vector<uint8_t>& hidden, const Aabb& bounds,
                               const Eigen::Vector3f& right, float arrow) {
  using K = Handle::Kind;
  std::vector<Handle> out;
  const Eigen::Vector3f middle = (bounds.min + bounds.max) * 0.5f;
  const auto& fields = p.model.fields;
  for (size_t i = 0; i < fields.size(); ++i) {
    if (i < hidden.size() && hidden[i]) continue;
    const FieldSpec& f = fields[i];
    const Selection owner{Selection::Kind::field, int(i)};
    const Eigen::Vector3f centre = f.region.global ? middle : f3(f.region.center);
    // A painted field's region follows its arrows (re-fitted after every arrow edit): no handles,
    // which would also sit on a lone arrow's tail and take its press.
    if (!f.region.global && f.type != FieldType::painted) {
      out.push_back({K::region_center, owner, centre, centre});
      out.push_back({K::region_radius, owner, centre + right * float(f.region.radius), centre});
    }
    if (f.type == FieldType::wind || f.type == FieldType::oscillatory)
      out.push_back({K::direction_tip, owner, centre + arrow * unit_or(f.direction, Eigen::Vector3f::UnitX()), centre});
    if (f.type == FieldType::spiral) {
      const Eigen::Vector3f c = f3(f.center);
      out.push_back({K::spiral_center, owner, c, c});
      out.push_back({K::axis_tip, owner, c + arrow * unit_or(f.axis, Eigen::Vector3f::UnitZ()), c});
    }
  }
  const auto& anchors = p.model.anchors;
  for (size_t i = 0; i < anchors.size(); ++i) {
    const AnchorRegion& a = anchors[i];
    const Selection owner{Selection::Kind::anchor, int(i)};
    if (a.shape == AnchorRegion::Shape::box) {
      const Eigen::Vector3f c = f3((a.min + a.max) * 0.5);
      out.push_back({K::anchor_center, owner, c, c});
      out.push_back({K::anchor_size, owner, f3(a.max), c});
    } else {
      const Eigen::Vector3f c = f3(a.center);
      out.push_back({K::anchor_center, owner, c, c});
      out.push_back({K::anchor_size, owner, c + right * float(a.radius), c});
    }
  }
  return out;
}

Action drag_handle(const Handle& h, const Eigen::Vector3f& world, uint64_t gesture) {
  using K = Handle::Kind;
  static const char* kLabels[] = {"Move region", "Resize region", "Aim field", "Move spiral centre",
                                  "Aim spiral axis", "Move anchor", "Resize anchor"};
  const int i = h.owner.index;
  const bool field = h.owner.kind == Selection::Kind::field;
  return edit(kLabels[int(h.kind)], [h, world, i, field](Project& p) {
    if (field) {
      if (i < 0 || i >= int(p.model.fields.size())) return;
      FieldSpec& f = p.model.fields[size_t(i)];
      const Vec3d w = d3(world), base = d3(h.base);
      switch (h.kind) {
        case K::region_center: f.region.center = w; break;
        case K::region_radius: f.region.radius = (w - base).norm(); break;
        case K::direction_tip:
          if ((w - base).norm() > 1e-9) f.direction = (w - base).normalized();
          break;
        case K::spiral_center: f.center = w; break;
        case K::axis_tip:
          if ((w - base).norm() > 1e-9) f.axis = (w - base).normalized();
          break;
        default: break;
      }
    } else {
      if (i < 0 || i >= int(p.model.anchors.size())) return;
      AnchorRegion& a = p.model.anchors[size_t(i)];
      const Vec3d w = d3(world);
      if (a.shape == AnchorRegion::Shape::box) {
        const Vec3d c = (a.min + a.max) * 0.5, half = (a.max - a.min) * 0.5;
        if (h.kind == K::anchor_center) a.min = w - half, a.max = w + half;
        if (h.kind == K::anchor_size) {
          const Vec3d nh = (w - c).cwiseAbs();
          a.min = c - nh, a.max = c + nh;
        }
      } else {
        if (h.kind == K::anchor_center) a.center = w;
        if (h.kind == K::anchor_size) a.radius = (w - a.center).norm();
      }
    }
  }, gesture);
}

namespace {

ImU32 dimmed(ImU32 col) { return (col & 0x00FFFFFFu) | (uint32_t(((col >> 24) & 0xFF) * 0.3f) << 24); }

// Draws in world space, each piece dimmed and thinner where it lies behind the frame's surface.
struct OccludedPen {
  const ViewProjection& view;
  const DepthAt& depth_at;
  ImDrawList* d;
  bool hidden(const Eigen::Vector3f& p) const { return behind_surface(view, depth_at, p); }
  void line(const Eigen::Vector3f& a, const Eigen::Vector3f& b, ImU32 col, float thickness, int pieces = 12) const {
    for (int i = 0; i < pieces; ++i) {
      const Eigen::Vector3f p = a + (b - a) * (float(i) / pieces), q = a + (b - a) * (float(i + 1) / pieces);
      auto wp = view.to_window(p), wq = view.to_window(q);
      if (!wp || !wq) continue;
      const bool h = hidden(0.5f * (p + q));
      d->AddLine(im(*wp), im(*wq), h ? dimmed(col) : col, h ? 0.6f * thickness : thickness);
    }
  }
  // A sphere's outline: the circle of `radius` around `c` in the view plane.
  void circle(const Eigen::Vector3f& c, float radius, ImU32 col, float thickness) const {
    const Eigen::Vector3f right = view.camera.R.transpose() * Eigen::Vector3f::UnitX();
    const Eigen::Vector3f up = view.camera.R.transpose() * Eigen::Vector3f::UnitY();
    constexpr int kPieces = 64;
    for (int i = 0; i < kPieces; ++i) {
      const float t0 = 6.2831853f * i / kPieces, t1 = 6.2831853f * (i + 1) / kPieces;
      line(c + radius * (std::cos(t0) * right + std::sin(t0) * up), c + radius * (std::cos(t1) * right + std::sin(t1) * up),
           col, thickness, 1);
    }
  }
  void arrow(const Eigen::Vector3f& base, const Eigen::Vector3f& tip, ImU32 col) const {
    line(base, tip, col, 2.5f);
    auto a = view.to_window(base), b = view.to_window(tip);
    if (!a || !b) return;
    const Eigen::Vector2f dir = (*b - *a).norm() > 1e-3f ? Eigen::Vector2f((*b - *a).normalized()) : Eigen::Vector2f(1, 0);
    const Eigen::Vector2f n(-dir.y(), dir.x());
    d->AddTriangleFilled(im(*b), im(*b - 12 * dir + 5 * n), im(*b - 12 * dir - 5 * n), hidden(tip) ? dimmed(col) : col);
  }
  // The box's 12 edges.
  void box(const Vec3d& lo, const Vec3d& hi, ImU32 col) const {
    auto corner = [&](int k) {
      return Eigen::Vector3f(float(k & 1 ? hi.x() : lo.x()), float(k & 2 ? hi.y() : lo.y()), float(k & 4 ? hi.z() : lo.z()));
    };
    for (int a = 0; a < 8; ++a)
      for (int bit : {1, 2, 4})
        if (!(a & bit)) line(corner(a), corner(a | bit), col, 1.5f, 8);
  }
};

}  // namespace

bool viewport_handles(const EditorState& s, const std::vector<uint8_t>& hidden, HandleDrag& drag, uint64_t& next_gesture,
                      const ViewProjection& view, const DepthAt& depth_at, ImDrawList* draw, std::vector<Action>& out) {
  if (!s.has_document() || !s.view.show_handles) {
    drag.active = false;
    return false;
  }
  const Aabb bounds = s.scene->bounds();
  const Eigen::Vector3f right = view.camera.R.transpose() * Eigen::Vector3f::UnitX();
  const float arrow = 0.25f * std::max(1e-6f, bounds.size().norm());
  const std::vector<Handle> handles = handles_of(s.doc.project, hidden, bounds, right, arrow);
  const ImGuiIO& io = ImGui::GetIO();
  const Eigen::Vector2f mouse(io.MousePos.x, io.MousePos.y);

  // Regions, arrows and boxes first, then the handle dots on top.
  const ImU32 region_col = IM_COL32(80, 200, 255, 200), falloff_col = IM_COL32(80, 200, 255, 90);
  const ImU32 arrow_col = IM_COL32(255, 190, 40, 255), anchor_col = IM_COL32(255, 90, 200, 220);
  const OccludedPen pen{view, depth_at, draw};
  const auto& fields = s.doc.project.model.fields;
  for (size_t i = 0; i < fields.size(); ++i) {
    if (i < hidden.size() && hidden[i]) continue;
    const FieldRegion& r = fields[i].region;
    if (r.global) continue;
    const Eigen::Vector3f c = r.center.cast<float>();
    pen.circle(c, float(r.radius), region_col, 2.f);
    pen.circle(c, float(r.radius + r.falloff), falloff_col, 1.f);
  }
  for (const AnchorRegion& a : s.doc.project.model.anchors) {
    if (a.shape == AnchorRegion::Shape::box) pen.box(a.min, a.max, anchor_col);
    else pen.circle(a.center.cast<float>(), float(a.radius), anchor_col, 2.f);
  }
  int hovered = -1;
  float best = 9.f;  // pixels
  for (size_t k = 0; k < handles.size(); ++k) {
    const Handle& h = handles[k];
    auto w = view.to_window(h.world);
    if (!w) continue;
    if (h.kind == Handle::Kind::direction_tip || h.kind == Handle::Kind::axis_tip) pen.arrow(h.base, h.world, arrow_col);
    const float d = (*w - mouse).norm();
    if (d < best) best = d, hovered = int(k);
  }
  for (size_t k = 0; k < handles.size(); ++k) {
    auto w = view.to_window(handles[k].world);
    if (!w) continue;
    const bool selected = handles[k].owner == s.doc.selection;
    const bool hot = int(k) == hovered || (drag.active && drag.handle.kind == handles[k].kind && drag.handle.owner == handles[k].owner);
    // A dot behind the surface stays grabbable, dimmed (the one under the mouse shows in full).
    const bool behind = !hot && pen.hidden(handles[k].world);
    auto shade = [behind](ImU32 c) { return behind ? dimmed(c) : c; };
    draw->AddCircleFilled(im(*w), hot ? 8.f : 6.f,
                          shade(hot ? IM_COL32(255, 255, 255, 255) : selected ? IM_COL32(255, 230, 90, 255) : IM_COL32(230, 230, 230, 200)));
    draw->AddCircle(im(*w), hot ? 8.f : 6.f, shade(IM_COL32(20, 20, 20, 255)), 16, 1.5f);
  }

  if (drag.active) {
    if (!io.MouseDown[0]) {
      drag.active = false;
      out.push_back(end_gesture());
      return true;
    }
    out.push_back(drag_handle(drag.handle, view.to_world(mouse, drag.depth), drag.gesture));
    return true;
  }
  if (hovered >= 0 && !io.WantCaptureMouse && ImGui::IsMouseClicked(0)) {
    drag.active = true;
    drag.handle = handles[size_t(hovered)];
    drag.depth = view.depth(drag.handle.world);
    drag.gesture = next_gesture++;
    out.push_back(select(drag.handle.owner));
    return true;
  }
  return hovered >= 0;
}

}  // namespace cine::ui
