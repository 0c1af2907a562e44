// Script files: commands and their argument counts are checked when read, errors name the line.
#include "cine/ui/script.h"

#include <gtest/gtest.h>

namespace {

TEST(Script, ParsesCommandsAndSkipsComments) {
  auto s = cine::ui::parse_script("# a demo\nopen assets/plant.cine.json\n\nadd-field spiral strength=0.01\n"
                                  "drag 10 20 30 40\nset /physics/C_k 0.05  # stiffer\nwait-preview\nquit\n",
                                  "demo.txt");
  ASSERT_TRUE(s) << s.message();
  ASSERT_EQ(s->size(), 6u);
  EXPECT_EQ((*s)[1].verb, "add-field");
  EXPECT_EQ((*s)[1].args[1], "strength=0.01");
  EXPECT_EQ((*s)[3].line, 6);
}

// repeat ... end blocks are matched when read (each knows the other's index); counts and durations
// are checked there too.
TEST(Script, RepeatBlocksAreMatchedWhenRead) {
  auto s = cine::ui::parse_script("repeat 3\nrepeat 30m\nmark a\nend\nwait 1\nend\nquit!\n", "s.txt");
  ASSERT_TRUE(s) << s.message();
  EXPECT_EQ((*s)[0].partner, 5u);
  EXPECT_EQ((*s)[5].partner, 0u);
  EXPECT_EQ((*s)[1].partner, 3u);
  EXPECT_EQ((*s)[3].partner, 1u);
  auto stray = cine::ui::parse_script("wait 1\nend\n", "s.txt");
  ASSERT_FALSE(stray);
  EXPECT_NE(stray.message().find("s.txt:2: end: no repeat to end"), std::string::npos) << stray.message();
  auto open = cine::ui::parse_script("repeat 2\nwait 1\n", "s.txt");
  ASSERT_FALSE(open);
  EXPECT_NE(open.message().find("s.txt:1: repeat: no end closes it"), std::string::npos) << open.message();
  for (const char* bad : {"repeat 0\nend\n", "repeat 2.5\nend\n", "repeat 10d\nend\n", "repeat soon\nend\n"})
    EXPECT_FALSE(cine::ui::parse_script(bad, "s.txt")) << bad;
  EXPECT_TRUE(cine::ui::parse_script("repeat 1.5h\nend\n", "s.txt"));
}

TEST(Script, ErrorsNameTheLine) {
  auto unknown = cine::ui::parse_script("open a.ply\nteleport 1 2\n", "s.txt");
  ASSERT_FALSE(unknown);
  EXPECT_NE(unknown.message().find("s.txt:2: unknown command 'teleport'"), std::string::npos) << unknown.message();
  // The view commands check their words: a view mode's name, fly's keys, an arrow's end.
  EXPECT_TRUE(cine::ui::parse_script("view-mode clusters\nfly 600 400 30 0 shift+wd 10\ndrag-arrow 0 head 5 5\n", "s.txt"));
  auto mode = cine::ui::parse_script("view-mode sparkles\n", "s.txt");
  ASSERT_FALSE(mode);
  EXPECT_NE(mode.message().find("s.txt:1: view-mode: expected colour, clusters"), std::string::npos) << mode.message();
  auto keys = cine::ui::parse_script("fly 600 400 0 0 wx 10\n", "s.txt");
  ASSERT_FALSE(keys);
  EXPECT_NE(keys.message().find("fly: expected keys from wasdqe"), std::string::npos) << keys.message();
  EXPECT_FALSE(cine::ui::parse_script("drag-arrow 0 middle 5 5\n", "s.txt"));
  auto count = cine::ui::parse_script("drag 1 2 3\n", "s.txt");
  ASSERT_FALSE(count);
  EXPECT_NE(count.message().find("s.txt:1: drag: expected 4..6 arguments, found 3"), std::string::npos) << count.message();
  EXPECT_FALSE(cine::ui::parse_script("click a b\n", "s.txt"));
  EXPECT_FALSE(cine::ui::parse_script("add-field tornado\n", "s.txt"));
  // drag-slider: a fraction first, then the label (the rest of the line, spaces and all).
  auto slider = cine::ui::parse_script("drag-slider 0.2 cluster voxel size\n", "s.txt");
  ASSERT_TRUE(slider) << slider.message();
  EXPECT_EQ((*slider)[0].args.size(), 4u);
  auto backwards = cine::ui::parse_script("drag-slider C_k 0.5\n", "s.txt");
  ASSERT_FALSE(backwards);
  EXPECT_NE(backwards.message().find("drag-slider: expected a fraction"), std::string::npos) << backwards.message();
}

}  // namespace
