#pragma once
// Namespace soty::agent: `asm` is a C++ keyword.
// The ASM's action set, numbered as in the paper's Fig. 23, then the defence moves an
// intervention class may name (agent::DefenceMove, soty/agent/defence.hpp). Stored as int8 in
// game logs (-1 where unknown).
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
  kGuard = 7,      ///< agent::DefenceMove::kGuard, run by an intervention class "guard"
  kKeeperOut = 8,  ///< agent::DefenceMove::kKeeperOut ("keeper_out")
  kClearWing = 9,  ///< agent::DefenceMove::kClearWing ("clear_wing")
};
/// The largest action id (game logs hold -1 or 1..kMaxActionId).
inline constexpr int kMaxActionId = 9;

constexpr std::string_view ActionName(ActionId a) {
  switch (a) {
    case ActionId::kShoot: return "shoot";
    case ActionId::kInterceptBall: return "intercept_ball";
    case ActionId::kPositionToShoot: return "position_to_shoot";
    case ActionId::kSweepBall: return "sweep_ball";
    case ActionId::kStop: return "stop";
    case ActionId::kBlock: return "block";
    case ActionId::kGuard: return "guard";
    case ActionId::kKeeperOut: return "keeper_out";
    case ActionId::kClearWing: return "clear_wing";
    default: return "unknown";
  }
}

/// What the robot does for an intervention class called `name` (soty::kKnownClassNames):
/// sweep_ball and block the paper's actions, guard / keeper_out / clear_wing the defence
/// moves; kUnknown for any other name.
constexpr ActionId ClassAction(std::string_view name) {
  if (name == "sweep_ball") return ActionId::kSweepBall;
  if (name == "block") return ActionId::kBlock;
  if (name == "guard") return ActionId::kGuard;
  if (name == "keeper_out") return ActionId::kKeeperOut;
  if (name == "clear_wing") return ActionId::kClearWing;
  return ActionId::kUnknown;
}

}  // namespace soty::agent
