#pragma once
// The frame pipeline: one frame of a game, the same stages whatever feeds it.
//
//   source ─► referee ─► sensing ─► controllers ─► link ─► log
//   (truth)   (rules,     (what the   (each team a   (commands  (FrameRecord,
//              placements  host has:   TeamController; to the     events)
//              by Hands)   period,     one on one is   robots)
//                          latency,    a team of one)
//                          drops, noise)
//
// FrameLoop::Step calls the stages in order on a FrameSource, as b2World::Step calls collide,
// solve and TOI. The simulator's games (game::RunGame: soty-record sim, soty-play match, one on
// one and three a side) feed it from sim::World through its camera model; a live host feeds
// it from the network. The loop knows no physics: it reaches the world only through the
// source, so what it links is Box2D-free.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "soty/agent/agent.hpp"
#include "soty/features/play.hpp"
#include "soty/geometry/vec2.hpp"
#include "soty/io/gamelog.hpp"
#include "soty/link/command.hpp"
#include "soty/link/odometry.hpp"
#include "soty/nn/model.hpp"
#include "soty/rules/referee.hpp"
#include "soty/team/controller.hpp"
#include "soty/team/stalls.hpp"

namespace soty::pipeline {

/// What the camera saw in one frame. The source owns the poses (valid until its next Sense).
struct View {
  double time = 0.0;             ///< seconds since the source's start
  Vec2 ball;                     ///< metres
  std::span<const Pose> robots;  ///< shape = [N], metres / radians, in the source's robot order
};

/// One frame's sensing: what the camera measured (logged) and what the hosts have now.
struct Sensed {
  const View* camera = nullptr;  ///< this frame's measurement (the log holds it)
  const View* host = nullptr;    ///< the newest frame that has reached the hosts
  bool observed = true;          ///< the camera frame of this frame was taken and not lost
  double age = 0.0;              ///< seconds: how old `host` is now
  bool delivered = true;         ///< a camera frame reached the hosts in this frame
  /// Per robot, when the camera saw some robots and not others (a live host's vision): 1 seen,
  /// 0 not (its pose is the last seen). Empty: every robot as `observed`. shape = [N] or [0]
  std::span<const std::uint8_t> robots_observed;
};

/// Where frames come from and where commands go: the simulator's world behind its camera
/// model, a network vision feed, a camera. Its Hands carry out the referee's placements.
class FrameSource : public rules::Hands {
 public:
  ~FrameSource() override;
  /// The state the referee judges this frame (the simulator's truth; a live host's vision).
  virtual const rules::PitchState& Truth() = 0;
  /// What the hosts see this frame, after the referee's placements.
  virtual Sensed Sense() = 0;
  /// Robot k's command for this frame (k in the source's robot order).
  virtual void Send(int k, const link::RobotCommand& command) = 0;
  /// On to the next frame: the simulator steps its world (the one place a world is stepped
  /// outside sim: game::SimSource).
  virtual void Advance() = 0;
};

/// The referee stage when it is not the loop's own rules::Referee: a live host's referee,
/// which is soty's on live vision or the league's (its commands arrive between frames).
class RefereeStage {
 public:
  virtual ~RefereeStage();
  /// This frame's truth; placements through `hands` (or the stage's own).
  virtual void Update(const rules::PitchState& truth, rules::Hands& hands) = 0;
  virtual PlayState state() const = 0;
  virtual const std::optional<Restart>& restart() const = 0;
  virtual const std::vector<Event>& events() const = 0;  ///< every event so far, in order
  virtual bool finished() const = 0;
  virtual std::array<int, 2> score() const = 0;
};

/// R's intervention module, or a rule in its place, or neither (the plain ASM). The one
/// place where the home team (team 0) gets it: every runner and the host build agents here.
struct Intervention {
  std::optional<nn::Model> model;    ///< the trained module
  agent::InterventionPolicy policy;  ///< a rule in place of a model (used without a model)
  /// Team `team`'s agent: team 0 (R) with the model, else the policy, else neither; the
  /// other team the plain ASM.
  agent::Agent MakeAgent(const agent::AgentConfig& config, int team) const;
};

/// The adjustments every runner makes to an agent for the host it plays on: an agent not told
/// its camera's noise allows for the world's (rules::NoiseMargin), and its anti-chattering hold
/// lasts the same time whatever the host's loop rate (rules::DecisionsFor).
agent::AgentConfig ForHost(agent::AgentConfig config, double position_noise, double frame_period,
                           double camera_period, bool control_on_frames);

/// The baseline team (team::IndependentController): one agent per robot, each
/// Intervention::MakeAgent(config, team). K >= 1; one on one is a team of one.
std::unique_ptr<team::TeamController> IndependentTeam(const agent::AgentConfig& config, int team,
                                                      int robots, const Intervention& intervention);

struct TeamStats {
  int goals = 0;
  /// Frames in which the team's robot had each action selected, indexed by ActionId value
  /// (index 0 counts kUnknown). shape = [7]
  std::array<std::int64_t, 7> action_frames{};
  std::int64_t intervened_frames = 0;  ///< frames the intervention module overrode the motive
  double distance = 0.0;               ///< metres the robot travelled
  /// Three a side (team_size > 1) only, else 0: stretches of play in which all the team's
  /// robots were idle for more than 2 s (team::StallCounter, docs/team.md), count; the seconds
  /// they lasted; and teammate collisions, the times two robots of the team started touching
  /// (sim::World::RobotsTouching) after at least 0.5 s apart, count.
  int stalls = 0;
  double stalled_seconds = 0.0;
  int teammate_collisions = 0;
};

/// One robot's share of its team's statistics.
struct RobotStats {
  int team = 0;  ///< 0 or 1
  int id = 0;    ///< id within the team
  /// Frames in which the robot had each action selected, by ActionId value. shape = [7]
  std::array<std::int64_t, 7> action_frames{};
  std::int64_t intervened_frames = 0;  ///< frames the intervention module overrode the motive
  double distance = 0.0;               ///< metres the robot travelled
};

struct GameResult {
  std::array<int, 2> goals{};  ///< goals per team (team 0 = R, team 1 = O)
  std::int64_t frames = 0;     ///< frames played and logged
  double duration = 0.0;       ///< seconds of game time
  int kickoffs = 0;
  int free_balls = 0;
  int penalty_kicks = 0;  ///< the fouls' restarts (three a side)
  int free_kicks = 0;
  int goal_kicks = 0;
  /// Penalty kicks, free kicks and goal kicks awarded to each team (taken by it).
  std::array<int, 2> fouls_for{};
  std::array<TeamStats, 2> teams;  ///< each team's robots summed
  std::vector<RobotStats> robots;  ///< per robot, in the world's (and log's) order, shape = [N]
  std::vector<io::Event> events;   ///< the referee's events, as logged
  std::string uuid;                ///< the log's UUID
  std::optional<io::GameLog> log;  ///< the whole log, when kept
};

struct LoopConfig {
  rules::RefereeDef referee;    ///< the game's rules (its seed set)
  /// Another referee in place of rules::Referee(referee) (not owned; must outlive the loop).
  RefereeStage* referee_stage = nullptr;
  /// Whether the loop drives each team (a controller, commands through the source); a team
  /// not driven (the other team of a live host) is only seen and logged (action -1).
  std::array<bool, 2> driven{true, true};
  rules::PitchDef pitch;        ///< field, frame period, sizes
  std::array<Side, 2> sides{};  ///< the goal each team defends
  /// Each robot's team and id, in the source's (and the log's) order: team t's robots are
  /// contiguous, in id order. shape = [N]
  std::vector<rules::RobotSlot> slots;
  /// The teams' controllers (a team with no robot or not driven has none).
  std::array<std::unique_ptr<team::TeamController>, 2> controllers;
  /// A host whose loop runs at the camera's rate decides only when a frame reaches it; the
  /// robots carry on with the last command, and the log repeats the last action.
  bool control_on_frames = false;
  /// Hosts that keep their robots' dead reckoning (sim::SensingDef::track_odometry): each
  /// robot's command is sent in its believed frame (link::OdometryTracker).
  std::optional<link::EncoderCalibration> odometry;
  /// The log's observed flags (frames of a camera that is not ideal).
  bool log_observed = false;
  /// Stalls of each team (team::StallCounter, from the truth), three a side.
  bool count_stalls = false;
  io::GameLogWriter* writer = nullptr;  ///< frames and events go here (not owned), or nowhere
  io::GameLog* log = nullptr;           ///< and here, when kept (not owned)
};

/// One game's frames, stage by stage (the header's picture).
class FrameLoop {
 public:
  /// Throws UsageError for slots that are not grouped by team or a team with robots and no
  /// controller.
  explicit FrameLoop(LoopConfig config);
  ~FrameLoop();
  FrameLoop(const FrameLoop&) = delete;
  FrameLoop& operator=(const FrameLoop&) = delete;

  /// One frame: the referee on the source's truth (placing through it), the teams on what
  /// their hosts see, the commands out through the source, the frame logged. Call until
  /// finished(); the last frame is logged and not to be stepped by the source.
  void Step(FrameSource& source);
  /// The whole game: Step, then the source's Advance, until finished(); `after_frame` (if set)
  /// runs after each Advance.
  void Run(FrameSource& source, const std::function<void()>& after_frame = {});
  bool finished() const { return referee_->finished(); }
  const RefereeStage& referee() const { return *referee_; }
  /// This frame's record (what the log got) and each robot's decision (driven teams).
  const io::FrameRecord& record() const { return record_; }
  const agent::Decision& decision(int k) const { return decisions_.at(static_cast<std::size_t>(k)); }
  /// The statistics so far (goals, restarts, actions, stalls; the source adds distances).
  GameResult& result() { return result_; }
  /// The game's frames (rules::Referee::num_frames); 0 with a referee_stage (open-ended).
  std::int64_t num_frames() const;

 private:
  void ForwardEvents();
  class OwnReferee;
  LoopConfig c_;
  std::unique_ptr<OwnReferee> own_;  // without a referee_stage
  RefereeStage* referee_ = nullptr;
  std::vector<agent::Decision> decisions_;
  std::vector<agent::Decision> step_decisions_;  // a team's, reused every frame
  int num_teams_ = 0;
  std::array<int, 2> first_{};  // index of each team's first robot
  std::array<int, 2> count_{};  // robots of each team
  GameResult result_;
  io::FrameRecord record_;
  std::vector<bool> intervened_;
  std::size_t events_seen_ = 0;
  bool placed_ = false;
  std::vector<link::OdometryTracker> odometry_;
  std::array<team::TeamObservation, 2> obs_;
  std::array<team::StallCounter, 2> stalls_;
};

}  // namespace soty::pipeline
