#pragma once
// Reading the team module's JSON files: every failure is a DataError naming the file and the
// JSON pointer of the field ("/strategies/0/robots/1/role").
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "soty/core/error.hpp"

namespace soty::team::detail {

using Json = nlohmann::json;

struct Reader {
  std::string path;

  [[noreturn]] void Fail(const std::string& pointer, const std::string& message) const {
    throw DataError(path, pointer.empty() ? "/" : pointer, message);
  }

  Json Parse(const std::string& text) const {
    try {
      return Json::parse(text);
    } catch (const Json::parse_error& e) {
      Fail("", std::string("not valid JSON: ") + e.what());
    }
  }

  const Json& Member(const Json& object, const std::string& pointer, const char* key) const {
    if (!object.is_object()) Fail(pointer, "must be an object");
    auto it = object.find(key);
    if (it == object.end()) Fail(pointer + "/" + key, "is missing");
    return *it;
  }
  const Json* Optional(const Json& object, const std::string& pointer, const char* key) const {
    if (!object.is_object()) Fail(pointer, "must be an object");
    auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
  }
  /// Refuses keys other than `known` (a misspelt key must not be ignored silently).
  void OnlyKeys(const Json& object, const std::string& pointer,
                std::initializer_list<const char*> known) const {
    if (!object.is_object()) Fail(pointer, "must be an object");
    for (const auto& [key, value] : object.items()) {
      bool ok = false;
      for (const char* k : known) ok = ok || key == k;
      if (!ok) Fail(pointer + "/" + key, "is not a known field");
    }
  }
  std::string String(const Json& v, const std::string& pointer) const {
    if (!v.is_string()) Fail(pointer, "must be a string");
    return v.get<std::string>();
  }
  double Number(const Json& v, const std::string& pointer) const {
    if (!v.is_number()) Fail(pointer, "must be a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) Fail(pointer, "must be finite");
    return d;
  }
  int Integer(const Json& v, const std::string& pointer) const {
    if (!v.is_number_integer()) Fail(pointer, "must be an integer");
    return v.get<int>();
  }
  const Json& Array(const Json& v, const std::string& pointer, std::size_t min_size) const {
    if (!v.is_array()) Fail(pointer, "must be an array");
    if (v.size() < min_size) {
      Fail(pointer, "must have at least " + std::to_string(min_size) + " entries");
    }
    return v;
  }
};

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError(path, "", "cannot be opened");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw DataError(path, "", "cannot be read");
  return s.str();
}

inline std::string Index(const std::string& pointer, std::size_t i) {
  return pointer + "/" + std::to_string(i);
}

}  // namespace soty::team::detail
