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

TEST(Script, ErrorsNameTheLine) {
  auto unknown = cine::ui::parse_script("open a.ply\nfly 1 2\n", "s.txt");
  ASSERT_FALSE(unknown);
  EXPECT_NE(unknown.message().find("s.txt:2: unknown command 'fly'"), std::string::npos) << unknown.message();
  auto count = cine::ui::parse_script("drag 1 2 3\n", "s.txt");
  ASSERT_FALSE(count);
  EXPECT_NE(count.message().find("s.txt:1: drag: expected 4..5 arguments, found 3"), std::string::npos) << count.message();
  EXPECT_FALSE(cine::ui::parse_script("click a b\n", "s.txt"));
  EXPECT_FALSE(cine::ui::parse_script("add-field tornado\n", "s.txt"));
}

}  // namespace
