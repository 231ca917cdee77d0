#pragma once
// Private to lib host: the match host's team driver, one of HostCore's parts, and the frame
// loop's source there (pipeline::FrameSource): it reads the team's robots and the others from
// a vision frame, hands them to the loop as truth and, moved forward by the host's latency, as
// what the team sees; it makes the team's controller (one on one a team of one:
// pipeline::IndependentTeam; three a side team::MakeTeamController, as soty-play match makes
// it) for the loop, and runs each robot's firmware on the loop's commands (the
// remote-brainless scheme: the 3-byte command in, wheel speeds out).
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "soty/features/play.hpp"
#include "soty/features/situation.hpp"
#include "soty/host/host.hpp"
#include "soty/link/firmware.hpp"
#include "soty/pipeline/frame_loop.hpp"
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

/// The frame loop's source in the live host (pipeline::FrameSource): vision's frame as truth
/// and as what the team sees (moved forward by latency_ms), the commands to each robot's
/// firmware, the referee's placements as the moment every history restarts.
class TeamDriver final : public pipeline::FrameSource {
 public:
  /// The team of options.team_size robots; with options.play its controller, else none
  /// (recording only). Throws UsageError for an invalid agent or strategy.
  explicit TeamDriver(const HostOptions& options);
  ~TeamDriver() override;

  /// The team's ids: one on one --robot, a team 0..K-1. shape = [K]
  const std::vector<std::uint32_t>& ids() const { return ids_; }
  /// Reads `env`, taken at `t` (seconds since the log's start): the team's frame from now on
  /// (a robot not in it is where it was last seen).
  const TeamFrame& Read(const net::Environment& env, double t);
  /// The robots of the frame loop, fixed at the first frame: the team's, then the others
  /// `opponents` (indices into frame().opponent_ids).
  void SetLayout(std::vector<std::size_t> opponents);
  /// The team's controller, for the frame loop (once; null when recording only).
  std::unique_ptr<team::TeamController> TakeController() { return std::move(controller_); }

  // pipeline::FrameSource
  const rules::PitchState& Truth() override { return truth_; }
  pipeline::Sensed Sense() override;
  void Send(int k, const link::RobotCommand& command) override;
  void Advance() override {}  // the next frame comes from the network
  void PlaceBall(Vec2) override { placed_ = true; }
  void PlaceRobot(int, const Pose&) override { placed_ = true; }
  void SetHeld(bool) override {}  // the host stops the robots while the referee holds them

  /// Each robot's firmware on the loop's commands of this frame into out's command, packet
  /// and wheels (robot 0's) and, with more than one robot, team_packets and team_wheels; a
  /// robot not in the frame stops. `dt`: seconds since the last frame.
  void Drive(double dt, HostOutput* out);
  /// A stop for every robot (robot 0 at `where`); the firmware forgets its move.
  HostOutput Stop(Vec2 where);
  /// After a placement: every history restarts (the controller's is the loop's).
  void Reset();

  bool plays() const { return o_.play; }
  team::ZoneController* zone() const { return zone_; }
  const team::StrategyBook& book() const { return book_; }

 private:
  Pose Ahead(const Pose& p, const VelocityTracker& v) const;

  const HostOptions& o_;
  std::vector<std::uint32_t> ids_;
  TeamFrame frame_;
  double t_ = 0.0;                   // seconds since the log's start, the frame read last
  std::vector<std::size_t> layout_;  // the loop's other robots, indices into opponent_ids
  rules::PitchState truth_;          // the loop's robots as vision shows them
  pipeline::View camera_, host_;     // ... and as the team sees them
  std::vector<Pose> camera_poses_, host_poses_;
  std::vector<std::uint8_t> observed_;
  bool placed_ = false;  // the referee placed the robots this frame
  std::unique_ptr<team::TeamController> controller_;
  team::ZoneController* zone_ = nullptr;      // the controller when it is a zone controller
  team::StrategyBook book_;                   // for the operator's `strategy NAME`
  std::vector<link::Firmware> firmware_;      // shape = [K]
  std::vector<link::RobotCommand> commands_;  // shape = [K], this frame's
  VelocityTracker ball_v_;
  std::vector<VelocityTracker> own_v_;       // shape = [K]
  std::vector<VelocityTracker> opponent_v_;  // shape = [M]
};

}  // namespace soty::host
