#include "rendezvous/io/printable.hpp"

#include <string>

#include <gtest/gtest.h>

namespace rendezvous {
namespace {

TEST(Printable, KeepsPrintableAsciiAndValidUtf8) {
  EXPECT_EQ(printable("k_c = 5"), "k_c = 5");
  EXPECT_EQ(printable("\xc3\xa9t\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80"),
            "\xc3\xa9t\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80");  // été € and an emoji
}

TEST(Printable, EscapesControlCharactersAndBytesThatAreNotUtf8) {
  EXPECT_EQ(printable(std::string("a\nb\tc\rd\0e", 9)), "a\\nb\\tc\\rd\\x00e");
  EXPECT_EQ(printable("\x7f"), "\\x7F");
  EXPECT_EQ(printable("\xff\xfe"), "\\xFF\\xFE");
  EXPECT_EQ(printable("\xc3"), "\\xC3");                    // a lead byte without its continuation
  EXPECT_EQ(printable("\xc0\xaf"), "\\xC0\\xAF");           // overlong '/'
  EXPECT_EQ(printable("\xed\xa0\x80"), "\\xED\\xA0\\x80");  // a UTF-16 surrogate
  EXPECT_EQ(printable("\xf4\x90\x80\x80"), "\\xF4\\x90\\x80\\x80");  // above U+10FFFF
}

TEST(Printable, CutsLongTextAndCountsTheRest) {
  const std::string big(1 << 20, 'a');
  const std::string shown = printable(big);
  EXPECT_EQ(shown, std::string(80, 'a') + "...(1048496 more bytes)");
  EXPECT_EQ(printable("abcdef", 3), "abc...(3 more bytes)");
  EXPECT_EQ(printable("abc", 3), "abc");
}

}  // namespace
}  // namespace rendezvous
