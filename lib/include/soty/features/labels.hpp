#pragma once
// Label classes shared by labelling, datasets and the intervention module: a label is a small
// value (LabelClass, stored as int8), and a ClassSet, declared in the labels, dataset and model
// files, gives the values their names. See docs/formats.md ("Class sets").
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace soty {

/// A label's class, stored as int8 in files: 0 none, i + 1 the i-th class of the file's
/// ClassSet. kSweepBall and kBlock are the values in the paper's set (ClassSet::Paper(), the
/// set the teacher labels with and the default model's); in another set value 1 or 2 is that
/// set's first or second class, whatever its name.
enum class LabelClass : std::int8_t { kNone = 0, kSweepBall = 1, kBlock = 2 };

/// The class at `index` (0-based) of a set, i.e. the value index + 1.
constexpr LabelClass ClassAt(int index) {
  return static_cast<LabelClass>(index + 1);
}
/// The index in its set of a class other than none (its value - 1); -1 for none.
constexpr int ClassIndex(LabelClass c) {
  return static_cast<int>(c) - 1;
}

/// The name of `c` in the paper's set ("none", "sweep_ball", "block"). Files with another set
/// name their classes through it (ClassSet::Name).
constexpr std::string_view LabelClassName(LabelClass c) {
  switch (c) {
    case LabelClass::kSweepBall: return "sweep_ball";
    case LabelClass::kBlock: return "block";
    default: return "none";
  }
}

/// The class names soty knows, each with what the robot does (agent::ClassAction): the paper's
/// sweep_ball and block, and the defence moves guard, keeper_out and clear_wing
/// (agent::DefenceMove). Each has a fixed key in the label tool: its position here + 1.
inline constexpr std::array<std::string_view, 5> kKnownClassNames = {"sweep_ball", "block", "guard",
                                                                     "keeper_out", "clear_wing"};
/// The most classes a set can hold (every known name once).
inline constexpr int kMaxClasses = static_cast<int>(kKnownClassNames.size());

/// The ordered list of intervention classes besides none: value 0 is none, value i + 1 the
/// i-th class. The default is the paper's {sweep_ball, block}.
class ClassSet {
 public:
  ClassSet();  ///< the paper's {sweep_ball, block}
  static ClassSet Paper() { return ClassSet(); }
  /// The set of `names` in order; nullopt, with *why naming the offending name, for an empty
  /// list, a name soty does not know (kKnownClassNames), "none", or a name given twice.
  static std::optional<ClassSet> FromNames(std::span<const std::string> names, std::string* why);
  /// FromNames of a comma-separated list ("sweep_ball,block,keeper_out").
  static std::optional<ClassSet> Parse(std::string_view comma_separated, std::string* why);

  int size() const { return static_cast<int>(names_.size()); }
  const std::vector<std::string>& names() const { return names_; }
  /// "none" for kNone, the class's name for 1..size(), "unknown" otherwise.
  std::string_view Name(LabelClass c) const;
  /// The class called `name` ("none" gives kNone); nullopt when the set has no such class.
  std::optional<LabelClass> Find(std::string_view name) const;
  /// True for none and the values 1..size().
  bool Contains(LabelClass c) const {
    return static_cast<int>(c) >= 0 && static_cast<int>(c) <= size();
  }
  bool IsPaper() const;
  /// The names joined by `separator`: "sweep_ball,block".
  std::string Joined(std::string_view separator = ",") const;
  /// The values and names as the files' description attributes give them:
  /// "0 none, 1 sweep_ball, 2 block".
  std::string Description() const;
  bool operator==(const ClassSet&) const = default;

 private:
  std::vector<std::string> names_;
};

/// The label tool's key (a digit) for a known class name: its position in kKnownClassNames + 1
/// (sweep_ball 1, block 2, guard 3, keeper_out 4, clear_wing 5); 0 for none; -1 otherwise.
int ClassKeyDigit(std::string_view name);

/// One value per class of a set, in the set's order (the intervention module's outputs, each
/// in [0, 1]). Holds at most kMaxClasses values, without allocating.
class ClassOutputs {
 public:
  ClassOutputs() = default;
  explicit ClassOutputs(int size);  ///< `size` zeros, 0 <= size <= kMaxClasses
  /// The paper's two outputs (sweep_ball, block): implicit, so that a rule written for the
  /// paper's set returns its std::array as before.
  ClassOutputs(const std::array<double, 2>& paper)  // NOLINT(google-explicit-constructor)
      : values_{paper[0], paper[1]}, size_(2) {}
  /// Back to the paper's two outputs; the set must be the paper's (size 2, checked).
  operator std::array<double, 2>() const;  // NOLINT(google-explicit-constructor)

  int size() const { return size_; }
  double& operator[](std::size_t i) { return values_[i]; }
  double operator[](std::size_t i) const { return values_[i]; }
  std::span<double> span() { return {values_.data(), static_cast<std::size_t>(size_)}; }
  std::span<const double> span() const { return {values_.data(), static_cast<std::size_t>(size_)}; }
  const double* begin() const { return values_.data(); }
  const double* end() const { return values_.data() + size_; }
  /// The largest value; 0 when empty.
  double Max() const;
  bool operator==(const ClassOutputs& o) const;

 private:
  std::array<double, kMaxClasses> values_{};
  int size_ = 0;
};

}  // namespace soty
