#include "soty/features/labels.hpp"

#include <algorithm>

#include "soty/core/check.hpp"

namespace soty {

ClassSet::ClassSet() : names_{"sweep_ball", "block"} {}

std::optional<ClassSet> ClassSet::FromNames(std::span<const std::string> names, std::string* why) {
  auto fail = [why](const std::string& m) -> std::optional<ClassSet> {
    if (why) *why = m;
    return std::nullopt;
  };
  if (names.empty()) return fail("the class set is empty (give at least one class)");
  std::string known;
  for (std::string_view k : kKnownClassNames) known += (known.empty() ? "" : ", ") + std::string(k);
  ClassSet s;
  s.names_.clear();
  for (const std::string& n : names) {
    if (n == "none") return fail("'none' is not a class of the set (it is always value 0)");
    if (std::find(kKnownClassNames.begin(), kKnownClassNames.end(), n) == kKnownClassNames.end())
      return fail("unknown class '" + n + "' (known: " + known + ")");
    if (std::find(s.names_.begin(), s.names_.end(), n) != s.names_.end())
      return fail("class '" + n + "' is given twice");
    s.names_.push_back(n);
  }
  return s;
}

std::optional<ClassSet> ClassSet::Parse(std::string_view list, std::string* why) {
  std::vector<std::string> names;
  std::size_t b = 0;
  while (b <= list.size()) {
    const std::size_t e = std::min(list.find(',', b), list.size());
    std::string_view n = list.substr(b, e - b);
    while (!n.empty() && n.front() == ' ') n.remove_prefix(1);
    while (!n.empty() && n.back() == ' ') n.remove_suffix(1);
    if (!n.empty()) names.emplace_back(n);
    b = e + 1;
  }
  return FromNames(names, why);
}

std::string_view ClassSet::Name(LabelClass c) const {
  const int v = static_cast<int>(c);
  if (v == 0) return "none";
  if (v >= 1 && v <= size()) return names_[static_cast<std::size_t>(v - 1)];
  return "unknown";
}

std::optional<LabelClass> ClassSet::Find(std::string_view name) const {
  if (name == "none") return LabelClass::kNone;
  for (int i = 0; i < size(); ++i)
    if (names_[static_cast<std::size_t>(i)] == name) return ClassAt(i);
  return std::nullopt;
}

bool ClassSet::IsPaper() const {
  return *this == ClassSet();
}

std::string ClassSet::Joined(std::string_view separator) const {
  std::string s;
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (i) s += separator;
    s += names_[i];
  }
  return s;
}

std::string ClassSet::Description() const {
  std::string s = "0 none";
  for (int i = 0; i < size(); ++i)
    s += ", " + std::to_string(i + 1) + " " + names_[static_cast<std::size_t>(i)];
  return s;
}

int ClassKeyDigit(std::string_view name) {
  if (name == "none") return 0;
  for (std::size_t i = 0; i < kKnownClassNames.size(); ++i)
    if (kKnownClassNames[i] == name) return static_cast<int>(i) + 1;
  return -1;
}

ClassOutputs::ClassOutputs(int size) : size_(size) {
  SOTY_CHECK(size >= 0 && size <= kMaxClasses, "ClassOutputs: size out of range");
}

ClassOutputs::operator std::array<double, 2>() const {
  SOTY_CHECK(size_ == 2, "ClassOutputs: the paper's two outputs expected");
  return {values_[0], values_[1]};
}

double ClassOutputs::Max() const {
  double m = 0.0;
  for (int i = 0; i < size_; ++i)
    m = i == 0 ? values_[0] : std::max(m, values_[static_cast<std::size_t>(i)]);
  return m;
}

bool ClassOutputs::operator==(const ClassOutputs& o) const {
  return size_ == o.size_ && std::equal(begin(), end(), o.begin());
}

}  // namespace soty
