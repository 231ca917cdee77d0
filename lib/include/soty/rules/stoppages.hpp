#pragma once
// Which frames of a game log are normal play: the one stoppage mask. The teacher labels only
// these frames, `soty-train dataset` samples rows only from them and `soty-train evaluate`
// scores only them, so a dataset never holds a `none` row where the teacher could not label.
#include <string>
#include <vector>

#include "soty/core/options.hpp"
#include "soty/io/gamelog.hpp"

namespace soty::rules {

struct StoppageParams {
  /// Seconds after a kick-off or free-ball placement that still count as stoppage: the
  /// simulator's referee holds the placed robots still for RefereeDef::restart_pause
  /// (0.25 s), and the velocity window (0.1 s) needs the first frames of play after it.
  double restart_seconds = 0.3;
  /// restart_seconds finite and >= 0. Fills *why on failure.
  bool IsValid(std::string* why) const;
};

/// Which frames are normal play according to the log's events, shape = [num_frames]. Not
/// playable:
///  - from a goal event up to the next kick-off event (the ball is in the goal, robots are
///    being placed);
///  - from a kick-off or free-ball event while less than `restart_seconds` have passed since
///    it (by the frames' own times, so a live log's uneven frame times count right);
///  - from an end event on;
///  - where the ball or a robot was not observed (a camera's misses: ObservedFrames).
std::vector<bool> PlayableFrames(const io::GameLog& log, const StoppageParams& params = {});

/// Frames where the ball and every robot were observed (io::GameLog::FrameObserved), shape =
/// [num_frames]; all of them in a simulated or version 1 log.
std::vector<bool> ObservedFrames(const io::GameLog& log);

/// The frames where the referee placed ball and robots (kick-off and free-ball events inside
/// the log) and the first observed frame after each unobserved one (a camera's gap, where the
/// positions were placeholders), sorted, with frame 0 first: velocity estimates never reach
/// back across one.
std::vector<std::size_t> PlacementStarts(const io::GameLog& log);

}  // namespace soty::rules

namespace soty {

template <>
struct opt::Table<rules::StoppageParams> {
  using S = rules::StoppageParams;
  static constexpr std::array kEntries = {
      opt::Real(&S::restart_seconds, "restart_seconds", "s", opt::Closed(0, 60),
                "Frames this long after a restart still count as a stoppage"),
  };
};
static_assert(opt::Covers<rules::StoppageParams>());

}  // namespace soty
