// Documents on real files: open a project or a scene, a file that does not load keeps the
// document, save as writes a project the reader reads back with the scene path relative to it,
// autosave and its recovery, recent files.
#include "cine/ui/document.h"

#include <gtest/gtest.h>

#include <fstream>

#include "cine/io/ply.h"
#include "core/physics/physics_scenes.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;

fs::path small_project(const fs::path& dir) {
  const auto scene = cine::test::blob_scene(300, 5, {-0.5f, -0.5f, 0.f}, {0.5f, 0.5f, 1.f});
  EXPECT_TRUE(cine::write_splat_ply(dir / "scene.ply", scene));
  cine::Project p;
  p.scene = "scene.ply";
  p.loop.frames = 6;
  EXPECT_TRUE(cine::write_project(dir / "p.cine.json", p));
  return dir / "p.cine.json";
}

// A project naming a scene whose path carries terminal escape sequences: the editor's message quotes
// the path with its control characters as \xNN (the status bar shows it, the log prints it).
TEST(Document, MessagesQuotingAFileShowItsStringsEscaped) {
  const fs::path dir = cine::test::scratch_dir("ui_document_escaped");
  std::ofstream(dir / "evil.cine.json", std::ios::binary)
      << "{\"format\": \"cinesplat-project\", \"version\": 1, \"scene\": \"\\u001b]0;owned\\u0007.ply\"}";
  cine::ui::EditorState s;
  cine::ui::open_path(dir / "evil.cine.json").apply(s);
  ASSERT_TRUE(s.message.error);
  EXPECT_NE(s.message.text.find("\\x1b]0;owned\\x07.ply"), std::string::npos) << s.message.text;
  for (const unsigned char c : s.message.text) EXPECT_TRUE(c >= 0x20 || c == '\n' || c == '\t') << int(c);
  // Messages made from any text, as every part of the editor makes them, are escaped the same way.
  cine::ui::show_message("label\x1b[2J", true).apply(s);
  EXPECT_EQ(s.message.text, "label\\x1b[2J");
}

TEST(Document, OpenSaveAsAndABadFileKeepsTheDocument) {
  const fs::path dir = cine::test::scratch_dir("ui_document");
  const fs::path path = small_project(dir);
  cine::ui::EditorState s;
  s.recent_list = dir / "recent.txt";
  cine::ui::open_path(path).apply(s);
  ASSERT_TRUE(s.has_document()) << s.message.text;
  EXPECT_EQ(s.scene->size(), 300u);
  EXPECT_FALSE(s.dirty());
  EXPECT_EQ(cine::ui::read_recent(s.recent_list).front(), fs::absolute(path).lexically_normal().string());

  std::ofstream(dir / "bad.cine.json") << "{\"format\": \"cinesplat-project\", \"version\": 1, \"scene\": 3}";
  const auto scene = s.scene;
  cine::ui::open_path(dir / "bad.cine.json").apply(s);
  EXPECT_TRUE(s.message.error);
  EXPECT_NE(s.message.text.find("bad.cine.json"), std::string::npos) << s.message.text;
  EXPECT_EQ(s.scene, scene);
  cine::ui::open_path(dir / "missing.ply").apply(s);
  EXPECT_TRUE(s.message.error);
  EXPECT_EQ(s.scene, scene);

  cine::ui::set_key("/physics/C_k", 0.3).apply(s);
  fs::create_directories(dir / "sub");
  cine::ui::save_as(dir / "sub" / "q.cine.json").apply(s);
  ASSERT_FALSE(s.message.error) << s.message.text;
  EXPECT_FALSE(s.dirty());
  auto back = cine::read_project(dir / "sub" / "q.cine.json");
  ASSERT_TRUE(back) << back.message();
  EXPECT_EQ(back->scene, "../scene.ply");
  EXPECT_EQ(back->model.physics.C_k, 0.3);
  // The saved project opens (its scene is found relative to it).
  cine::ui::EditorState t;
  cine::ui::open_path(dir / "sub" / "q.cine.json").apply(t);
  EXPECT_TRUE(t.has_document()) << t.message.text;
}

TEST(Document, ASceneOpensAsAnUntitledProject) {
  const fs::path dir = cine::test::scratch_dir("ui_document_scene");
  small_project(dir);
  cine::ui::EditorState s;
  cine::ui::open_path(dir / "scene.ply").apply(s);
  ASSERT_TRUE(s.has_document()) << s.message.text;
  EXPECT_TRUE(s.path.empty());
  EXPECT_NE(cine::ui::window_title(s).find("untitled"), std::string::npos);
  cine::ui::save().apply(s);  // untitled: asks for a path
  EXPECT_TRUE(s.message.error);
  cine::ui::save_as(dir / "new.cine.json").apply(s);
  auto back = cine::read_project(dir / "new.cine.json");
  ASSERT_TRUE(back) << back.message();
  EXPECT_EQ(back->scene, "scene.ply");
}

TEST(Document, AutosaveIsOfferedBackAfterACrash) {
  const fs::path dir = cine::test::scratch_dir("ui_document_autosave");
  const fs::path path = small_project(dir);
  cine::ui::EditorState s;
  cine::ui::open_path(path).apply(s);
  EXPECT_FALSE(cine::ui::recovery_file(s.path));
  cine::ui::set_key("/physics/C_k", 0.7).apply(s);
  ASSERT_TRUE(cine::ui::write_autosave(s));
  // The next session on the same project (the first one "crashed").
  cine::ui::EditorState t;
  cine::ui::open_path(path).apply(t);
  auto side = cine::ui::recovery_file(t.path);
  ASSERT_TRUE(side);
  cine::ui::recover(*side).apply(t);
  EXPECT_EQ(t.doc.project.model.physics.C_k, 0.7);
  EXPECT_EQ(t.doc.project.scene, "scene.ply");  // still relative to the project
  EXPECT_TRUE(t.dirty());
  cine::ui::undo().apply(t);  // recovery is one undo step
  EXPECT_EQ(t.doc.project.model.physics.C_k, 0.01);
  // Saving removes the side file.
  cine::ui::save().apply(t);
  EXPECT_FALSE(fs::exists(path.string() + ".autosave"));
}

}  // namespace
