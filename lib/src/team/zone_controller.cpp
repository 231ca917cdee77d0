#include "soty/team/zone_controller.hpp"

#include <algorithm>

#include "soty/agent/actions.hpp"
#include "soty/core/error.hpp"
#include "soty/team/independent.hpp"

namespace soty::team {

bool ZoneControllerConfig::IsValid(std::string* why) const {
  if (strategy.robots.empty()) {
    if (why) *why = "the strategy has no robots";
    return false;
  }
  if (!params.IsValid(why)) return false;
  if (!(arrive_distance > 0.0) || arrive_distance > 1.0) {
    if (why) *why = "arrive_distance must lie in (0, 1] metres";
    return false;
  }
  return true;
}

ZoneController::ZoneController(ZoneControllerConfig config, std::vector<agent::Agent> agents)
    : config_(std::move(config)), agents_(std::move(agents)), modified_(config_.params) {
  std::string why;
  if (!config_.IsValid(&why)) throw UsageError("team: " + why);
  if (agents_.size() != config_.strategy.robots.size()) {
    throw UsageError("team: strategy " + config_.strategy.name + " has " +
                     std::to_string(config_.strategy.robots.size()) + " robots, the team " +
                     std::to_string(agents_.size()));
  }
  const double window = agents_.front().config().intervention.situation.velocity_window;
  ball_track_ = VelocityTracker(window);
  own_track_.assign(agents_.size(), VelocityTracker(window));
}

ZoneController::~ZoneController() = default;

void ZoneController::Reset() {
  for (agent::Agent& a : agents_) a.Reset();
  modified_.Reset();
  assignments_.clear();
  ball_track_.Reset();
  for (VelocityTracker& t : own_track_) t.Reset();
  for (VelocityTracker& t : opp_track_) t.Reset();
  last_time_ = -1.0;
  pending_.reset();
  play_ = nullptr;
  play_mirrored_ = false;
}

void ZoneController::SetStrategy(const Strategy& strategy) {
  if (strategy.robots.size() != agents_.size()) {
    throw UsageError("team: strategy " + strategy.name + " has " +
                     std::to_string(strategy.robots.size()) + " robots, the team " +
                     std::to_string(agents_.size()));
  }
  config_.strategy = strategy;
  modified_.Reset();
}

void ZoneController::SetZone(Zone zone) {
  config_.zone = zone;
  modified_.Reset();
}

namespace {

// A positioning move (hold, guard, block point, free place, set-play point): not one of the
// six actions; it is logged as stop, or as block for a block or guard point.
agent::Decision Move(const agent::AgentConfig& cfg, const Pose& self, Vec2 target, int level,
                     agent::ActionId logged, bool avoid) {
  agent::Decision d;
  d.command = agent::MoveTo(cfg, self, ClipToPlayable(cfg.field, target, 0.5 * cfg.robot_size),
                            level, avoid);
  d.action = logged;
  d.internal_motive = logged;
  return d;
}

agent::Decision Run(const agent::AgentConfig& cfg, agent::ActionId action, const Scene& scene,
                    const agent::Decision& asm_decision) {
  agent::Decision d = asm_decision;
  d.command = agent::ActionCommand(action, cfg, scene);
  d.action = action;
  d.intervened = false;
  d.intervention = agent::ActionId::kUnknown;
  return d;
}

}  // namespace

std::vector<agent::Decision> ZoneController::Step(const TeamObservation& o) {
  const std::size_t n = agents_.size();
  if (o.own.size() != n) {
    throw UsageError("team: the observation holds " + std::to_string(o.own.size()) +
                     " own robots, the controller " + std::to_string(n));
  }
  const bool in_play = o.state == PlayState::kPlay;
  // Velocities for the directly run actions: restarted at every hold of play and whenever
  // time does not advance (as the agents' own).
  if (!in_play || o.time <= last_time_) {
    ball_track_.Reset();
    for (VelocityTracker& t : own_track_) t.Reset();
    for (VelocityTracker& t : opp_track_) t.Reset();
  }
  last_time_ = o.time;
  if (opp_track_.size() != o.opponents.size()) {
    opp_track_.assign(o.opponents.size(), VelocityTracker(ball_track_.window()));
  }
  ball_track_.Push(o.time, o.ball);
  for (std::size_t k = 0; k < n; ++k) own_track_[k].Push(o.time, o.own[k].position);
  for (std::size_t k = 0; k < o.opponents.size(); ++k) {
    opp_track_[k].Push(o.time, o.opponents[k].position);
  }

  // Every robot's own ASM runs every frame (its velocity estimates, supervisor and held
  // action stay current); robot k's O is the opponent nearest to the ball.
  const int opp = NearestToBall(o.opponents, o.ball);  // robot k's O, as RobotObservation's
  std::vector<agent::Decision> asm_decisions;
  asm_decisions.reserve(n);
  std::vector<Scene> scenes(n);
  for (std::size_t k = 0; k < n; ++k) {
    asm_decisions.push_back(agents_[k].Step(RobotObservation(o, k)));
    Scene& s = scenes[k];
    s.ball = o.ball;
    s.ball_velocity = ball_track_.Velocity();
    s.home = o.own[k];
    s.home_velocity = own_track_[k].Velocity();
    s.has_opponent = opp >= 0;
    if (opp >= 0) {
      s.opponent = o.opponents[static_cast<std::size_t>(opp)];
      s.opponent_velocity = opp_track_[static_cast<std::size_t>(opp)].Velocity();
    }
  }

  TeamView view;
  view.field = o.field;
  view.side = o.side;
  view.time = o.time;
  view.ball = o.ball;
  view.ball_velocity = ball_track_.Velocity();
  view.own = o.own;
  view.opponents = o.opponents;

  // Set plays: remember the restart while play is held; when play resumes, the play for it
  // (if any) runs for its seconds.
  if (!in_play) {
    if (o.restart) pending_ = o.restart;
    play_ = nullptr;
    modified_.Reset();
  } else if (pending_) {
    play_ = config_.set_plays ? config_.set_plays->Select(pending_->kind, TakerOf(*pending_, o.team))
                              : nullptr;
    pending_.reset();
    play_start_ = o.time;
    play_ball_ = o.ball;
    play_mirrored_ = play_ && MirrorSetPlay(o.field, o.side, *play_, config_.strategy, o.own,
                                            o.ball, config_.params.wall_inset);
    arrived_.assign(n, false);
  }
  if (play_ && o.time - play_start_ > play_->seconds) play_ = nullptr;

  const Strategy& strategy = config_.strategy;
  assignments_ = config_.zone == Zone::kPlain ? AssignPlain(strategy, view)
                                              : modified_.Assign(strategy, view);

  std::vector<agent::Decision> out(n);
  std::vector<const SetPlayMove*> moves(n, nullptr);
  bool play_chases = false;
  if (play_ && in_play) {
    for (std::size_t k = 0; k < n; ++k) {
      moves[k] = play_->MoveFor(strategy, static_cast<int>(k));
      play_chases = play_chases || (moves[k] && ThenChasesBall(moves[k]->then));
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    const agent::AgentConfig& cfg = agents_[k].config();
    const agent::ActionParams p = agent::EffectiveActionParams(cfg);
    const agent::Decision& mine = asm_decisions[k];
    // Held play and the supervisor's back-off win over every team task.
    if (!in_play || mine.stuck) {
      out[k] = mine;
      continue;
    }
    if (const SetPlayMove* m = moves[k]; m && m->then != Then::kZone) {
      const Vec2 point =
          MovePoint(o.field, o.side, *m, play_ball_, config_.params.wall_inset, play_mirrored_);
      if ((o.own[k].position - point).Norm() < config_.arrive_distance) arrived_[k] = true;
      // Half the play's time at most to get there; then the action whatever.
      if (o.time - play_start_ > 0.5 * play_->seconds) arrived_[k] = true;
      if (!arrived_[k] || m->then == Then::kHold) {
        out[k] = Move(cfg, o.own[k], point, p.position_level, agent::ActionId::kStop,
                      config_.avoid_teammates);
      } else {
        out[k] = Run(cfg, ThenAction(m->then), scenes[k], mine);
      }
      continue;
    }
    Assignment a = assignments_[k];
    // A set play's chaser has the ball: the zone's chaser of this frame waits (at home).
    if (play_chases && TaskChasesBall(a.task)) {
      a = {Task::kHold, HomeSpot(o.field, o.side, strategy.robots[k].area)};
    }
    switch (a.task) {
      case Task::kPlay: out[k] = mine; break;
      case Task::kSweep: out[k] = Run(cfg, agent::ActionId::kSweepBall, scenes[k], mine); break;
      case Task::kGuard:
      case Task::kBlock:
        out[k] = Move(cfg, o.own[k], a.target, p.block_level, agent::ActionId::kBlock,
                      config_.avoid_teammates);
        break;
      case Task::kHold:
      case Task::kFree:
        out[k] = Move(cfg, o.own[k], a.target, p.position_level, agent::ActionId::kStop,
                      config_.avoid_teammates);
        break;
    }
  }
  // Modified zone defense: the own goal area is the goal-keeper's; every other robot's
  // destination keeps its centre out of it (the referee's goal-area rule is a penalty kick).
  if (config_.zone == Zone::kModified && in_play) {
    const int keeper = strategy.GoalKeeper();
    for (std::size_t k = 0; k < n; ++k) {
      if (static_cast<int>(k) == keeper) continue;
      const double c = config_.params.goal_area_clearance;
      out[k].command.destination = AroundGoalArea(
          o.field, o.side, o.own[k].position,
          OutOfGoalArea(o.field, o.side, out[k].command.destination, c), c);
    }
    // The goal-keeper gives way: on its zone task (sweep or guard) it steers round a teammate
    // standing in its next steps (the firmware's IR obstacle avoidance), unless the ball is
    // coming at the own goal. The teammate, not on the ball, is leaving; before, the
    // goal-keeper's sweep or its way back to the goal line ran through it (docs/team.md).
    if (keeper >= 0 && !moves[static_cast<std::size_t>(keeper)] &&
        (assignments_[keeper].task == Task::kSweep || assignments_[keeper].task == Task::kGuard) &&
        agent::OwnFrame{o.side}.Vector(view.ball_velocity).x > -config_.params.yield_ball_speed) {
      agent::Decision& d = out[static_cast<std::size_t>(keeper)];
      if (TeammateInWay(o.own, keeper, d.command.destination, config_.params.yield_clearance,
                        config_.params.yield_look_ahead) >= 0) {
        d.command.avoid_obstacles = true;
      }
    }
  }
  // Each agent's supervisor watches the command its robot was sent (a robot waiting at its
  // spot is not stuck because its own ASM wanted it elsewhere).
  for (std::size_t k = 0; k < n; ++k) agents_[k].CommandSent(out[k].command);
  return out;
}

}  // namespace soty::team
