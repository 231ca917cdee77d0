#pragma once
// The referee's vocabulary, shared by the simulator's referee, the game log, the ASM's
// supervisor and every tool that reads a log: what happened (EventKind) and what state play is
// in (PlayState). One type each, so that a log's events and a live referee's states need no
// translation.
#include <cstdint>

namespace soty {

/// A referee event in a game log (/events kind column): the values are the file format's.
enum class EventKind : std::int32_t { kKickoff = 0, kGoal = 1, kFreeBall = 2, kEnd = 3 };

/// What the referee says about the game right now.
enum class PlayState {
  kKickoff,   ///< robots are being placed for a kick-off; play starts on the next kPlay
  kPlay,      ///< normal play
  kFreeBall,  ///< the referee placed the ball for a free ball; play starts on the next kPlay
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
