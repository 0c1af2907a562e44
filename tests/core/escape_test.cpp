// Strings from files are shown escaped: a property name carrying an ESC sequence must not reach
// the terminal as one.
#include <gtest/gtest.h>

#include "cine/escape.h"

TEST(Escape, ControlCharactersBecomeHexAndTextIsKept) {
  EXPECT_EQ(cine::escaped("f_rest_0"), "f_rest_0");
  EXPECT_EQ(cine::escaped("line one\n\tline two"), "line one\n\tline two");
  EXPECT_EQ(cine::escaped("\x1b]0;owned\x07red"), "\\x1b]0;owned\\x07red");
  EXPECT_EQ(cine::escaped(std::string("a\0b\x7f", 4)), "a\\x00b\\x7f");
  EXPECT_EQ(cine::escaped("\xc2\x9b" "31m"), "\\xc2\\x9b31m");        // C1 CSI
  EXPECT_EQ(cine::escaped("caf\xc3\xa9 \xe2\x9c\x93"), "caf\xc3\xa9 \xe2\x9c\x93");  // UTF-8 kept
}
