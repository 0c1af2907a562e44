// The freeze brush's edit without a window: a stroke's Gaussians go into the project's anchor mask
// as one undo step; erasing takes them out; a stroke over nothing, or one that changes nothing,
// leaves a message and no step; the radius keys stay within the limits.
#include "cine/ui/freeze_brush.h"

#include <gtest/gtest.h>

namespace {

using cine::ui::EditorState;

EditorState with_scene(size_t n) {
  EditorState s;
  auto scene = std::make_shared<cine::SplatScene>();
  scene->resize(n, 0);
  s.scene = scene;
  return s;
}

TEST(FreezeBrush, AStrokeIsOneUndoStepOfTheAnchorMask) {
  EditorState s = with_scene(50);
  cine::ui::freeze_gaussians({3, 4, 5, 9}, false).apply(s);
  EXPECT_EQ(s.doc.project.model.anchor_mask, (cine::AnchorMask{50, {{3, 6}, {9, 10}}}));
  EXPECT_EQ(s.history.undo_count(), 1u);
  EXPECT_EQ(s.undo_labels.back(), "Freeze brush");
  EXPECT_FALSE(s.message.error);
  cine::ui::freeze_gaussians({6, 7}, false).apply(s);
  EXPECT_EQ(s.doc.project.model.anchor_mask.ranges, (std::vector<cine::IndexRange>{{3, 8}, {9, 10}}));
  cine::ui::freeze_gaussians({4, 9}, true).apply(s);  // erase
  EXPECT_EQ(s.doc.project.model.anchor_mask.ranges, (std::vector<cine::IndexRange>{{3, 4}, {5, 8}}));
  EXPECT_EQ(s.undo_labels.back(), "Erase frozen");
  EXPECT_EQ(s.history.undo_count(), 3u);
  cine::ui::undo().apply(s);
  cine::ui::undo().apply(s);
  EXPECT_EQ(s.doc.project.model.anchor_mask.ranges, (std::vector<cine::IndexRange>{{3, 6}, {9, 10}}));
  cine::ui::undo().apply(s);
  EXPECT_TRUE(s.doc.project.model.anchor_mask.empty());
  EXPECT_FALSE(s.dirty());
}

TEST(FreezeBrush, EmptyOrIdleStrokesChangeNothing) {
  EditorState s = with_scene(50);
  const uint64_t before = s.change_count;
  cine::ui::freeze_gaussians({}, false).apply(s);
  EXPECT_TRUE(s.message.error);
  EXPECT_NE(s.message.text.find("Nothing under the brush"), std::string::npos);
  EXPECT_EQ(s.change_count, before);
  EXPECT_FALSE(s.history.can_undo());
  cine::ui::freeze_gaussians({1, 2}, true).apply(s);  // erase where nothing is frozen
  EXPECT_NE(s.message.text.find("erased nothing"), std::string::npos);
  EXPECT_FALSE(s.history.can_undo());
  cine::ui::freeze_gaussians({1, 2}, false).apply(s);
  cine::ui::freeze_gaussians({2, 1}, false).apply(s);  // frozen already
  EXPECT_NE(s.message.text.find("froze nothing new"), std::string::npos);
  EXPECT_EQ(s.history.undo_count(), 1u);
  cine::ui::clear_frozen().apply(s);
  EXPECT_TRUE(s.doc.project.model.anchor_mask.empty());
  EXPECT_EQ(s.history.undo_count(), 2u);
}

TEST(FreezeBrush, RadiusKeysStayWithinTheLimits) {
  EXPECT_FLOAT_EQ(cine::ui::brush_radius_step(20, 1), 25);
  EXPECT_FLOAT_EQ(cine::ui::brush_radius_step(25, -1), 20);
  EXPECT_FLOAT_EQ(cine::ui::brush_radius_step(250, 3), cine::ui::kBrushRadiusMax);
  EXPECT_FLOAT_EQ(cine::ui::brush_radius_step(2.5f, -2), cine::ui::kBrushRadiusMin);
}

}  // namespace
