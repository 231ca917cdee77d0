#pragma once
// The team ASM of Shim, Kim et al. 1997, section 6 as a TeamController: roles and areas from a
// strategy, the plain or the modified zone defense (team/zone.hpp) choosing each robot's task,
// set-position plays after a restart (team/set_plays.hpp), and each robot's own ASM
// (agent::Agent, with the same intervention model for every robot) for the robot that has
// the ball. See docs/team.md.
//
// Robot k's ten situation variables (its intervention module): R is robot k itself, O the
// opponent robot nearest to the ball this frame (team::RobotObservation, as in the
// IndependentController).
#include <optional>
#include <string>
#include <vector>

#include "soty/agent/agent.hpp"
#include "soty/features/situation.hpp"
#include "soty/team/controller.hpp"
#include "soty/team/roles.hpp"
#include "soty/team/set_plays.hpp"
#include "soty/team/zone.hpp"

namespace soty::team {

struct ZoneControllerConfig {
  Strategy strategy;       ///< the team's roles and areas; robots.size() == team size
  Zone zone = Zone::kModified;
  ZoneParams params;
  /// Set-position plays after each restart; nullopt plays none (the zone defense at once).
  std::optional<SetPlayBook> set_plays;
  /// Metres: a set-play robot within this of its point runs its `then` action.
  double arrive_distance = 0.05;
  /// Positioning moves (hold, guard, block point, free place) with the firmware's IR
  /// obstacle avoidance (the robot steers round a robot in its way, docs/asm.md).
  bool avoid_teammates = true;
  bool IsValid(std::string* why) const;
};

class ZoneController : public TeamController {
 public:
  /// One agent per robot in id order (shape = [K]; the strategy has K robots). Throws
  /// UsageError for an invalid config or a team size the strategy does not have.
  ZoneController(ZoneControllerConfig config, std::vector<agent::Agent> agents);
  ~ZoneController() override;
  std::vector<agent::Decision> Step(const TeamObservation& observation) override;
  void Reset() override;

  /// The operator's switch at run time: from the next frame on the team plays `strategy`
  /// (same team size, else UsageError). The zone's memory (owner, free places) restarts.
  void SetStrategy(const Strategy& strategy);
  /// The operator's switch of the zone defense at run time (from the next frame on); the
  /// zone's memory restarts as with SetStrategy.
  void SetZone(Zone zone);
  const Strategy& strategy() const { return config_.strategy; }
  const ZoneControllerConfig& config() const { return config_; }
  /// The tasks of the last Step, shape = [K] (empty before the first).
  const std::vector<Assignment>& assignments() const { return assignments_; }
  /// True while a set play runs (the last Step was inside its seconds).
  bool set_play_active() const { return play_ != nullptr; }
  int num_robots() const { return static_cast<int>(agents_.size()); }

 private:
  ZoneControllerConfig config_;
  std::vector<agent::Agent> agents_;
  ModifiedZone modified_;
  std::vector<Assignment> assignments_;
  // Velocities for the actions a task runs directly (the agents keep their own).
  VelocityTracker ball_track_;
  std::vector<VelocityTracker> own_track_;
  std::vector<VelocityTracker> opp_track_;
  double last_time_ = -1.0;
  // Set plays.
  std::optional<Restart> pending_;  ///< the restart being taken (seen while not in play)
  const SetPlay* play_ = nullptr;   ///< the running play
  double play_start_ = 0.0;         ///< seconds, when play resumed
  Vec2 play_ball_;                  ///< metres, the ball when play resumed
  bool play_mirrored_ = false;      ///< the play runs as its mirror image (MirrorSetPlay)
  std::vector<bool> arrived_;       ///< per robot: at its set-play point
};

}  // namespace soty::team
