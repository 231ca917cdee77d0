#include "soty/team/zone.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "soty/agent/actions.hpp"
#include "soty/core/check.hpp"

namespace soty::team {

std::string_view ZoneName(Zone zone) { return zone == Zone::kPlain ? "plain" : "modified"; }

std::optional<Zone> ZoneFromName(std::string_view name) {
  if (name == "plain") return Zone::kPlain;
  if (name == "modified") return Zone::kModified;
  return std::nullopt;
}

std::string_view TaskName(Task task) {
  switch (task) {
    case Task::kPlay: return "play";
    case Task::kSweep: return "sweep";
    case Task::kHold: return "hold";
    case Task::kGuard: return "guard";
    case Task::kBlock: return "block";
    case Task::kFree: return "free";
  }
  return "unknown";
}

bool ZoneParams::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  const double values[] = {ball_clearance, guard_depth,    block_min_distance, still_ball_speed,
                           owner_near,     relief_time,    free_hysteresis,    wall_inset};
  for (double v : values) {
    if (!std::isfinite(v) || v < 0.0) return fail("zone parameters must be finite and >= 0");
  }
  if (relief_time <= 0.0) return fail("relief_time must be > 0 seconds");
  return true;
}

std::vector<int> BallAreaRobots(const Strategy& strategy, const TeamView& view) {
  std::vector<int> out;
  const int n = static_cast<int>(std::min(strategy.robots.size(), view.own.size()));
  for (int i = 0; i < n; ++i) {
    if (InArea(view.field, view.side, strategy.robots[i].area, view.ball)) out.push_back(i);
  }
  return out;
}

namespace {

double RobotSize(const FieldGeometry&) { return agent::AgentConfig{}.robot_size; }

Assignment ChaseFor(const Strategy& s, int i) {
  return {s.robots[i].role == Role::kGoalKeeper ? Task::kSweep : Task::kPlay, {}};
}

void CheckView(const Strategy& strategy, const TeamView& view) {
  SOTY_CHECK(strategy.robots.size() == view.own.size(),
             "strategy " + strategy.name + " has " + std::to_string(strategy.robots.size()) +
                 " robots, the team " + std::to_string(view.own.size()));
}

}  // namespace

Vec2 GuardPoint(const FieldGeometry& field, Side side, Vec2 ball, const ZoneParams& params,
                double robot_size) {
  const agent::OwnFrame own{side};
  const Vec2 b = own.Point(ball);
  const double half_mouth = std::max(0.0, 0.5 * field.goal_width - 0.5 * robot_size);
  const Vec2 p{-field.HalfLength() + params.guard_depth, std::clamp(b.y, -half_mouth, half_mouth)};
  return own.Point(p);
}

std::optional<Vec2> ZoneBlockPoint(const FieldGeometry& field, Side side, Vec2 ball,
                                   const ZoneParams& params) {
  const Vec2 g = field.GoalCentre(side);
  const Vec2 d = ball - g;
  const double dist = (d).Norm();
  const double far = dist - params.ball_clearance;
  if (far < params.block_min_distance) return std::nullopt;
  // Outside the own goal area (only the goal-keeper may stand there: the referee's penalty
  // rule, docs/simulator.md "Fouls"), stepping out along the line when needed.
  for (double s = std::clamp(0.5 * dist, params.block_min_distance, far); s <= far + 1e-12;
       s += 0.01) {
    const Vec2 p = ClipToField(field, g + d * (s / dist), params.wall_inset);
    // Clipping at a wall may bring it nearer the ball: then there is no room to block.
    if ((p - ball).Norm() < params.ball_clearance) return std::nullopt;
    if (!field.InGoalArea(side, p)) return p;
  }
  return std::nullopt;
}

std::vector<Assignment> AssignPlain(const Strategy& strategy, const TeamView& view) {
  CheckView(strategy, view);
  std::vector<Assignment> out(view.own.size());
  const bool playable = BallPlayable(view.field, view.ball);
  const std::vector<int> in = BallAreaRobots(strategy, view);
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i] = {Task::kHold, HomeSpot(view.field, view.side, strategy.robots[i].area)};
  }
  if (!playable) return out;
  for (int i : in) out[i] = ChaseFor(strategy, i);
  return out;
}

ModifiedZone::ModifiedZone(ZoneParams params) : params_(params) {
  std::string why;
  SOTY_CHECK(params_.IsValid(&why), why);
}

void ModifiedZone::Reset() {
  owner_ = -1;
  still_since_ = -1.0;
  relief_owner_ = -1;
  relief_until_ = -1.0;
  free_.clear();
  has_free_.clear();
}

std::vector<Assignment> ModifiedZone::Assign(const Strategy& strategy, const TeamView& view) {
  CheckView(strategy, view);
  const int n = static_cast<int>(view.own.size());
  if (static_cast<int>(free_.size()) != n) {
    free_.assign(n, Vec2{});
    has_free_.assign(n, false);
  }
  const int keeper = strategy.GoalKeeper();
  const double robot = RobotSize(view.field);
  std::vector<Assignment> out(n);
  auto dist_to_ball = [&](int i) { return (view.own[i].position - view.ball).Norm(); };
  if (!BallPlayable(view.field, view.ball)) {
    for (int i = 0; i < n; ++i) {
      out[i] = i == keeper ? Assignment{Task::kGuard, GuardPoint(view.field, view.side, view.ball,
                                                                params_, robot)}
                           : Assignment{Task::kHold,
                                        HomeSpot(view.field, view.side, strategy.robots[i].area)};
    }
    owner_ = -1;
    still_since_ = -1.0;
    return out;
  }

  // Who has the priority: a robot whose area holds the ball; with none, any robot but the
  // goal-keeper (the others may go anywhere); the current owner is kept while it qualifies.
  std::vector<int> candidates = BallAreaRobots(strategy, view);
  if (candidates.empty()) {
    for (int i = 0; i < n; ++i) {
      if (i != keeper) candidates.push_back(i);
    }
    if (candidates.empty()) candidates.push_back(0);
  }
  auto nearest = [&](const std::vector<int>& among, int except) {
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (int i : among) {
      if (i == except) continue;
      const double d = dist_to_ball(i);
      if (d < best_d) best_d = d, best = i;
    }
    return best;
  };
  int owner = -1;
  const bool ball_in_goal_area = view.field.InGoalArea(view.side, view.ball);
  if (keeper >= 0 && ball_in_goal_area) {
    // The goal area is the goal-keeper's alone: a second robot in it with the ball there is
    // a penalty kick.
    owner = keeper;
    relief_owner_ = -1;
  } else if (relief_owner_ >= 0 && view.time < relief_until_) {
    owner = relief_owner_;
  } else {
    relief_owner_ = -1;
    if (std::find(candidates.begin(), candidates.end(), owner_) != candidates.end()) {
      owner = owner_;
    } else {
      owner = nearest(candidates, -1);
    }
  }
  // The stall: the ball lies still with the owner on it (blocked, or jammed with an
  // opponent). After relief_time the priority passes to the nearest other robot that is not
  // the goal-keeper, for relief_time.
  const bool still = (view.ball_velocity).Norm() < params_.still_ball_speed;
  if (still && dist_to_ball(owner) < params_.owner_near && !(keeper >= 0 && ball_in_goal_area)) {
    if (still_since_ < 0.0) still_since_ = view.time;
    if (view.time - still_since_ >= params_.relief_time) {
      std::vector<int> others;
      for (int i = 0; i < n; ++i) {
        if (i != keeper) others.push_back(i);
      }
      const int next = nearest(others, owner);
      if (next >= 0) {
        owner = next;
        relief_owner_ = next;
        relief_until_ = view.time + params_.relief_time;
      }
      still_since_ = -1.0;
    }
  } else {
    still_since_ = -1.0;
  }
  owner_ = owner;
  out[owner] = ChaseFor(strategy, owner);

  // The others, in order: goal-keeper guards, one defender blocks, the rest go free.
  std::vector<Vec2> taken;  // places already given (and the robots that stay where they are)
  taken.push_back(view.own[owner].position);
  if (keeper >= 0 && keeper != owner) {
    out[keeper] = {Task::kGuard, GuardPoint(view.field, view.side, view.ball, params_, robot)};
    taken.push_back(out[keeper].target);
  }
  bool blocked = false;
  const std::optional<Vec2> block = ZoneBlockPoint(view.field, view.side, view.ball, params_);
  const bool ball_own_half = ToFractions(view.field, view.side, view.ball).x < 0.0;
  for (int i = 0; i < n; ++i) {
    if (i == owner || i == keeper) continue;
    if (!blocked && block && ball_own_half && strategy.robots[i].role == Role::kDefender) {
      out[i] = {Task::kBlock, *block};
      taken.push_back(*block);
      blocked = true;
      has_free_[i] = false;
      continue;
    }
    // A free place: on a grid over the field, away from every other robot and the places
    // already given, clear of the ball, not too far from the robot's home spot.
    const Vec2 home = HomeSpot(view.field, view.side, strategy.robots[i].area);
    auto score = [&](Vec2 p) {
      // Clear of the ball, and out of the own penalty area (three robots in it are a free
      // kick; the goal-keeper is there already).
      if ((p - view.ball).Norm() < params_.ball_clearance ||
          view.field.InPenaltyArea(view.side, p)) {
        return -std::numeric_limits<double>::infinity();
      }
      double room = 0.35;
      for (int k = 0; k < n; ++k) {
        if (k != i) room = std::min(room, (view.own[k].position - p).Norm());
      }
      for (const Pose& o : view.opponents) room = std::min(room, (o.position - p).Norm());
      for (Vec2 t : taken) room = std::min(room, (t - p).Norm());
      return room - 0.5 * (p - home).Norm();
    };
    Vec2 best = home;
    double best_score = score(home);
    for (double u : {-0.35, -0.2, -0.05, 0.1, 0.25, 0.38}) {
      for (double v : {-0.36, -0.18, 0.0, 0.18, 0.36}) {
        const Vec2 p = ClipToField(view.field, FromFractions(view.field, view.side, {u, v}),
                                   params_.wall_inset);
        const double sc = score(p);
        if (sc > best_score) best_score = sc, best = p;
      }
    }
    if (has_free_[i] && score(free_[i]) + params_.free_hysteresis >= best_score) {
      best = free_[i];
    }
    free_[i] = best;
    has_free_[i] = true;
    out[i] = {Task::kFree, best};
    taken.push_back(best);
  }
  return out;
}

}  // namespace soty::team
