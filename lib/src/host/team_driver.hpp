#pragma once
// Private to lib host: the match host's team driver, one of HostCore's parts. It reads the
// team's robots and the others from a vision frame, decides through the team's controller
// (one on one is a team of one: pipeline::IndependentTeam; three a side: the zone
// controller of team::MakeTeamController, as soty-play match makes it) on what vision shows
// moved forward by the host's latency, and runs each robot's firmware here (the
// remote-brainless scheme: the 3-byte command in, wheel speeds out).
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "soty/features/play.hpp"
#include "soty/features/situation.hpp"
#include "soty/host/host.hpp"
#include "soty/link/firmware.hpp"
#include "soty/team/controller.hpp"
#include "soty/team/strategy.hpp"
#include "soty/team/zone_controller.hpp"

namespace soty::host {

/// A vision frame as the team sees it, in the team's order (K robots, then the others).
struct TeamFrame {
  Vec2 ball;                ///< metres
  std::vector<Pose> own;    ///< shape = [K]: as seen now, else where last seen
  std::vector<bool> found;  ///< shape = [K]: in this frame
  std::vector<bool> seen;   ///< shape = [K]: in this frame or an earlier one
  int found_count = 0;      ///< robots of the team in this frame
  /// The others the team tracks (one on one: --opponent; a team: every one seen so far, by
  /// id), each as seen now, else where last seen. shape = [M]
  std::vector<Pose> opponents;
  std::vector<std::uint32_t> opponent_ids;  ///< shape = [M]
  std::vector<bool> opponents_found;        ///< shape = [M]: in this frame
  std::vector<Pose> everyone;               ///< every robot in this frame (for the IR sensors)
};

class TeamDriver {
 public:
  /// The team of options.team_size robots; with options.play its controller, else none
  /// (recording only). Throws UsageError for an invalid agent or strategy.
  explicit TeamDriver(const HostOptions& options);
  ~TeamDriver();

  /// The team's ids: one on one --robot, a team 0..K-1. shape = [K]
  const std::vector<std::uint32_t>& ids() const { return ids_; }
  /// Reads `env`: the team's frame from now on (a robot not in it is where it was last seen).
  const TeamFrame& Read(const net::Environment& env);
  const TeamFrame& frame() const { return frame_; }
  /// The controller's decisions on the frame read last, taken at `t` (seconds), moved forward
  /// by the host's latency (latency_ms). Needs plays(). shape = [K]
  std::vector<agent::Decision> Decide(double t, PlayState state,
                                      const std::optional<Restart>& restart);
  /// Each robot's firmware on `decisions` into out's command, packet and wheels (robot 0's)
  /// and, with more than one robot, team_packets and team_wheels; a robot not in the frame
  /// stops. `dt`: seconds since the last frame.
  void Drive(const std::vector<agent::Decision>& decisions, double dt, HostOutput* out);
  /// A stop for every robot (robot 0 at `where`); the firmware forgets its move.
  HostOutput Stop(Vec2 where);
  /// After a placement: every history restarts.
  void Reset();

  bool plays() const { return controller_ != nullptr; }
  team::ZoneController* zone() const { return zone_; }
  const team::StrategyBook& book() const { return book_; }

 private:
  Pose Ahead(const Pose& p, const VelocityTracker& v) const;

  const HostOptions& o_;
  std::vector<std::uint32_t> ids_;
  TeamFrame frame_;
  std::unique_ptr<team::TeamController> controller_;
  team::ZoneController* zone_ = nullptr;  // controller_ when it is a zone controller
  team::StrategyBook book_;               // for the operator's `strategy NAME`
  std::vector<link::Firmware> firmware_;  // shape = [K]
  VelocityTracker ball_v_;
  std::vector<VelocityTracker> own_v_;       // shape = [K]
  std::vector<VelocityTracker> opponent_v_;  // shape = [M]
  std::vector<Pose> ahead_own_;              // shape = [K]: the last decision's positions
};

}  // namespace soty::host
