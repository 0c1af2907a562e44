// The per-user editor settings (brush radius, arrow spacing): read with defaults and clamping,
// written atomically, and kept from one editor session to the next (under Xvfb: ] grows the brush
// in the first session, the second starts from that radius).
#include "cine/ui/editor_settings.h"

#include <gtest/gtest.h>

#include "cine/ui/freeze_brush.h"
#include "editor_run.h"

namespace {

namespace fs = std::filesystem;
using namespace cine::ui;

TEST(EditorSettings, DefaultsClampingAndErrors) {
  const fs::path dir = cine::test::scratch_dir("editor_settings");
  auto missing = read_editor_settings(dir / "none.json");
  ASSERT_TRUE(missing);
  EXPECT_EQ(*missing, EditorSettings{});
  ASSERT_TRUE(write_editor_settings(dir / "sub" / "editor.json", {50.f, 12.f}));
  auto back = read_editor_settings(dir / "sub" / "editor.json");
  ASSERT_TRUE(back);
  EXPECT_EQ(back->brush_radius, 50.f);
  EXPECT_EQ(back->arrow_spacing, 12.f);
  std::ofstream(dir / "wide.json") << R"({"brush_radius": 1e9})";
  auto wide = read_editor_settings(dir / "wide.json");
  ASSERT_TRUE(wide);
  EXPECT_EQ(wide->brush_radius, cine::ui::kBrushRadiusMax);
  EXPECT_EQ(wide->arrow_spacing, EditorSettings{}.arrow_spacing);
  std::ofstream(dir / "bad.json") << "{brush";
  auto bad = read_editor_settings(dir / "bad.json");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.message().find("bad.json"), std::string::npos) << bad.message();
}

TEST(EditorSettings, TheBrushRadiusAndSpacingCarryToTheNextSession) {
  if (!cine::test::have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed; the editor's end-to-end test needs it";
  const fs::path dir = cine::test::plant_dir("editor_settings_session");
  const fs::path settings = dir / "config" / "editor.json";
  auto session = [&](const std::string& script, const char* name) {
    std::ofstream(dir / name) << script << "quit!\n";
    const std::string args = (dir / "plant.cine.json").string() + " --settings " + settings.string() + " --script " +
                             (dir / name).string();
    EXPECT_EQ(cine::test::run_editor(args, dir / "settings.log"), 0) << cine::test::slurp(dir / "settings.log");
    auto s = read_editor_settings(settings);
    EXPECT_TRUE(s) << s.message();
    return s ? *s : EditorSettings{};
  };
  // 24 px grown twice by 1.25: 37.5; the stroke spacing set to 60.
  const EditorSettings first = session("key ]\nkey ]\nspacing 60\nwait 2\n", "one.txt");
  EXPECT_FLOAT_EQ(first.brush_radius, 37.5f);
  EXPECT_FLOAT_EQ(first.arrow_spacing, 60.f);
  // The next session starts at 37.5: one more ] gives 46.875; the spacing stays.
  const EditorSettings second = session("key ]\nwait 2\n", "two.txt");
  EXPECT_FLOAT_EQ(second.brush_radius, 46.875f);
  EXPECT_FLOAT_EQ(second.arrow_spacing, 60.f);
}

}  // namespace
