#include "bridge/wire/log_text.h"

#include <gtest/gtest.h>

namespace hexsim::wire {
namespace {

TEST(OneLine, PrintableTextIsUnchanged) {
  EXPECT_EQ(OneLine("mode track -> failsafe: camera lost for 1.015 s"),
            "mode track -> failsafe: camera lost for 1.015 s");
  EXPECT_EQ(OneLine(""), "");
  EXPECT_EQ(OneLine("caf\xc3\xa9 \\n"), "caf\xc3\xa9 \\n");  // UTF-8 and a backslash as they are
}

TEST(OneLine, ControlCharactersAreEscapedSoTheTextStaysOneLine) {
  EXPECT_EQ(OneLine("line one\nline two\r\n"), "line one\\x0Aline two\\x0D\\x0A");
  EXPECT_EQ(OneLine(std::string_view("a\0b\tc\x7f", 6)), "a\\x00b\\x09c\\x7F");
}

}  // namespace
}  // namespace hexsim::wire
