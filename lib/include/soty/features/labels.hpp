#pragma once
// Label classes shared by labelling, datasets and the intervention module.
#include <cstdint>
#include <optional>
#include <string_view>

namespace soty {

/// Stored as int8 in files: 0 none, 1 sweep_ball, 2 block.
enum class LabelClass : std::int8_t { kNone = 0, kSweepBall = 1, kBlock = 2 };

constexpr std::string_view LabelClassName(LabelClass c) {
  switch (c) {
    case LabelClass::kSweepBall: return "sweep_ball";
    case LabelClass::kBlock: return "block";
    default: return "none";
  }
}
constexpr std::optional<LabelClass> LabelClassFromName(std::string_view s) {
  if (s == "none") return LabelClass::kNone;
  if (s == "sweep_ball") return LabelClass::kSweepBall;
  if (s == "block") return LabelClass::kBlock;
  return std::nullopt;
}

}  // namespace soty
