#pragma once
// The keys of soty-label and the one table that normalises them.
//
// OpenCV's highgui reports keys differently per backend, so every code goes through
// KeyFromWaitKeyEx, never a raw comparison:
//  - Qt (Debian's OpenCV): printable keys, Esc (27), Return (13), Enter (3), Tab, Backspace
//    come as ASCII; other keys as the X11 keysym (Left 0xff51, PageUp 0xff55, Delete 0xffff,
//    keypad variants 0xff95..0xff9f) with no modifier bits.
//  - GTK: the GDK keyval (the same X11 keysyms) OR-ed with the modifier state << 16 (NumLock,
//    CapsLock, Shift set bits 16..23); Esc is 27, Return and keypad Enter are '\n'.
//  - Win32: the virtual-key code << 16 for special keys (Left 0x250000, Delete 0x2e0000).
// Letters are folded to lower case (CapsLock does not change a command).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "soty/features/labels.hpp"

namespace soty::label {

/// A key of the map, named after the key itself (what it does is Session's business).
enum class Key {
  kSpace,
  kLeft,
  kRight,
  kComma,     ///< ','
  kPeriod,    ///< '.'
  kPageUp,
  kPageDown,
  kHome,
  kEnd,
  kEqual,     ///< '=' (and '+', its shifted twin on most layouts)
  kMinus,     ///< '-'
  kG,
  kDigit0, kDigit1, kDigit2, kDigit3, kDigit4, kDigit5, kDigit6, kDigit7, kDigit8, kDigit9,
  kEnter,
  kEscape,
  kBracketLeft,   ///< '['
  kBracketRight,  ///< ']'
  kDelete,
  kBackspace,     ///< edits the go-to-frame entry
  kN,
  kB,
  kF,
  kU,
  kY,
  kT,
  kV,
  kH,
  kQ,
};

/// The key of a waitKeyEx code, or nullopt for -1 (timeout) and keys the tool does not use.
std::optional<Key> KeyFromWaitKeyEx(int code);

/// The key named by one line of a --keys file: a printable key is its one character; the
/// others are space, left, right, pageup, pagedown, home, end, enter, esc, delete, backspace.
/// nullopt for an unknown name.
std::optional<Key> KeyFromName(std::string_view name);

/// The canonical name of a key: the character for printable keys, else the name above.
std::string KeyName(Key key);

/// Every key of the map, in the order of the help text.
const std::vector<Key>& AllKeys();

/// One row of the key map: the keys as written in the help and what they do.
struct KeyHelp {
  std::string keys;
  std::string action;
};
/// The key map, as shown by the help overlay, `soty-label --help` and docs/labelling.md. The
/// class keys follow `classes`: each class's digit (soty::ClassKeyDigit: 1 sweep_ball,
/// 2 block, 3 guard, 4 keeper_out, 5 clear_wing), then 0 none.
std::vector<KeyHelp> KeyMap(const ClassSet& classes = {});

/// One line of a --keys file: a key, a display tick with no key ("wait"), or nothing (a blank
/// line or a "#..." comment of more than one character).
struct ScriptLine {
  enum Kind { kKey, kWait, kSkip } kind = kSkip;
  Key key = Key::kSpace;
};
/// Parses one line of a --keys file (a trailing CR and surrounding blanks are ignored).
/// Throws DataError(path, "line N", ...) for an unknown key name.
ScriptLine ParseScriptLine(std::string line, const std::string& path, long line_no);

}  // namespace soty::label
