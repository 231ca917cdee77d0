#pragma once
// Stalls (Shim, Kim et al. 1997, section 6.2: with the plain zone defense "the others stand
// still and the game stalls"): a stall is a stretch of play in which every robot of a team is
// idle, slower than `idle_speed`, for more than `min_seconds`. Counted once per stretch; held
// play (kick-off, free ball, any restart) is never a stall and ends one. See docs/team.md.
#include <string>
#include <vector>

#include "soty/features/play.hpp"
#include "soty/features/situation.hpp"
#include "soty/geometry/vec2.hpp"

namespace soty::team {

struct StallParams {
  /// m/s: a robot slower than this is idle (the situation variables' still_speed: a robot
  /// that slow "moves in its heading direction", i.e. does not move).
  double idle_speed = SituationParams{}.still_speed;
  double min_seconds = 2.0;  ///< seconds all robots must be idle for a stall
  /// Seconds over which a robot's speed is estimated (the situation variables' window).
  double velocity_window = SituationParams{}.velocity_window;
  bool IsValid(std::string* why) const;
};

class StallCounter {
 public:
  explicit StallCounter(StallParams params = {});
  /// One frame of one team: the time (seconds, increasing), the referee's state and the
  /// team's robots (shape = [K], metres).
  void Push(double time, PlayState state, const std::vector<Pose>& robots);
  int stalls() const { return stalls_; }  ///< count
  double stalled_seconds() const;         ///< seconds in stalls, counted from their start
  const StallParams& params() const { return params_; }

 private:
  StallParams params_;
  std::vector<VelocityTracker> tracks_;
  double idle_since_ = -1.0;  ///< seconds; -1 while some robot moves
  bool counted_ = false;      ///< the current idle stretch is already a stall
  int stalls_ = 0;
  double stalled_ = 0.0;      ///< seconds of finished stalls
  double open_ = 0.0;         ///< seconds of the running stall
};

}  // namespace soty::team
