#include "soty/label/keys.hpp"

#include <set>

#include <gtest/gtest.h>

namespace soty::label {
namespace {

TEST(KeysTest, EveryKeyHasANameThatMapsBack) {
  std::set<std::string> names;
  for (Key k : AllKeys()) {
    const std::string name = KeyName(k);
    EXPECT_TRUE(names.insert(name).second) << name;
    ASSERT_TRUE(KeyFromName(name).has_value()) << name;
    EXPECT_EQ(*KeyFromName(name), k) << name;
  }
  // The whole map of issue 4 plus backspace.
  EXPECT_EQ(AllKeys().size(), 37u);
}

TEST(KeysTest, NamesOfTheIssue) {
  EXPECT_EQ(KeyFromName("space"), Key::kSpace);
  EXPECT_EQ(KeyFromName(" "), Key::kSpace);
  EXPECT_EQ(KeyFromName("left"), Key::kLeft);
  EXPECT_EQ(KeyFromName("right"), Key::kRight);
  EXPECT_EQ(KeyFromName("pageup"), Key::kPageUp);
  EXPECT_EQ(KeyFromName("pagedown"), Key::kPageDown);
  EXPECT_EQ(KeyFromName("home"), Key::kHome);
  EXPECT_EQ(KeyFromName("end"), Key::kEnd);
  EXPECT_EQ(KeyFromName("enter"), Key::kEnter);
  EXPECT_EQ(KeyFromName("esc"), Key::kEscape);
  EXPECT_EQ(KeyFromName("delete"), Key::kDelete);
  EXPECT_EQ(KeyFromName(","), Key::kComma);
  EXPECT_EQ(KeyFromName("."), Key::kPeriod);
  EXPECT_EQ(KeyFromName("="), Key::kEqual);
  EXPECT_EQ(KeyFromName("+"), Key::kEqual);
  EXPECT_EQ(KeyFromName("-"), Key::kMinus);
  EXPECT_EQ(KeyFromName("["), Key::kBracketLeft);
  EXPECT_EQ(KeyFromName("]"), Key::kBracketRight);
  EXPECT_EQ(KeyFromName("7"), Key::kDigit7);
  EXPECT_EQ(KeyFromName("Q"), Key::kQ);  // letters fold to lower case
  EXPECT_FALSE(KeyFromName("x").has_value());
  EXPECT_FALSE(KeyFromName("leftt").has_value());
  EXPECT_FALSE(KeyFromName("").has_value());
}

TEST(KeysTest, QtBackendCodes) {
  // Qt on X11: ASCII for translatable keys, X11 keysyms for the rest, no modifier bits.
  EXPECT_EQ(KeyFromWaitKeyEx(' '), Key::kSpace);
  EXPECT_EQ(KeyFromWaitKeyEx(0xff51), Key::kLeft);
  EXPECT_EQ(KeyFromWaitKeyEx(0xff53), Key::kRight);
  EXPECT_EQ(KeyFromWaitKeyEx(0xff55), Key::kPageUp);
  EXPECT_EQ(KeyFromWaitKeyEx(0xff56), Key::kPageDown);
  EXPECT_EQ(KeyFromWaitKeyEx(0xff50), Key::kHome);
  EXPECT_EQ(KeyFromWaitKeyEx(0xff57), Key::kEnd);
  EXPECT_EQ(KeyFromWaitKeyEx(0xffff), Key::kDelete);
  EXPECT_EQ(KeyFromWaitKeyEx(13), Key::kEnter);  // Return
  EXPECT_EQ(KeyFromWaitKeyEx(3), Key::kEnter);   // keypad Enter (QTest::keyToAscii)
  EXPECT_EQ(KeyFromWaitKeyEx(27), Key::kEscape);
  EXPECT_EQ(KeyFromWaitKeyEx(8), Key::kBackspace);
  EXPECT_EQ(KeyFromWaitKeyEx('q'), Key::kQ);
  EXPECT_EQ(KeyFromWaitKeyEx('['), Key::kBracketLeft);
  // Keypad with NumLock off.
  EXPECT_EQ(KeyFromWaitKeyEx(0xff96), Key::kLeft);
  EXPECT_EQ(KeyFromWaitKeyEx(0xff9b), Key::kPageDown);
  EXPECT_EQ(KeyFromWaitKeyEx(0xff9f), Key::kDelete);
}

TEST(KeysTest, GtkBackendCodesWithModifierState) {
  const int numlock = 0x10 << 16, capslock = 0x02 << 16, shift = 0x01 << 16;
  EXPECT_EQ(KeyFromWaitKeyEx(0xff51 | numlock), Key::kLeft);
  EXPECT_EQ(KeyFromWaitKeyEx(0xff56 | numlock | capslock), Key::kPageDown);
  EXPECT_EQ(KeyFromWaitKeyEx('\n'), Key::kEnter);
  EXPECT_EQ(KeyFromWaitKeyEx('n' | numlock), Key::kN);
  EXPECT_EQ(KeyFromWaitKeyEx('N' | capslock), Key::kN);
  EXPECT_EQ(KeyFromWaitKeyEx('+' | shift), Key::kEqual);
  EXPECT_EQ(KeyFromWaitKeyEx(0xffff | numlock), Key::kDelete);
}

TEST(KeysTest, Win32Codes) {
  EXPECT_EQ(KeyFromWaitKeyEx(0x250000), Key::kLeft);
  EXPECT_EQ(KeyFromWaitKeyEx(0x270000), Key::kRight);
  EXPECT_EQ(KeyFromWaitKeyEx(0x210000), Key::kPageUp);
  EXPECT_EQ(KeyFromWaitKeyEx(0x220000), Key::kPageDown);
  EXPECT_EQ(KeyFromWaitKeyEx(0x240000), Key::kHome);
  EXPECT_EQ(KeyFromWaitKeyEx(0x230000), Key::kEnd);
  EXPECT_EQ(KeyFromWaitKeyEx(0x2e0000), Key::kDelete);
}

TEST(KeysTest, UnusedCodesAreIgnored) {
  EXPECT_FALSE(KeyFromWaitKeyEx(-1).has_value());  // timeout
  EXPECT_FALSE(KeyFromWaitKeyEx('x').has_value());
  EXPECT_FALSE(KeyFromWaitKeyEx(0xff52).has_value());  // up arrow: not in the map
  EXPECT_FALSE(KeyFromWaitKeyEx(0xffe1).has_value());  // a bare Shift
}

TEST(KeysTest, KeyMapNamesEveryMappedKey) {
  std::string all;
  for (const KeyHelp& k : KeyMap()) all += k.keys + " ";
  for (const char* k : {"space", "left", "right", ",", ".", "pageup", "pagedown", "home", "end",
                        "=", "-", "g", "1", "2", "0", "esc", "[", "]", "delete", "n", "b", "f",
                        "u", "y", "t", "v", "h", "q", "enter"})
    EXPECT_NE(all.find(k), std::string::npos) << k;
}

}  // namespace
}  // namespace soty::label
