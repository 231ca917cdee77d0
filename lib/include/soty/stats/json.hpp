#pragma once
// The project's JSON, on nlohmann-json: every JSON soty writes (soty-play match --json,
// soty-train evaluate --json) is built as a Json value and printed by JsonLine.
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace soty::stats {

/// A JSON value whose objects keep their keys in insertion order.
using Json = nlohmann::ordered_json;

/// `value` on one line with a space after each ':' and ',' ({"a": 1, "b": [1, 2]}), no trailing
/// newline. Numbers and strings are nlohmann-json's (shortest round-trip doubles, NaN and
/// infinities as null, invalid UTF-8 replaced by U+FFFD).
std::string JsonLine(const Json& value);

/// A JSON string literal for `s` (quotes and escapes included).
std::string JsonString(std::string_view s);

}  // namespace soty::stats
