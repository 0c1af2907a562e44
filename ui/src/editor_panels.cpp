#include "cine/ui/editor_panels.h"

#include <imgui.h>
#include <imgui_internal.h>  // GetItemID: a drag's widget id is its undo gesture

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "cine/physics/force_scale.h"
#include "cine/ui/document.h"
#include "cine/ui/fly_controls.h"
#include "cine/ui/parameter_specs.h"
#include "im_text.h"

namespace cine::ui {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

constexpr float kSideWidth = 340.f;
const std::vector<std::string> kOpenSuffixes = {".cine.json", ".ply", ".spz", ".splat", ".ksplat", ".json"};

std::vector<std::string> split_choices(const char* choices) {
  std::vector<std::string> out;
  std::string cur;
  for (const char* c = choices; *c; ++c) {
    if (*c == '|') out.push_back(cur), cur.clear();
    else cur += *c;
  }
  out.push_back(cur);
  return out;
}

// One table-driven widget; returns the new JSON value when the user changed it.
std::optional<json> parameter_widget(const ParameterSpec& p, const json& value) {
  using K = ParameterSpec::Kind;
  const ImGuiSliderFlags flags = ImGuiSliderFlags_AlwaysClamp | (p.logarithmic ? ImGuiSliderFlags_Logarithmic : 0);
  double lo = p.lo, hi = p.hi;
  slider_range(p, lo, hi);  // inside the range the core accepts
  switch (p.kind) {
    case K::real: {
      double v = value.is_number() ? value.get<double>() : lo;
      if (ImGui::SliderScalar(p.label, ImGuiDataType_Double, &v, &lo, &hi, "%.4g", flags)) return json(v);
      break;
    }
    case K::integer: {
      int v = value.is_number() ? value.get<int>() : int(lo);
      const int ilo = int(std::ceil(lo)), ihi = int(std::floor(hi));
      if (ImGui::SliderInt(p.label, &v, ilo, ihi, "%d", flags)) return json(v);
      break;
    }
    case K::boolean: {
      bool v = value.is_boolean() && value.get<bool>();
      if (ImGui::Checkbox(p.label, &v)) return json(v);
      break;
    }
    case K::choice: {
      const ParamInfo* core = core_parameter(p.pointer);
      std::vector<std::string> names;
      if (core && !core->names.empty()) names.assign(core->names.begin(), core->names.end());  // the core's spelling
      else names = split_choices(p.choices);
      const std::string cur = value.is_string() ? value.get<std::string>() : "";
      if (ImGui::BeginCombo(p.label, cur.c_str())) {
        std::optional<json> picked;
        for (const auto& n : names)
          if (ImGui::Selectable(n.c_str(), n == cur)) picked = json(n);
        ImGui::EndCombo();
        return picked;
      }
      break;
    }
  }
  if (ImGui::IsItemHovered()) {
    const ParamInfo* core = core_parameter(p.pointer);
    if (core && core->doc[0]) ImGui::SetTooltip("%s: %s%s%s", core->key, core->doc, p.help[0] ? "\n" : "", p.help);
    else if (p.help[0]) ImGui::SetTooltip("%s", p.help);
  }
  return std::nullopt;
}

// A 3-vector key edited by dragging; returns the new value.
std::optional<json> vec3_widget(const char* label, const json& value, float speed) {
  double v[3] = {0, 0, 0};
  if (value.is_array() && value.size() == 3)
    for (int i = 0; i < 3; ++i) v[i] = value[size_t(i)].get<double>();
  if (ImGui::DragScalarN(label, ImGuiDataType_Double, v, 3, speed, nullptr, nullptr, "%.3f"))
    return json::array({v[0], v[1], v[2]});
  return std::nullopt;
}

std::optional<json> real_widget(const char* label, const json& value, double lo, double hi, bool log = false) {
  ParameterSpec p{"", label, ParameterSpec::Kind::real, lo, hi, log};
  return parameter_widget(p, value);
}

std::string fmt_pct(double fraction) {
  char s[32];
  std::snprintf(s, sizeof s, "%.1f%%", 100 * fraction);
  return s;
}

double extent_of(const Aabb& b) { return std::max(1e-6, double(b.size().norm())); }

}  // namespace

float bottom_strip_height() { return 120.f; }

Action add_field(FieldType type, const Aabb& bounds) {
  const std::string label = std::string("Add ") + field_type_name(type) + " field";
  return {label, [type, bounds, label](EditorState& s) {
            FieldSpec f;
            f.type = type;
            const Vec3d centre = ((bounds.min + bounds.max) * 0.5f).cast<double>();
            const double extent = extent_of(bounds);
            f.region.global = false;
            f.region.center = centre;
            f.region.radius = 0.35 * extent;
            f.region.falloff = 0.15 * extent;
            // Deflects the scene by a few % of its size under the project's reading, coefficients
            // and density (cine/physics/force_scale.h: a fixed force is right for one reading only).
            const PhysicsParams& physics = s.doc.project.model.physics;
            f.strength = new_field_strength(physics, s.scene ? mean_gaussian_mass(*s.scene, physics.mass) : 0.0, extent);
            switch (type) {
              case FieldType::wind: f.direction = Vec3d(1, 0, 0), f.gust = 0.5; break;
              case FieldType::spiral: f.center = centre, f.axis = Vec3d(0, 0, 1); break;
              case FieldType::oscillatory: f.direction = Vec3d(0, 1, 0), f.frequency = 0.5; break;
              case FieldType::noise: f.noise_scale = 0.2 * extent, f.frequency = 0.5; break;
              case FieldType::painted: break;
            }
            edit(label, [f](Project& p) { p.model.fields.push_back(f); }).apply(s);
            s.doc.selection = {Selection::Kind::field, int(s.doc.project.model.fields.size()) - 1};
          }};
}

Action add_anchor(AnchorRegion::Shape shape, const Aabb& bounds) {
  return {"Add anchor", [shape, bounds](EditorState& s) {
            AnchorRegion a;
            a.shape = shape;
            const Vec3d c = ((bounds.min + bounds.max) * 0.5f).cast<double>();
            const Vec3d half = (bounds.max - bounds.min).cast<double>() * 0.15;
            // Near the bottom of the scene along its up axis: where a pot or a trunk stands.
            const Vec3d up = s.doc.project.camera.up.cast<double>().normalized();
            const Vec3d low = c - up * (0.35 * (bounds.max - bounds.min).cast<double>().dot(up.cwiseAbs()));
            a.min = low - half, a.max = low + half;
            a.center = low, a.radius = half.norm();
            edit("Add anchor", [a](Project& p) { p.model.anchors.push_back(a); }).apply(s);
            s.doc.selection = {Selection::Kind::anchor, int(s.doc.project.model.anchors.size()) - 1};
          }};
}

Action remove_selected() {
  return {"Remove", [](EditorState& s) {
            const Selection sel = s.doc.selection;
            if (sel.kind == Selection::Kind::field && sel.index >= 0 && sel.index < int(s.doc.project.model.fields.size()))
              edit("Remove field", [i = sel.index](Project& p) { p.model.fields.erase(p.model.fields.begin() + i); }).apply(s);
            else if (sel.kind == Selection::Kind::anchor && sel.index >= 0 &&
                     sel.index < int(s.doc.project.model.anchors.size()))
              edit("Remove anchor", [i = sel.index](Project& p) { p.model.anchors.erase(p.model.anchors.begin() + i); }).apply(s);
            else if (sel.kind == Selection::Kind::arrow)
              delete_arrow(sel.index, sel.arrow, s.scene ? double(s.scene->bounds().size().norm()) : 1.0).apply(s);
            else
              return;
            s.doc.selection = {};
          }};
}

std::vector<Action> main_menu(const EditorState& s, UiState& ui) {
  std::vector<Action> out;
  if (!ImGui::BeginMainMenuBar()) return out;
  const Aabb bounds = s.scene ? s.scene->bounds() : Aabb{};
  if (ImGui::BeginMenu("File")) {
    if (ImGui::MenuItem("New project from scene...")) {
      ui.picker.show("New project from scene", s.scene_path.empty() ? fs::current_path() : s.scene_path.parent_path(),
                     {".ply", ".spz", ".splat", ".ksplat"}, true);
      ui.pick = UiState::Pick::open;
    }
    if (ImGui::MenuItem("Open...", "Ctrl+O")) {
      ui.picker.show("Open scene or project", s.path.empty() ? fs::current_path() : s.path.parent_path(), kOpenSuffixes,
                     true);
      ui.pick = UiState::Pick::open;
    }
    // A reconstruction from posed images; the finished scene opens as a new document.
    ImGui::MenuItem("Open dataset...", nullptr, &ui.show_open_dataset);
    if (ImGui::BeginMenu("Open recent", !ui.recent.empty())) {
      for (const auto& r : ui.recent)
        if (ImGui::MenuItem(r.c_str())) out.push_back(open_path(r));
      ImGui::EndMenu();
    }
    ImGui::Separator();
    if (ImGui::MenuItem("Save", "Ctrl+S", false, s.has_document())) {
      if (s.path.empty()) ui.picker.show("Save project as", fs::current_path() / "untitled.cine.json", {".cine.json"}, false),
                          ui.pick = UiState::Pick::save_as;
      else out.push_back(save());
    }
    if (ImGui::MenuItem("Save as...", nullptr, false, s.has_document())) {
      ui.picker.show("Save project as", s.path.empty() ? fs::current_path() / "untitled.cine.json" : s.path,
                     {".cine.json"}, false);
      ui.pick = UiState::Pick::save_as;
    }
    ImGui::MenuItem("Export...", "Ctrl+E", &ui.show_export, s.has_document());
    ImGui::Separator();
    if (ImGui::MenuItem("Quit", "Ctrl+Q")) {
      if (s.dirty()) ui.confirm_quit = true;
      else ui.quit = true;
    }
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Edit")) {
    const std::string u = s.undo_labels.empty() ? "Undo" : "Undo " + s.undo_labels.back();
    const std::string r = s.redo_labels.empty() ? "Redo" : "Redo " + s.redo_labels.back();
    if (ImGui::MenuItem(u.c_str(), "Ctrl+Z", false, s.history.can_undo())) out.push_back(undo());
    if (ImGui::MenuItem(r.c_str(), "Ctrl+Shift+Z", false, s.history.can_redo())) out.push_back(redo());
    ImGui::Separator();
    if (ImGui::MenuItem("Remove selected", "Delete", false, s.doc.selection.kind != Selection::Kind::none))
      out.push_back(remove_selected());
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Add", s.has_document())) {
    for (FieldType t : {FieldType::wind, FieldType::spiral, FieldType::oscillatory, FieldType::noise}) {
      const std::string label = std::string(field_type_name(t)) + " field";
      if (ImGui::MenuItem(label.c_str())) out.push_back(add_field(t, bounds));
    }
    ImGui::Separator();
    if (ImGui::MenuItem("box anchor")) out.push_back(add_anchor(AnchorRegion::Shape::box, bounds));
    if (ImGui::MenuItem("sphere anchor")) out.push_back(add_anchor(AnchorRegion::Shape::sphere, bounds));
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("View")) {
    bool handles = s.view.show_handles;
    if (ImGui::MenuItem("Field handles", nullptr, &handles))
      out.push_back({"", [handles](EditorState& st) { st.view.show_handles = handles; }});
    if (ImGui::BeginMenu("Preview resolution")) {
      for (float f : {0.25f, 0.35f, 0.5f, 0.75f, 1.f}) {
        char label[32];
        std::snprintf(label, sizeof label, "%.0f%% of the viewport", 100 * f);
        if (ImGui::MenuItem(label, nullptr, s.view.preview_scale == f))
          out.push_back({"", [f](EditorState& st) { st.view.preview_scale = f; }});
      }
      ImGui::EndMenu();
    }
    if (ImGui::MenuItem("Frame all", "F"))
      out.push_back({"", [](EditorState& st) { st.view.orbit = st.view.home; }});
    if (ImGui::MenuItem("Frame selection", "Shift+F", false, s.doc.selection.kind != Selection::Kind::none))
      out.push_back(frame_selection());
    ImGui::Separator();
    for (int m = 0; m < kViewModeCount; ++m) {
      const std::string key = std::to_string(m + 1);
      if (ImGui::MenuItem(view_mode_name(ViewMode(m)), key.c_str(), s.view.mode == ViewMode(m)))
        out.push_back(set_view_mode(ViewMode(m)));
    }
    ImGui::EndMenu();
  }
  ImGui::EndMainMenuBar();
  return out;
}

std::vector<Action> dialogs(const EditorState& s, UiState& ui) {
  std::vector<Action> out;
  if (auto chosen = file_picker(ui.picker)) {
    if (ui.pick == UiState::Pick::open) out.push_back(open_path(*chosen));
    if (ui.pick == UiState::Pick::save_as) {
      fs::path p = *chosen;
      if (p.extension() != ".json") p += ".cine.json";
      out.push_back(save_as(p));
    }
    if (ui.pick == UiState::Pick::export_path) ui.export_form.path = chosen->string(), ui.export_form.path_from_project = false;
    ui.pick = UiState::Pick::none;
  }
  if (ui.confirm_quit) ImGui::OpenPopup("Unsaved changes");
  if (ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::Text("%s has unsaved changes.", s.path.empty() ? "The untitled project" : s.path.filename().string().c_str());
    if (ImGui::Button("Save and quit")) {
      if (s.path.empty()) {
        ui.picker.show("Save project as", fs::current_path() / "untitled.cine.json", {".cine.json"}, false);
        ui.pick = UiState::Pick::save_as;
      } else {
        out.push_back(save());
        ui.quit = true;
      }
      ui.confirm_quit = false;
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Quit without saving")) ui.quit = true, ui.confirm_quit = false, ImGui::CloseCurrentPopup();
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) ui.confirm_quit = false, ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
  if (ui.recovery) ImGui::OpenPopup("Recover unsaved changes?");
  if (ImGui::BeginPopupModal("Recover unsaved changes?", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::Text("An autosave newer than the project was left by a session that did not end:");
    ImGui::TextDisabled("%s", ui.recovery ? ui.recovery->string().c_str() : "");
    if (ImGui::Button("Recover")) out.push_back(recover(*ui.recovery)), ui.recovery.reset(), ImGui::CloseCurrentPopup();
    ImGui::SameLine();
    if (ImGui::Button("Discard")) {
      std::error_code ec;
      fs::remove(*ui.recovery, ec);
      ui.recovery.reset();
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
  return out;
}

std::vector<Action> shortcuts(const EditorState& s, UiState& ui) {
  std::vector<Action> out;
  const ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput) return out;
  // The GLFW backend indexes KeysDown by GLFW key codes, which are ASCII for letters and space.
  auto pressed = [](int key) { return ImGui::IsKeyPressed(key, false); };
  if (io.KeyCtrl && pressed('Z')) out.push_back(io.KeyShift ? redo() : undo());
  if (io.KeyCtrl && pressed('Y')) out.push_back(redo());
  if (io.KeyCtrl && pressed('S') && s.has_document()) {
    if (s.path.empty()) ui.picker.show("Save project as", fs::current_path() / "untitled.cine.json", {".cine.json"}, false),
                        ui.pick = UiState::Pick::save_as;
    else out.push_back(save());
  }
  if (io.KeyCtrl && pressed('O')) {
    ui.picker.show("Open scene or project", s.path.empty() ? fs::current_path() : s.path.parent_path(), kOpenSuffixes, true);
    ui.pick = UiState::Pick::open;
  }
  if (io.KeyCtrl && pressed('E') && s.has_document()) ui.show_export = true;
  if (io.KeyCtrl && pressed('Q')) (s.dirty() ? ui.confirm_quit : ui.quit) = true;
  if (!io.KeyCtrl && pressed(' ')) ui.playing = !ui.playing;
  if (!io.KeyCtrl && !io.KeyShift && pressed('F')) out.push_back({"", [](EditorState& st) { st.view.orbit = st.view.home; }});
  if (!io.KeyCtrl && io.KeyShift && pressed('F')) out.push_back(frame_selection());
  for (int m = 0; m < kViewModeCount; ++m)
    if (!io.KeyCtrl && pressed('1' + m)) out.push_back(set_view_mode(ViewMode(m)));
  if (pressed(ImGui::GetKeyIndex(ImGuiKey_Delete))) out.push_back(remove_selected());
  if (!io.KeyCtrl && pressed('B')) ui.brush.on = !ui.brush.on, ui.arrow_tool = ui.arrow_tool && !ui.brush.on;
  if (!io.KeyCtrl && pressed('[')) ui.brush.radius = brush_radius_step(ui.brush.radius, -1);
  if (!io.KeyCtrl && pressed(']')) ui.brush.radius = brush_radius_step(ui.brush.radius, 1);
  return out;
}

std::vector<Action> parameter_panel(const EditorState& s, const PreviewInfo& info) {
  std::vector<Action> out;
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(0, ImGui::GetFrameHeight()), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(kSideWidth, vp->Size.y - ImGui::GetFrameHeight() - bottom_strip_height()), ImGuiCond_Always);
  ImGui::Begin("Parameters", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  if (!s.has_document()) {
    ImGui::TextWrapped("No document: File > Open a scene (.ply, .spz, .splat) or a project (.cine.json).");
    ImGui::End();
    return out;
  }
  ImGui::PushItemWidth(150);
  const json j = project_to_json(s.doc.project);
  const char* group = "";
  bool open = false;
  for (const ParameterSpec& p : parameter_specs()) {
    if (std::strcmp(group, p.group) != 0) {
      group = p.group;
      open = ImGui::CollapsingHeader(group, std::strcmp(group, "Ablations") ? ImGuiTreeNodeFlags_DefaultOpen : 0);
    }
    if (!open || !parameter_shown(p, j)) continue;
    const json::json_pointer ptr(p.pointer);
    auto v = parameter_widget(p, j.contains(ptr) ? j.at(ptr) : json());
    if (v) out.push_back(set_key(p.pointer, *v, ImGui::GetItemID()));
    if (std::strcmp(p.pointer, "/clustering/voxel_size") == 0) {
      // "auto": the cheapest voxel size and sub-steps under the tolerance (physics.md, Model size).
      bool automatic = s.doc.project.model.clustering.voxel_size < 0;
      if (ImGui::Checkbox("auto size (cheapest under tolerance)", &automatic))
        out.push_back(set_key(p.pointer, automatic ? json("auto") : json(0.0), ImGui::GetItemID()));
      if (info.has_loop) {
        // Where the current settings sit: count, estimated error, simulation time per loop.
        ImGui::Indent();
        hint_text("-> %zu clusters of %zu Gaussians", info.clusters, info.gaussians);
        if (info.estimated_error >= 0)
          hint_text("est. error %.1f%% of the motion%s", 100 * info.estimated_error,
                    info.auto_sized ? (" (tolerance " + fmt_pct(info.tolerance) + ")").c_str() : "");
        else
          hint_text("est. error: estimating...");
        hint_text("simulation %.2f s per loop, %d sub-step%s", info.simulate_s, info.steps_per_frame,
                  info.steps_per_frame == 1 ? "" : "s");
        if (ImGui::IsItemHovered())
          ImGui::SetTooltip("Measured on the last loop preview: simulating the loop (and its secondary motion), "
                            "not rendering it");
        ImGui::Unindent();
      }
    }
    if (std::strcmp(p.pointer, "/physics/C_zeta") == 0) {
      // Absolute k / zeta instead of eq. 24's coefficients.
      const PhysicsParams& ph = s.doc.project.model.physics;
      bool absolute = ph.stiffness >= 0;
      if (ImGui::Checkbox("absolute k, zeta", &absolute))
        out.push_back(edit(absolute ? "Absolute k, zeta" : "k, zeta from C_k, C_zeta", [absolute](Project& pr) {
          PhysicsParams& q = pr.model.physics;
          q.stiffness = absolute ? q.k() : -1.0;
          q.damping = absolute ? q.zeta() : -1.0;
        }));
      if (absolute) {
        if (auto k = real_widget("k", j["physics"]["stiffness"], 1e-6, 1e3, true))
          out.push_back(set_key("/physics/stiffness", *k, ImGui::GetItemID()));
        if (auto z = real_widget("zeta", j["physics"]["damping"], 1e-6, 1e3, true))
          out.push_back(set_key("/physics/damping", *z, ImGui::GetItemID()));
      } else {
        ImGui::TextDisabled("  k = %.4g, zeta = %.4g", ph.k(), ph.zeta());
      }
    }
  }
  ImGui::PopItemWidth();
  ImGui::End();
  return out;
}

std::vector<Action> fields_panel(const EditorState& s, UiState& ui) {
  std::vector<Action> out;
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(vp->Size.x - kSideWidth, ImGui::GetFrameHeight()), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(kSideWidth, vp->Size.y - ImGui::GetFrameHeight() - bottom_strip_height()), ImGuiCond_Always);
  ImGui::Begin("Forces and anchors", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  if (!s.has_document()) {
    ImGui::End();
    return out;
  }
  const auto& fields = s.doc.project.model.fields;
  const auto& anchors = s.doc.project.model.anchors;
  ui.hidden_fields.resize(fields.size(), 0);
  const Aabb bounds = s.scene->bounds();
  if (ImGui::Button("+ wind")) out.push_back(add_field(FieldType::wind, bounds));
  ImGui::SameLine();
  if (ImGui::Button("+ spiral")) out.push_back(add_field(FieldType::spiral, bounds));
  ImGui::SameLine();
  if (ImGui::Button("+ oscillatory")) out.push_back(add_field(FieldType::oscillatory, bounds));
  ImGui::SameLine();
  if (ImGui::Button("+ noise")) out.push_back(add_field(FieldType::noise, bounds));
  if (ImGui::Checkbox("Paint arrows (drag on the scene)", &ui.arrow_tool) && ui.arrow_tool) ui.brush.on = false;
  if (ui.arrow_tool) {
    ImGui::SameLine();
    ImGui::Checkbox("stroke", &ui.arrows.stroke);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("a drag places an arrow every 'spacing' pixels along its path");
    if (ui.arrows.stroke) {
      ImGui::SetNextItemWidth(170);
      ImGui::SliderFloat("spacing px", &ui.arrows.spacing, kArrowSpacingMin, kArrowSpacingMax, "%.0f",
                         ImGuiSliderFlags_AlwaysClamp | ImGuiSliderFlags_Logarithmic);
      ImGui::SameLine();
      ImGui::Checkbox("on surface", &ui.arrows.on_surface);
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip("each arrow's head on the splats under the stroke (off: in the view plane at its tail's depth)");
    }
  }
  if (ImGui::Checkbox("Freeze brush (B)", &ui.brush.on) && ui.brush.on) ui.arrow_tool = false;
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("drag on the scene to freeze the Gaussians under the brush; hold Alt to erase");
  if (ui.brush.on) {
    ImGui::SameLine();
    ImGui::Checkbox("erase (Alt)", &ui.brush.erase);
    ImGui::SetNextItemWidth(170);
    ImGui::SliderFloat("radius px ([ ])", &ui.brush.radius, kBrushRadiusMin, kBrushRadiusMax, "%.0f",
                       ImGuiSliderFlags_AlwaysClamp | ImGuiSliderFlags_Logarithmic);
  }
  const size_t frozen = s.doc.project.model.anchor_mask.count();
  if (frozen > 0) {
    ImGui::TextDisabled("%zu Gaussians frozen by the brush", frozen);
    ImGui::SameLine();
    if (ImGui::SmallButton("clear")) out.push_back(clear_frozen());
  } else if (ui.brush.on) {
    ImGui::TextDisabled("no Gaussians frozen by the brush yet");
  }
  for (size_t i = 0; i < fields.size(); ++i) {
    ImGui::PushID(int(i));
    bool visible = !ui.hidden_fields[i];
    if (ImGui::Checkbox("##visible", &visible)) ui.hidden_fields[i] = !visible;
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("show the field's handles in the viewport");
    ImGui::SameLine();
    const Selection me{Selection::Kind::field, int(i)};
    char label[64];
    std::snprintf(label, sizeof label, "field %zu: %s", i, field_type_name(fields[i].type));
    if (ImGui::Selectable(label, s.doc.selection == me)) out.push_back(select(me));
    ImGui::PopID();
  }
  for (size_t i = 0; i < anchors.size(); ++i) {
    ImGui::PushID(1000 + int(i));
    const Selection me{Selection::Kind::anchor, int(i)};
    char label[64];
    std::snprintf(label, sizeof label, "anchor %zu: %s", i, anchors[i].shape == AnchorRegion::Shape::box ? "box" : "sphere");
    if (ImGui::Selectable(label, s.doc.selection == me)) out.push_back(select(me));
    ImGui::PopID();
  }
  for (Action& a : arrow_panel(s)) out.push_back(std::move(a));
  ImGui::Separator();
  const json j = project_to_json(s.doc.project);
  const Selection sel = s.doc.selection;
  const double extent = extent_of(bounds);
  ImGui::PushItemWidth(170);
  auto key = [&](const std::string& base, const char* name, std::optional<json> v) {
    if (v) out.push_back(set_key(base + "/" + name, *v, ImGui::GetItemID()));
  };
  if (sel.kind == Selection::Kind::field && sel.index < int(fields.size())) {
    const std::string base = "/fields/" + std::to_string(sel.index);
    const json& f = j["fields"][size_t(sel.index)];
    const FieldSpec& spec = fields[size_t(sel.index)];
    ImGui::Text("%s field", field_type_name(spec.type));
    key(base, "strength", real_widget("strength", f["strength"], 1e-5, 0.1, true));
    switch (spec.type) {
      case FieldType::wind:
        key(base, "direction", vec3_widget("direction", f["direction"], 0.01f));
        key(base, "gust", real_widget("gust", f["gust"], 0, 2));
        key(base, "gust_frequency", real_widget("gust frequency (Hz)", f["gust_frequency"], 0.01, 5, true));
        key(base, "gust_wavelength", real_widget("gust wavelength", f["gust_wavelength"], 0, extent));
        break;
      case FieldType::spiral:
        key(base, "center", vec3_widget("centre", f["center"], float(0.005 * extent)));
        key(base, "axis", vec3_widget("axis", f["axis"], 0.01f));
        key(base, "tangential", real_widget("tangential", f["tangential"], -2, 2));
        key(base, "radial", real_widget("radial", f["radial"], -2, 2));
        key(base, "axial", real_widget("axial", f["axial"], -2, 2));
        break;
      case FieldType::oscillatory:
        key(base, "direction", vec3_widget("direction", f["direction"], 0.01f));
        key(base, "frequency", real_widget("frequency (Hz)", f["frequency"], 0.01, 5, true));
        key(base, "phase", real_widget("phase (rad)", f["phase"], 0, 6.2832));
        key(base, "wavelength", real_widget("wavelength", f["wavelength"], 0, extent));
        break;
      case FieldType::noise:
        key(base, "noise_scale", real_widget("noise cell", f["noise_scale"], 0.001 * extent, extent, true));
        key(base, "frequency", real_widget("frequency (Hz)", f["frequency"], 0.01, 5, true));
        break;
      case FieldType::painted: {
        ImGui::TextDisabled("%zu arrows", spec.arrows.size());
        // The fit runs on the preview's worker when the arrows or these change (the old loop plays meanwhile).
        const std::string cur = painted_fit_name(spec.fit);
        if (ImGui::BeginCombo("fit", cur.c_str())) {
          for (const char* n : {"rbf", "mlp"})
            if (ImGui::Selectable(n, cur == n)) out.push_back(set_key(base + "/fit", n));
          ImGui::EndCombo();
        }
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("rbf: radial basis functions (instant); mlp: the paper's network, fitted in the background");
        if (spec.fit == PaintedFit::mlp) {
          ParameterSpec it{"", "MLP iterations", ParameterSpec::Kind::integer, 50, 20000, true};
          key(base, "mlp_iterations", parameter_widget(it, f["mlp_iterations"]));
        }
        break;
      }
    }
    bool global = spec.region.global;
    if (ImGui::Checkbox("everywhere (no region)", &global))
      out.push_back(edit(global ? "Field everywhere" : "Field in a region",
                         [i = sel.index, global](Project& p) { p.model.fields[size_t(i)].region.global = global; }));
    if (!global) {
      key(base + "/region", "center", vec3_widget("region centre", f["region"]["center"], float(0.005 * extent)));
      key(base + "/region", "radius", real_widget("region radius", f["region"]["radius"], 0, extent));
      key(base + "/region", "falloff", real_widget("region falloff", f["region"]["falloff"], 0, extent));
    }
    if (ImGui::Button("Remove field")) out.push_back(remove_selected());
  } else if (sel.kind == Selection::Kind::anchor && sel.index < int(anchors.size())) {
    const std::string base = "/anchors/" + std::to_string(sel.index);
    const json& a = j["anchors"][size_t(sel.index)];
    if (anchors[size_t(sel.index)].shape == AnchorRegion::Shape::box) {
      key(base, "min", vec3_widget("min", a["min"], float(0.005 * extent)));
      key(base, "max", vec3_widget("max", a["max"], float(0.005 * extent)));
    } else {
      key(base, "center", vec3_widget("centre", a["center"], float(0.005 * extent)));
      key(base, "radius", real_widget("radius", a["radius"], 0, extent));
    }
    if (ImGui::Button("Remove anchor")) out.push_back(remove_selected());
  } else {
    hint_text("Select a field or an anchor, or add one (Add menu).");
  }
  ImGui::PopItemWidth();
  ImGui::End();
  return out;
}

std::vector<Action> timeline_panel(const EditorState& s, UiState& ui, const PreviewInfo& info) {
  std::vector<Action> out;
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  const float h = bottom_strip_height();
  ImGui::SetNextWindowPos(ImVec2(0, vp->Size.y - h), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(vp->Size.x, h), ImGuiCond_Always);
  ImGui::Begin("Timeline", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  if (ImGui::Button(ui.playing ? "Pause" : "Play", ImVec2(70, 0))) ui.playing = !ui.playing;
  ImGui::SameLine();
  const int last = std::max(info.frames - 1, 0);
  int frame = std::clamp(ui.frame, 0, last);
  ImGui::SetNextItemWidth(vp->Size.x * 0.45f);
  if (ImGui::SliderInt("##frame", &frame, 0, last, "frame %d")) {
    ui.frame = frame;
    ui.play_time = info.fps > 0 ? frame / info.fps : 0;
  }
  if (ImGui::IsItemActive()) ui.playing = false;  // scrubbing pauses
  ImGui::SameLine();
  ImGui::Text("%d / %d", frame, info.frames);
  if (s.has_document()) {
    const json j = project_to_json(s.doc.project);
    ImGui::SameLine();
    ImGui::SetNextItemWidth(110);
    int frames = j["loop"]["frames"].get<int>();
    if (ImGui::InputInt("frames", &frames, 4, 24)) out.push_back(set_key("/loop/frames", std::clamp(frames, 2, 100000), ImGui::GetItemID()));
    ImGui::SameLine();
    ImGui::SetNextItemWidth(110);
    double fps = j["loop"]["fps"].get<double>();
    const double step = 1, fast = 6;
    if (ImGui::InputScalar("fps", ImGuiDataType_Double, &fps, &step, &fast, "%.0f"))
      out.push_back(set_key("/loop/fps", std::clamp(fps, 1.0, 1000.0), ImGui::GetItemID()));
  }
  const PreviewStatus& st = info.status;
  if (st.busy && st.fitting) {  // no count to show: a bar that sweeps while the fit runs
    ImGui::ProgressBar(float(std::fmod(ImGui::GetTime(), 1.0)), ImVec2(300, 0), "fitting the painted field");
    ImGui::SameLine();
  } else if (st.busy) {
    char overlay[64];
    std::snprintf(overlay, sizeof overlay, info.draft ? "first look; settling %d / %d" : "simulating %d / %d", st.done,
                  st.total);
    ImGui::ProgressBar(st.total > 0 ? float(st.done) / float(st.total) : 0.f, ImVec2(300, 0), overlay);
    ImGui::SameLine();
  } else if (info.has_loop) {
    ImGui::Text("loop ready %.2f s after the change", info.latency_s);
    ImGui::SameLine();
  }
  ImGui::Text("  view %.0f ms  ui %.1f fps", info.render_ms, info.ui_fps);
  status_bar(s, info);
  ImGui::End();
  return out;
}

void status_bar(const EditorState& s, const PreviewInfo& info) {
  if (!info.status.error.empty()) error_text("Preview: " + info.status.error + " (showing the last good loop)");
  if (!s.message.text.empty()) {
    if (s.message.error) error_text(s.message.text);
    else ImGui::TextDisabled("%s", s.message.text.c_str());
  }
}

}  // namespace cine::ui
