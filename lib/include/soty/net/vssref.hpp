#pragma once
// VSSReferee's protocol (the IEEE Very Small Size league's referee) as plain structs, with
// codecs over the project's own lib/src/net/proto/vssref.proto (docs/host.md). Decoders take
// any bytes and never crash; see firasim.hpp for the rules.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace soty::net {

enum class Foul : int {
  kFreeKick = 0,
  kPenaltyKick = 1,
  kGoalKick = 2,
  kFreeBall = 3,
  kKickoff = 4,
  kStop = 5,
  kGameOn = 6,
  kHalt = 7,
};
enum class TeamColor : int { kBlue = 0, kYellow = 1, kNone = 2 };

/// Referee to teams.
struct RefereeCommand {
  Foul foul = Foul::kFreeKick;
  TeamColor team = TeamColor::kBlue;  ///< the team the foul is for (kNone for STOP, GAME_ON)
  int quadrant = 0;                   ///< 0 none, 1..4: 1 is (+x, +y), counter-clockwise
  double timestamp = 0;               ///< seconds, the referee's clock
  int half = 0;                       ///< the game half as the referee numbers it
  bool operator==(const RefereeCommand&) const = default;
};

struct PlacedRobot {
  std::uint32_t id = 0;
  double x = 0, y = 0;     ///< metres
  double orientation = 0;  ///< DEGREES (VSSReferee's convention)
  bool operator==(const PlacedRobot&) const = default;
};

/// Teams to referee: where the team wants its robots after a foul.
struct Placement {
  TeamColor team = TeamColor::kBlue;
  std::vector<PlacedRobot> robots;
  bool operator==(const Placement&) const = default;
};

/// The VSSReferee quadrant (1..4) of a point of the field (metres, origin at the centre):
/// 1 is (+x, +y), then counter-clockwise; a point on an axis counts as the + side.
inline int QuadrantOf(double x, double y) {
  return x >= 0 ? (y >= 0 ? 1 : 4) : (y >= 0 ? 2 : 3);
}

/// nullopt (with *why) for bytes that do not parse, longer than kMaxDatagram, an unknown foul,
/// colour or quadrant, or a timestamp that is not finite.
std::optional<RefereeCommand> DecodeRefereeCommand(std::span<const std::uint8_t> bytes,
                                                   std::string* why = nullptr);
std::vector<std::uint8_t> EncodeRefereeCommand(const RefereeCommand& command);
std::optional<Placement> DecodePlacement(std::span<const std::uint8_t> bytes,
                                         std::string* why = nullptr);
std::vector<std::uint8_t> EncodePlacement(const Placement& placement);

}  // namespace soty::net
