// The editor's document and actions without a window: edits, one drag = one undo step, undo /
// redo, keys checked by the project reader, the unsaved mark.
#include "cine/ui/editor_state.h"

#include <gtest/gtest.h>

namespace {

using cine::ui::EditorState;

EditorState fresh() {
  EditorState s;
  s.scene = std::make_shared<const cine::SplatScene>();
  return s;
}

TEST(EditorState, EditUndoRedoAndTheUnsavedMark) {
  EditorState s = fresh();
  s.path = "/tmp/p.cine.json";
  EXPECT_FALSE(s.dirty());
  EXPECT_EQ(cine::ui::window_title(s), "cinesplat - p.cine.json");
  cine::ui::edit("Set C_k", [](cine::Project& p) { p.model.physics.C_k = 0.5; }).apply(s);
  EXPECT_TRUE(s.dirty());
  EXPECT_EQ(cine::ui::window_title(s), "cinesplat - p.cine.json *");
  EXPECT_EQ(s.doc.project.model.physics.C_k, 0.5);
  cine::ui::undo().apply(s);
  EXPECT_EQ(s.doc.project.model.physics.C_k, 0.01);
  EXPECT_FALSE(s.dirty());  // back at the saved revision
  cine::ui::redo().apply(s);
  EXPECT_EQ(s.doc.project.model.physics.C_k, 0.5);
  EXPECT_TRUE(s.dirty());
  EXPECT_EQ(s.undo_labels.back(), "Set C_k");
  // A new edit clears the redo history.
  cine::ui::undo().apply(s);
  cine::ui::edit("Set C_zeta", [](cine::Project& p) { p.model.physics.C_zeta = 0.2; }).apply(s);
  EXPECT_FALSE(s.history.can_redo());
  cine::ui::redo().apply(s);  // nothing to redo: unchanged
  EXPECT_EQ(s.doc.project.model.physics.C_k, 0.01);
}

TEST(EditorState, EditsOfOneGestureAreOneUndoStep) {
  EditorState s = fresh();
  const uint64_t drag = 42;
  for (double v : {0.1, 0.2, 0.3}) cine::ui::set_key("/physics/C_k", v, drag).apply(s);
  cine::ui::end_gesture().apply(s);
  for (double v : {0.4, 0.5}) cine::ui::set_key("/physics/C_k", v, drag).apply(s);  // a second drag
  EXPECT_EQ(s.history.undo_count(), 2u);
  cine::ui::undo().apply(s);
  EXPECT_EQ(s.doc.project.model.physics.C_k, 0.3);
  cine::ui::undo().apply(s);
  EXPECT_EQ(s.doc.project.model.physics.C_k, 0.01);
  EXPECT_FALSE(s.history.can_undo());
}

TEST(EditorState, KeysAreCheckedByTheProjectReader) {
  EditorState s = fresh();
  const uint64_t before = s.change_count;
  cine::ui::set_key("/physics/confidence", 1.5).apply(s);  // the reader accepts (0, 1)
  EXPECT_TRUE(s.message.error);
  EXPECT_NE(s.message.text.find("/physics/confidence"), std::string::npos) << s.message.text;
  EXPECT_EQ(s.doc.project.model.physics.mass.confidence, 0.95);
  EXPECT_EQ(s.change_count, before);
  EXPECT_FALSE(s.history.can_undo());
  cine::ui::set_key("/loop/mode", "pingpong").apply(s);
  EXPECT_EQ(s.doc.project.loop.mode, cine::LoopMode::pingpong);
  EXPECT_EQ(cine::ui::project_value(s.doc.project, "/loop/mode"), "pingpong");
  cine::ui::set_key("/no/such/key", 1).apply(s);
  EXPECT_TRUE(s.message.error);
}

}  // namespace
