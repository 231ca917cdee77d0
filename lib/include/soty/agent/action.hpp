#pragma once
// Namespace soty::agent: `asm` is a C++ keyword.
// The ASM's action set, numbered as in the paper's Fig. 23. Stored as int8 in game logs
// (-1 where unknown).
#include <cstdint>
#include <string_view>

namespace soty::agent {

enum class ActionId : std::int8_t {
  kUnknown = -1,
  kShoot = 1,
  kInterceptBall = 2,
  kPositionToShoot = 3,
  kSweepBall = 4,
  kStop = 5,
  kBlock = 6,
};

constexpr std::string_view ActionName(ActionId a) {
  switch (a) {
    case ActionId::kShoot: return "shoot";
    case ActionId::kInterceptBall: return "intercept_ball";
    case ActionId::kPositionToShoot: return "position_to_shoot";
    case ActionId::kSweepBall: return "sweep_ball";
    case ActionId::kStop: return "stop";
    case ActionId::kBlock: return "block";
    default: return "unknown";
  }
}

}  // namespace soty::agent
