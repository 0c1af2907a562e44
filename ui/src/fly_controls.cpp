#include "cine/ui/fly_controls.h"

#include <algorithm>
#include <cmath>

namespace cine::ui {

namespace {
constexpr float kDeg = 3.14159265f / 180.f;

// Unit vector from the target to the eye for the orbit's angles.
Eigen::Vector3f eye_direction(const OrbitCamera& o) {
  OrbitCamera unit = o;
  unit.target = Eigen::Vector3f::Zero();
  unit.distance = 1.f;
  return unit.eye();
}
}  // namespace

bool apply_fly_input(OrbitCamera& orbit, const FlyInput& in, const FlySensitivity& s) {
  const OrbitCamera before = orbit;
  if (in.look_dx != 0 || in.look_dy != 0) {
    // The same angle changes as an orbit drag, about the eye instead of the target: dragging right
    // turns the view right, dragging down looks down.
    const Eigen::Vector3f eye = orbit.eye();
    orbit.azimuth_deg = std::fmod(orbit.azimuth_deg - in.look_dx * s.degrees_per_pixel, 360.f);
    orbit.elevation_deg = std::clamp(orbit.elevation_deg + in.look_dy * s.degrees_per_pixel, -89.f, 89.f);
    orbit.target = eye - orbit.distance * eye_direction(orbit);
  }
  if (in.forward != 0 || in.right != 0 || in.up != 0) {
    const float dt = std::clamp(in.dt, 0.f, s.max_dt);
    const float speed = s.extents_per_second * std::max(1e-6f, in.scene_extent) * (in.fast ? s.fast_factor : 1.f);
    const Eigen::Vector3f forward = -eye_direction(orbit);
    const Eigen::Vector3f right = forward.cross(orbit.up).normalized();
    const Eigen::Vector3f step = speed * dt * (in.forward * forward + in.right * right + in.up * orbit.up);
    orbit.target += step;
  }
  return orbit.target != before.target || orbit.azimuth_deg != before.azimuth_deg ||
         orbit.elevation_deg != before.elevation_deg;
}

OrbitCamera frame_box(const OrbitCamera& current, const Aabb& box, int width, int height) {
  const OrbitCamera fit = OrbitCamera::framing(box, width, height, current.fov_y_deg, current.up);
  OrbitCamera o = current;
  o.target = fit.target;
  o.distance = fit.distance;
  return o;
}

namespace {
Aabb sphere_box(const Vec3d& c, double r) {
  const Eigen::Vector3f cf = c.cast<float>(), e = Eigen::Vector3f::Constant(float(std::max(r, 1e-6)));
  return {cf - e, cf + e};
}
Aabb arrows_box(const std::vector<Arrow>& arrows, int only) {
  Aabb b{Eigen::Vector3f::Constant(1e30f), Eigen::Vector3f::Constant(-1e30f)};
  for (int i = 0; i < int(arrows.size()); ++i) {
    if (only >= 0 && i != only) continue;
    for (const Vec3d& p : {arrows[size_t(i)].position, Vec3d(arrows[size_t(i)].position + arrows[size_t(i)].force)})
      b.min = b.min.cwiseMin(p.cast<float>()), b.max = b.max.cwiseMax(p.cast<float>());
  }
  // An arrow is thin: frame at least a quarter of its length around it.
  const float pad = 0.25f * std::max(1e-6f, b.size().norm());
  b.min.array() -= pad, b.max.array() += pad;
  return b;
}
}  // namespace

std::optional<Aabb> selection_bounds(const Project& p, const Selection& sel, const Aabb& scene) {
  const auto& fields = p.model.fields;
  const auto& anchors = p.model.anchors;
  const bool field = (sel.kind == Selection::Kind::field || sel.kind == Selection::Kind::arrow) && sel.index >= 0 &&
                     sel.index < int(fields.size());
  if (field) {
    const FieldSpec& f = fields[size_t(sel.index)];
    if (f.type == FieldType::painted && !f.arrows.empty()) {
      const bool one = sel.kind == Selection::Kind::arrow && sel.arrow >= 0 && sel.arrow < int(f.arrows.size());
      return arrows_box(f.arrows, one ? sel.arrow : -1);
    }
    if (!f.region.global) return sphere_box(f.region.center, f.region.radius + f.region.falloff);
    if (f.type == FieldType::spiral) return sphere_box(f.center, 0.25 * scene.size().norm());
    return scene;
  }
  if (sel.kind == Selection::Kind::anchor && sel.index >= 0 && sel.index < int(anchors.size())) {
    const AnchorRegion& a = anchors[size_t(sel.index)];
    if (a.shape == AnchorRegion::Shape::sphere) return sphere_box(a.center, a.radius);
    return Aabb{a.min.cast<float>(), a.max.cast<float>()};
  }
  return std::nullopt;
}

Action frame_selection() {
  return {"", [](EditorState& s) {
            if (!s.has_document()) return;
            if (auto box = selection_bounds(s.doc.project, s.doc.selection, s.scene->bounds()))
              s.view.orbit = frame_box(s.view.orbit, *box, std::max(1, s.view.viewport_w), std::max(1, s.view.viewport_h));
          }};
}

Action set_view_mode(ViewMode m) {
  return {"", [m](EditorState& s) { s.view.mode = m; }};
}

}  // namespace cine::ui
