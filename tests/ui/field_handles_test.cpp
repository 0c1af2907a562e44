// Viewport handles as plain data: where they are, what a drag does, and the world <-> window
// mapping they are dragged through.
#include "cine/ui/field_handles.h"

#include <gtest/gtest.h>

#include "cine/ui/editor_panels.h"

namespace {

using cine::ui::Handle;

TEST(ViewProjection, WindowAndWorldAreInverse) {
  cine::ui::ViewProjection v;
  v.camera = cine::Camera::look_at({2, 1, 1}, {0, 0, 0}, {0, 0, 1}, 40.f, 300, 200);
  v.origin = Eigen::Vector2f(340, 20);
  v.scale = 2.f;
  const Eigen::Vector3f p(0.1f, -0.2f, 0.3f);
  auto w = v.to_window(p);
  ASSERT_TRUE(w);
  EXPECT_LT((v.to_world(*w, v.depth(p)) - p).norm(), 1e-5f);
  // The target projects to the image centre.
  auto c = v.to_window(Eigen::Vector3f::Zero());
  EXPECT_NEAR(c->x(), 340 + 2 * 150, 1e-3f);
  EXPECT_NEAR(c->y(), 20 + 2 * 100, 1e-3f);
  EXPECT_FALSE(v.to_window(Eigen::Vector3f(4, 2, 2)));  // behind the camera
}

TEST(FieldHandles, DraggingHandlesEditsTheFieldInOneStep) {
  cine::ui::EditorState s;
  s.scene = std::make_shared<const cine::SplatScene>();
  const cine::Aabb bounds{Eigen::Vector3f(-1, -1, 0), Eigen::Vector3f(1, 1, 2)};
  cine::ui::add_field(cine::FieldType::wind, bounds).apply(s);
  ASSERT_EQ(s.doc.project.model.fields.size(), 1u);
  EXPECT_EQ(s.doc.selection.kind, cine::ui::Selection::Kind::field);
  const Eigen::Vector3f right = Eigen::Vector3f::UnitY();
  auto handles = cine::ui::handles_of(s.doc.project, {}, bounds, right, 0.5f);
  ASSERT_EQ(handles.size(), 3u);  // region centre, region radius, direction
  EXPECT_EQ(handles[0].kind, Handle::Kind::region_center);
  EXPECT_EQ(handles[2].kind, Handle::Kind::direction_tip);
  EXPECT_LT((handles[2].world - (handles[0].world + 0.5f * Eigen::Vector3f::UnitX())).norm(), 1e-6f);
  // Hidden fields have no handles.
  EXPECT_TRUE(cine::ui::handles_of(s.doc.project, {1}, bounds, right, 0.5f).empty());

  const size_t steps = s.history.undo_count();
  const uint64_t gesture = 7;
  cine::ui::drag_handle(handles[2], handles[0].world + Eigen::Vector3f(0, 0.3f, 0), gesture).apply(s);
  cine::ui::drag_handle(handles[2], handles[0].world + Eigen::Vector3f(0, 0, 2.f), gesture).apply(s);
  EXPECT_LT((s.doc.project.model.fields[0].direction - cine::Vec3d(0, 0, 1)).norm(), 1e-6);
  cine::ui::drag_handle(handles[1], handles[0].world + Eigen::Vector3f(0, 0.8f, 0), gesture).apply(s);
  EXPECT_NEAR(s.doc.project.model.fields[0].region.radius, 0.8, 1e-6);
  EXPECT_EQ(s.history.undo_count(), steps + 1);
  cine::ui::undo().apply(s);
  EXPECT_LT((s.doc.project.model.fields[0].direction - cine::Vec3d(1, 0, 0)).norm(), 1e-9);
}

TEST(FieldHandles, AnchorsMoveAndResize) {
  cine::ui::EditorState s;
  s.scene = std::make_shared<const cine::SplatScene>();
  const cine::Aabb bounds{Eigen::Vector3f(-1, -1, 0), Eigen::Vector3f(1, 1, 2)};
  cine::ui::add_anchor(cine::AnchorRegion::Shape::box, bounds).apply(s);
  auto handles = cine::ui::handles_of(s.doc.project, {}, bounds, Eigen::Vector3f::UnitX(), 0.5f);
  ASSERT_EQ(handles.size(), 2u);
  cine::ui::drag_handle(handles[0], Eigen::Vector3f(0.5f, 0, 0.5f), 1).apply(s);
  const auto& a = s.doc.project.model.anchors[0];
  EXPECT_LT(((a.min + a.max) * 0.5 - cine::Vec3d(0.5, 0, 0.5)).norm(), 1e-6);
  cine::ui::remove_selected().apply(s);
  EXPECT_TRUE(s.doc.project.model.anchors.empty());
}

}  // namespace
