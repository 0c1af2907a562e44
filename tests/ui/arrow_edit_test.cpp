// Painted arrows after they are placed (cine/ui/arrow_paint.h): a press finds the arrow end under
// it (heads first), dragging the tail moves the arrow, dragging the head re-aims and scales it, and
// deleting removes it (the field with its last arrow); each drag and removal is one undo step.
#include "cine/ui/arrow_paint.h"

#include <gtest/gtest.h>

#include "cine/ui/editor_state.h"
#include "two_gaussian_state.h"

namespace {

using namespace cine::ui;

EditorState with_scene() { return cine::test::two_gaussian_state(); }

const cine::FieldSpec& painted(const EditorState& s) { return s.doc.project.model.fields.at(0); }

TEST(ArrowEdit, TailMovesHeadAimsAndADragIsOneUndoStep) {
  EditorState s = with_scene();
  const double extent = 2 * std::sqrt(3.0);
  apply_actions(s, {add_painted_arrow({0, 0, 0}, {0.5f, 0, 0}, extent), add_painted_arrow({0.5f, 0.5f, 0}, {0.5f, 0.5f, 0.5f}, extent)});
  ASSERT_EQ(painted(s).arrows.size(), 2u);
  const cine::Vec3d centre = painted(s).region.center;

  const ArrowGrab tail{0, 0, ArrowEnd::tail}, head{0, 0, ArrowEnd::head};
  // A drag: three moves of one gesture; the force stays, the region follows the arrows.
  apply_actions(s, {move_arrow(tail, {-0.2f, 0, 0}, extent, 7), move_arrow(tail, {-0.4f, 0, 0}, extent, 7),
                    move_arrow(tail, {-0.6f, 0, 0}, extent, 7), end_gesture()});
  EXPECT_TRUE(painted(s).arrows[0].position.isApprox(cine::Vec3d(-0.6, 0, 0), 1e-6));
  EXPECT_TRUE(painted(s).arrows[0].force.isApprox(cine::Vec3d(0.5, 0, 0), 1e-6));
  EXPECT_FALSE(painted(s).region.center.isApprox(centre));
  EXPECT_TRUE(arrow_end(s.doc.project, head).isApprox(Eigen::Vector3f(-0.1f, 0, 0)));
  // The head: force = head - tail (longer and turned).
  apply_actions(s, {move_arrow(head, {-0.6f, 1.0f, 0}, extent, 8), end_gesture()});
  EXPECT_TRUE(painted(s).arrows[0].force.isApprox(cine::Vec3d(0, 1, 0), 1e-6));
  // Two undos: the aim, then the whole move.
  apply_actions(s, {undo()});
  EXPECT_TRUE(painted(s).arrows[0].force.isApprox(cine::Vec3d(0.5, 0, 0), 1e-6));
  apply_actions(s, {undo()});
  EXPECT_TRUE(painted(s).arrows[0].position.isApprox(cine::Vec3d(0, 0, 0)));
  EXPECT_EQ(painted(s).arrows.size(), 2u);
}

TEST(ArrowEdit, DeletingRemovesTheArrowAndTheFieldWithItsLast) {
  EditorState s = with_scene();
  apply_actions(s, {add_painted_arrow({0, 0, 0}, {0.5f, 0, 0}, 1.0), add_painted_arrow({1, 0, 0}, {1, 0.5f, 0}, 1.0),
                    select({Selection::Kind::arrow, 0, 0})});
  apply_actions(s, {delete_arrow(0, 0, 1.0)});
  ASSERT_EQ(painted(s).arrows.size(), 1u);
  EXPECT_TRUE(painted(s).arrows[0].position.isApprox(cine::Vec3d(1, 0, 0)));
  EXPECT_EQ(s.doc.selection.kind, Selection::Kind::none);
  EXPECT_TRUE(painted(s).region.center.isApprox(cine::Vec3d(1, 0, 0)));  // re-fitted to what is left
  apply_actions(s, {delete_arrow(0, 0, 1.0)});
  EXPECT_TRUE(s.doc.project.model.fields.empty());
  apply_actions(s, {delete_arrow(0, 0, 1.0)});  // nothing left to delete: no step
  apply_actions(s, {undo()});
  ASSERT_EQ(s.doc.project.model.fields.size(), 1u);
  apply_actions(s, {undo()});
  EXPECT_EQ(painted(s).arrows.size(), 2u);
}

TEST(ArrowEdit, APressGrabsTheNearestEndHeadsFirst) {
  cine::Project p;
  cine::FieldSpec f;
  f.type = cine::FieldType::painted;
  f.arrows = {{{0, 0, 0}, {0.02, 0, 0}}, {{0, 0.5, 0}, {0.5, 0, 0}}};
  p.model.fields = {cine::FieldSpec{}, f};  // a wind field first: indices are the project's
  ViewProjection view;
  view.camera = cine::Camera::look_at({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 40.f, 200, 200);
  view.origin = {100, 50};
  view.scale = 2.f;
  const Eigen::Vector2f tail0 = *view.to_window({0, 0, 0}), head0 = *view.to_window({0.02f, 0, 0});
  ASSERT_LT((tail0 - head0).norm(), 9.f);  // a short arrow: both ends under the press
  auto g = grab_arrow(p, view, tail0);
  ASSERT_TRUE(g);
  EXPECT_EQ(g->field, 1);
  EXPECT_EQ(g->arrow, 0);
  EXPECT_EQ(g->end, ArrowEnd::head);
  // The middle of the long arrow's shaft grabs it to move it.
  const Eigen::Vector2f mid = *view.to_window({0.25f, 0.5f, 0});
  g = grab_arrow(p, view, mid);
  ASSERT_TRUE(g);
  EXPECT_EQ(g->arrow, 1);
  EXPECT_EQ(g->end, ArrowEnd::tail);
  EXPECT_FALSE(grab_arrow(p, view, mid + Eigen::Vector2f(0, 60)));
}

TEST(ArrowEdit, PartsBehindTheFramesSurfaceAreTheOnesDimmed) {
  ViewProjection view;
  view.camera = cine::Camera::look_at({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 40.f, 100, 100);
  // A wall at view depth 5 (the world plane z = 0) over the left half of the window, nothing right.
  const DepthAt wall = [](const Eigen::Vector2f& w) -> std::optional<float> {
    if (w.x() < 50.f) return 5.f;
    return std::nullopt;
  };
  const Eigen::Vector3f left_front(-0.5f, 0, 1), left_on(-0.5f, 0, 0.05f), left_behind(-0.5f, 0, -1), right_behind(0.5f, 0, -1);
  ASSERT_LT(view.to_window(left_behind)->x(), 50.f);
  EXPECT_FALSE(behind_surface(view, wall, left_front));
  EXPECT_FALSE(behind_surface(view, wall, left_on));  // on the surface: painted there, shown
  EXPECT_TRUE(behind_surface(view, wall, left_behind));
  EXPECT_FALSE(behind_surface(view, wall, right_behind));  // no surface there
  EXPECT_FALSE(behind_surface(view, {}, left_behind));     // no depth map: nothing hidden
}

}  // namespace

namespace {

cine::ui::ViewProjection looking_down_y() {
  cine::ui::ViewProjection v;
  v.camera = cine::Camera::look_at({0, -5, 0}, {0, 0, 0}, {0, 0, 1}, 40.f, 300, 200);
  return v;
}

TEST(ArrowEdit, AnAxisHoldsTheDraggedEndToThatWorldAxis) {
  const ViewProjection v = looking_down_y();
  const Eigen::Vector3f origin(0.2f, 0.5f, -0.1f);
  // The mouse where a point off the X line shows: the end lands on the line, at the nearest point.
  const Eigen::Vector2f mouse = *v.to_window(Eigen::Vector3f(0.9f, 0.5f, 0.3f));
  for (ArrowAxis axis : {ArrowAxis::x, ArrowAxis::z}) {
    const Eigen::Vector3f p = constrained_point(v, mouse, origin, axis, 5.f);
    const int k = int(axis) - 1;
    for (int c = 0; c < 3; ++c)
      if (c != k) {
        EXPECT_NEAR(p[c], origin[c], 1e-5f) << "axis " << arrow_axis_name(axis);
      }
  }
  // Seen from -Y, the X line through the origin passes under the mouse's column: x matches.
  EXPECT_NEAR(constrained_point(v, mouse, origin, ArrowAxis::x, 5.f).x(), 0.9f, 0.03f);
  // The view plane (no axis): the point at the depth under the mouse.
  EXPECT_TRUE(constrained_point(v, mouse, origin, ArrowAxis::view, 5.5f).isApprox(Eigen::Vector3f(0.9f, 0.5f, 0.3f), 1e-4f));
  // Y points along the view ray: no nearer point, the end stays.
  EXPECT_TRUE(constrained_point(v, *v.to_window({0, 0, 0}), origin, ArrowAxis::y, 5.f).isApprox(origin));
}

TEST(ArrowEdit, AStrokePathIsWalkedByArcLength) {
  StrokePath path;
  path.points = {{0, 0}, {30, 0}, {30, 40}};
  EXPECT_FLOAT_EQ(path.length(), 70.f);
  EXPECT_TRUE(path.at(10).isApprox(Eigen::Vector2f(10, 0)));
  EXPECT_TRUE(path.at(50).isApprox(Eigen::Vector2f(30, 20)));
  EXPECT_TRUE(path.at(500).isApprox(Eigen::Vector2f(30, 40)));
}

TEST(ArrowEdit, AStrokeIsOneUndoStepAndScalingKeepsTheTail) {
  EditorState s = with_scene();
  apply_actions(s, {add_painted_arrows({{{0, 0, 0}, {0.2f, 0, 0}}, {{0.2f, 0, 0}, {0.4f, 0, 0}}, {{0.4f, 0, 0}, {0.4f, 0.2f, 0}}},
                                       1.0, 99)});
  ASSERT_EQ(painted(s).arrows.size(), 3u);
  EXPECT_TRUE(painted(s).arrows[2].force.isApprox(cine::Vec3d(0, 0.2, 0), 1e-6));
  apply_actions(s, {scale_arrow(0, 1, 1.25, 1.0)});
  EXPECT_TRUE(painted(s).arrows[1].position.isApprox(cine::Vec3d(0.2, 0, 0), 1e-6));
  EXPECT_TRUE(painted(s).arrows[1].force.isApprox(cine::Vec3d(0.25, 0, 0), 1e-6));
  apply_actions(s, {undo()});
  EXPECT_TRUE(painted(s).arrows[1].force.isApprox(cine::Vec3d(0.2, 0, 0), 1e-6));
  apply_actions(s, {undo()});  // the whole stroke at once
  EXPECT_TRUE(s.doc.project.model.fields.empty());
}

}  // namespace
