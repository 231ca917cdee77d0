#include "soty/stats/json.hpp"

namespace soty::stats {
namespace {

constexpr auto kReplace = nlohmann::ordered_json::error_handler_t::replace;

// nlohmann-json prints either with no spaces at all or indented over many lines; soty's JSON is
// one line with ", " and ": " between items. The layout is walked here; every scalar (number,
// string escapes) is nlohmann-json's own dump.
void Append(const Json& v, std::string* out) {
  if (v.is_object()) {
    *out += '{';
    bool first = true;
    for (const auto& [key, item] : v.items()) {
      if (!first) *out += ", ";
      first = false;
      *out += Json(key).dump(-1, ' ', false, kReplace);
      *out += ": ";
      Append(item, out);
    }
    *out += '}';
  } else if (v.is_array()) {
    *out += '[';
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (i) *out += ", ";
      Append(v[i], out);
    }
    *out += ']';
  } else {
    *out += v.dump(-1, ' ', false, kReplace);
  }
}

}  // namespace

std::string JsonLine(const Json& value) {
  std::string out;
  Append(value, &out);
  return out;
}

std::string JsonString(std::string_view s) { return JsonLine(Json(std::string(s))); }

}  // namespace soty::stats
