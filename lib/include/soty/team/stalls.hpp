#pragma once
// Stalls (Shim, Kim et al. 1997, section 6.2: with the plain zone defense, when the striker is
// blocked in the opponent's half "the others stand still and the game stalls"): a stall is a
// stretch of play longer than `min_seconds` in which no robot of the team makes progress:
// every robot stays within `progress_radius` of where it stood when the stretch began. A
// blocked robot pushing against another, or jiggling on the spot, makes no progress though it
// is not at rest. Counted once per stretch; held play (kick-off, free ball, any restart) is
// never a stall and ends one. This is the one stall rule; see docs/team.md.
#include <string>
#include <vector>

#include "soty/features/play.hpp"
#include "soty/geometry/vec2.hpp"

namespace soty::team {

struct StallParams {
  /// Metres: a robot that stays this close to where the stretch began makes no progress.
  double progress_radius = 0.05;
  double min_seconds = 2.0;  ///< seconds without progress for a stall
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
  std::vector<Vec2> anchor_;  ///< metres: each robot where the current stretch began
  double since_ = -1.0;       ///< seconds; start of the stretch, -1 for none
  bool counted_ = false;      ///< the current stretch is already a stall
  int stalls_ = 0;
  double stalled_ = 0.0;      ///< seconds of finished stalls
  double open_ = 0.0;         ///< seconds of the running stall
};

}  // namespace soty::team
