#pragma once
// The referee's vocabulary, shared by the simulator's referee, the game log, the ASM's
// supervisor and every tool that reads a log: what happened (EventKind) and what state play is
// in (PlayState). One type each, so that a log's events and a live referee's states need no
// translation.
#include <cstdint>

namespace soty {

/// A referee event in a game log (/events kind column): the values are the file format's.
/// Kinds 4-6 are the fouls' restarts of three-a-side play (docs/rules-and-robots.md "Fouls"); a
/// one-on-one game logs only kinds 0-3.
enum class EventKind : std::int32_t {
  kKickoff = 0,
  kGoal = 1,
  kFreeBall = 2,
  kEnd = 3,
  kPenaltyKick = 4,  ///< team = the kicker (the fouled team)
  kFreeKick = 5,     ///< team = the kicker (the fouled team)
  kGoalKick = 6,     ///< team = the kicker (the defending goal-keeper's team)
};

/// What the referee says about the game right now.
enum class PlayState {
  kKickoff,   ///< robots are being placed for a kick-off; play starts on the next kPlay
  kPlay,      ///< normal play
  kFreeBall,  ///< the referee placed the ball for a free ball; play starts on the next kPlay
};

/// True for the events at which the referee placed ball and robots (a restart: kick-off, free
/// ball, penalty kick, free kick, goal kick): velocity estimates never reach back across one.
constexpr bool IsPlacement(EventKind k) {
  return k == EventKind::kKickoff || k == EventKind::kFreeBall || k == EventKind::kPenaltyKick ||
         k == EventKind::kFreeKick || k == EventKind::kGoalKick;
}

/// The restarts the referee places ball and robots for (MiroSot / VSS rules, simplified;
/// docs/rules-and-robots.md "Fouls"). rules/placement.hpp places each of them.
enum class RestartKind : std::int32_t {
  kKickoff = 0,
  kPenaltyKick = 1,
  kFreeKick = 2,
  kFreeBall = 3,
  kGoalKick = 4,
};

/// A restart being taken: which, and by which team.
struct Restart {
  RestartKind kind = RestartKind::kKickoff;
  std::int32_t team = -1;  ///< team taking it (0, 1); -1 for a free ball (nobody's)
  bool operator==(const Restart&) const = default;
};

/// One referee event: in a game log (/events) and as the simulator's referee reports it.
struct Event {
  std::int64_t frame = 0;  ///< frame index the event happened at (visible from this frame on)
  EventKind kind = EventKind::kKickoff;
  std::int32_t team = -1;  ///< team index (0, 1): the scorer for a goal, the kicker for a
                           ///< kick-off; -1 where no team applies
  bool operator==(const Event&) const = default;
};

}  // namespace soty
