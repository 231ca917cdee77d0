#include "soty/label/keys.hpp"

#include <array>
#include <cassert>
#include <utility>

#include "soty/core/error.hpp"

namespace soty::label {
namespace {

struct NamedKey {
  Key key;
  const char* name;  // canonical name: a character or a word
};

// Canonical names, in help order.
constexpr std::array<NamedKey, 40> kNames{{
    {Key::kSpace, "space"},        {Key::kLeft, "left"},         {Key::kRight, "right"},
    {Key::kComma, ","},            {Key::kPeriod, "."},          {Key::kPageUp, "pageup"},
    {Key::kPageDown, "pagedown"},  {Key::kHome, "home"},         {Key::kEnd, "end"},
    {Key::kEqual, "="},            {Key::kMinus, "-"},           {Key::kG, "g"},
    {Key::kDigit0, "0"},           {Key::kDigit1, "1"},          {Key::kDigit2, "2"},
    {Key::kDigit3, "3"},           {Key::kDigit4, "4"},          {Key::kDigit5, "5"},
    {Key::kDigit6, "6"},           {Key::kDigit7, "7"},          {Key::kDigit8, "8"},
    {Key::kDigit9, "9"},           {Key::kEnter, "enter"},       {Key::kEscape, "esc"},
    {Key::kBracketLeft, "["},      {Key::kBracketRight, "]"},    {Key::kDelete, "delete"},
    {Key::kBackspace, "backspace"}, {Key::kN, "n"},              {Key::kB, "b"},
    {Key::kF, "f"},                {Key::kU, "u"},               {Key::kY, "y"},
    {Key::kT, "t"},                {Key::kV, "v"},               {Key::kH, "h"},
    {Key::kQ, "q"},                {Key::kEqual, "+"},           {Key::kEnter, "return"},
    {Key::kEscape, "escape"},
}};

// waitKeyEx codes that are matched exactly, before any masking (see keys.hpp).
constexpr std::array<std::pair<int, Key>, 31> kCodes{{
    // ASCII control codes.
    {27, Key::kEscape}, {13, Key::kEnter}, {10, Key::kEnter}, {3, Key::kEnter},
    {8, Key::kBackspace}, {127, Key::kDelete},
    // X11 keysyms (Qt's nativeVirtualKey, GTK's keyval).
    {0xff51, Key::kLeft}, {0xff53, Key::kRight}, {0xff55, Key::kPageUp},
    {0xff56, Key::kPageDown}, {0xff50, Key::kHome}, {0xff57, Key::kEnd},
    {0xffff, Key::kDelete}, {0xff0d, Key::kEnter}, {0xff1b, Key::kEscape},
    {0xff08, Key::kBackspace},
    // X11 keypad keysyms.
    {0xff96, Key::kLeft}, {0xff98, Key::kRight}, {0xff9a, Key::kPageUp},
    {0xff9b, Key::kPageDown}, {0xff95, Key::kHome}, {0xff9c, Key::kEnd},
    {0xff9f, Key::kDelete}, {0xff8d, Key::kEnter},
    // Win32 virtual-key codes << 16.
    {0x250000, Key::kLeft}, {0x270000, Key::kRight}, {0x210000, Key::kPageUp},
    {0x220000, Key::kPageDown}, {0x240000, Key::kHome}, {0x230000, Key::kEnd},
    {0x2e0000, Key::kDelete},
}};

std::optional<Key> FromCharacter(int c) {
  if (c >= 'A' && c <= 'Z') c = c - 'A' + 'a';
  if (c == ' ') return Key::kSpace;
  for (const NamedKey& k : kNames) {
    if (k.name[0] != '\0' && k.name[1] == '\0' && k.name[0] == c) return k.key;
  }
  return std::nullopt;
}

std::optional<Key> FromCode(int code) {
  for (const auto& [c, key] : kCodes)
    if (c == code) return key;
  if (code > 0 && code < 128) return FromCharacter(code);
  return std::nullopt;
}

}  // namespace

std::optional<Key> KeyFromWaitKeyEx(int code) {
  if (code < 0) return std::nullopt;
  if (auto k = FromCode(code)) return k;
  // GTK: strip the modifier state in bits 16 and up, then try again.
  if (code > 0xffff) return FromCode(code & 0xffff);
  return std::nullopt;
}

std::optional<Key> KeyFromName(std::string_view name) {
  if (name.size() == 1) return FromCharacter(static_cast<unsigned char>(name[0]));
  for (const NamedKey& k : kNames)
    if (name == k.name) return k.key;
  return std::nullopt;
}

std::string KeyName(Key key) {
  for (const NamedKey& k : kNames)
    if (k.key == key) return k.name;
  assert(false && "every key has a name");
  return "?";
}

const std::vector<Key>& AllKeys() {
  static const std::vector<Key> keys = [] {
    std::vector<Key> v;
    for (const NamedKey& k : kNames) {
      bool seen = false;
      for (Key x : v) seen = seen || x == k.key;
      if (!seen) v.push_back(k.key);
    }
    return v;
  }();
  return keys;
}

std::vector<KeyHelp> KeyMap(const ClassSet& classes) {
  // The class keys follow the set: each class's own digit (soty::ClassKeyDigit), then 0 none.
  std::string keys, names;
  for (const std::string& name : classes.names()) {
    keys += std::to_string(ClassKeyDigit(name)) + " / ";
    names += name + " / ";
  }
  std::vector<KeyHelp> map = {
      {"space", "play / pause (x1 is real time, shown at 60 frames per second)"},
      {"left / right", "one frame back / forward"},
      {", / .", "ten frames back / forward"},
      {"pageup / pagedown", "five seconds back / forward"},
      {"home / end", "first / last frame"},
      {"= / -", "playback speed x2 / /2 (x1/16 .. x16)"},
      {"g digits enter", "go to a frame (esc cancels, backspace edits)"},
      {keys + "0", names + "none: open at the playhead; press again to close"},
      {"esc", "cancel the open interval (or the go-to entry, or the help)"},
      {"[ / ]", "move the start / end of the label here (or the nearest) to the playhead"},
      {"delete", "remove the label under the playhead"},
      {"n / b", "next / previous label"},
      {"f", "next unlabelled stretch"},
      {"u / y", "undo / redo"},
      {"t / v", "trails / velocity arrows on or off"},
      {"h", "this help on or off"},
      {"q", "save and quit (every edit is already saved)"},
  };
  return map;
}

ScriptLine ParseScriptLine(std::string line, const std::string& path, long line_no) {
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line.size() == 1) {
    if (auto k = KeyFromName(line)) return {ScriptLine::kKey, *k};
  } else {
    const auto b = line.find_first_not_of(" \t");
    if (b == std::string::npos) return {};
    line = line.substr(b, line.find_last_not_of(" \t") - b + 1);
    if (line.size() > 1 && line[0] == '#') return {};
    if (line == "wait") return {ScriptLine::kWait, Key::kSpace};
    if (auto k = KeyFromName(line)) return {ScriptLine::kKey, *k};
  }
  throw DataError(path, "line " + std::to_string(line_no),
                  "unknown key '" + line +
                      "' (printable keys are their character; names: space left right pageup "
                      "pagedown home end enter esc delete backspace; wait = no key)");
}

}  // namespace soty::label
