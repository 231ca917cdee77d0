#include "soty/team/zone.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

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
  const double values[] = {ball_clearance,        guard_depth,      block_min_distance,
                           blocked_ball_distance, owner_near,       relief_time,
                           free_hysteresis,       wall_inset,       keeper_margin,
                           goal_area_clearance,   path_clearance,   support_distance,
                           yield_clearance,       yield_look_ahead, yield_ball_speed};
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
  // rule, docs/rules-and-robots.md "Fouls"), stepping out along the line when needed.
  for (double s = std::clamp(0.5 * dist, params.block_min_distance, far); s <= far + 1e-12;
       s += 0.01) {
    const Vec2 p = ClipToField(field, g + d * (s / dist), params.wall_inset);
    // Clipping at a wall may bring it nearer the ball: then there is no room to block.
    if ((p - ball).Norm() < params.ball_clearance) return std::nullopt;
    if (!field.InGoalArea(side, p)) return p;
  }
  return std::nullopt;
}

bool NearGoalArea(const FieldGeometry& field, Side side, Vec2 p, double margin) {
  const Vec2 q = agent::OwnFrame{side}.Point(p);
  return q.x < -field.HalfLength() + field.goal_area_depth + margin &&
         std::abs(q.y) < 0.5 * field.goal_area_width + margin;
}

Vec2 OutOfGoalArea(const FieldGeometry& field, Side side, Vec2 p, double clearance) {
  if (!NearGoalArea(field, side, p, clearance)) return p;
  const agent::OwnFrame own{side};
  Vec2 q = own.Point(p);
  const double front = -field.HalfLength() + field.goal_area_depth + clearance;
  const double flank = 0.5 * field.goal_area_width + clearance;
  // Out through the nearer open side: the front edge or the flank on q's side.
  if (front - q.x <= flank - std::abs(q.y)) {
    q.x = front;
  } else {
    q.y = q.y < 0.0 ? -flank : flank;
  }
  return own.Point(q);
}

Vec2 AroundGoalArea(const FieldGeometry& field, Side side, Vec2 from, Vec2 to, double clearance) {
  const double inside = 0.5 * clearance;  // a robot this far in has left it (hysteresis)
  if (NearGoalArea(field, side, from, inside)) return OutOfGoalArea(field, side, from, clearance);
  bool crosses = false;
  for (int i = 1; i <= 32 && !crosses; ++i) {
    crosses = NearGoalArea(field, side, from + (to - from) * (i / 32.0), inside);
  }
  if (!crosses) return to;
  const agent::OwnFrame own{side};
  const Vec2 f = own.Point(from);
  const double front = -field.HalfLength() + field.goal_area_depth + clearance;
  const double flank = 0.5 * field.goal_area_width + clearance;
  return own.Point({front, f.y < 0.0 ? -flank : flank});
}

int TeammateInWay(const std::vector<Pose>& own, int self, Vec2 to, double clearance,
                  double look_ahead) {
  const Vec2 from = own[static_cast<std::size_t>(self)].position;
  const Vec2 way = to - from;
  const double length = way.Norm();
  if (length <= 0.0) return -1;
  const Vec2 dir = way * (1.0 / length);
  const Vec2 end = from + dir * std::min(length, look_ahead);
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (int k = 0; k < static_cast<int>(own.size()); ++k) {
    if (k == self) continue;
    const Vec2 q = own[static_cast<std::size_t>(k)].position;
    const Vec2 r = q - from;
    if (r.x * dir.x + r.y * dir.y <= 0.0) continue;  // behind: moving away from it
    const double d = SegmentDistance(q, from, end);
    if (d < clearance && r.Norm() < best_d) best_d = r.Norm(), best = k;
  }
  return best;
}

double DistanceToOwnerPath(const FieldGeometry& field, Side side, Vec2 owner, Vec2 ball, Vec2 p) {
  const Vec2 goal = field.GoalCentre(side == Side::kNegX ? Side::kPosX : Side::kNegX);
  return std::min(SegmentDistance(p, owner, ball), SegmentDistance(p, ball, goal));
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
  // The goal area is the goal-keeper's, and a ball near it too: a teammate following the
  // ball in is a penalty kick.
  // A ball in the goal-keeper's own area is the goal-keeper's too (it sweeps it out; a
  // field robot coming from upfield would go round the ball into the keeper's path).
  const bool ball_in_goal_area =
      keeper >= 0 && (NearGoalArea(view.field, view.side, view.ball, params_.keeper_margin) ||
                      InArea(view.field, view.side, strategy.robots[keeper].area, view.ball));
  // The goal-mouth's negotiation: a field robot on the ball (within owner_near) in its own
  // area keeps the priority while the ball lies beside the goal area, not in it (the
  // goal-keeper's ground above, where 1-1-1's corner strips of the defender meet the
  // goal-keeper's area): handed to the goal-keeper there, the goal-keeper's sweep went
  // through the field robot still on the ball (docs/team.md, "Teammate collisions").
  const bool field_owner_keeps =
      keeper >= 0 && owner_ >= 0 && owner_ < n && owner_ != keeper &&
      dist_to_ball(owner_) < params_.owner_near && !view.field.InGoalArea(view.side, view.ball) &&
      InArea(view.field, view.side, strategy.robots[owner_].area, view.ball);
  if (keeper >= 0 && ball_in_goal_area && !field_owner_keeps) {
    // The goal area is the goal-keeper's alone: a second robot in it with the ball there is
    // a penalty kick.
    owner = keeper;
  } else {
    // The goal-keeper finishes its sweep while the ball is still in the own penalty area
    // and it is the nearest (handing over next to it would bring a teammate into its way).
    const bool keeper_keeps = owner_ == keeper && keeper >= 0 &&
                              view.field.InPenaltyArea(view.side, view.ball) &&
                              nearest(candidates, -1) >= 0 &&
                              dist_to_ball(keeper) <= dist_to_ball(nearest(candidates, -1));
    if (keeper_keeps ||
        std::find(candidates.begin(), candidates.end(), owner_) != candidates.end()) {
      owner = owner_;
    } else {
      owner = nearest(candidates, -1);
    }
  }
  // The stall: the owner is on the ball but does not move it on (blocked, or jammed with an
  // opponent). After relief_time it keeps the priority (leaving the ball would hand it to the
  // opponent), but the nearest other robot that is not the goal-keeper comes to support it
  // (below): the others do not stand still.
  const bool on_ball = dist_to_ball(owner) < params_.owner_near;
  if (owner != owner_) still_since_ = -1.0;  // a new owner: its own time on the ball
  if (still_since_ >= 0.0 &&
      (view.ball - still_ball_).Norm() > params_.blocked_ball_distance) {
    still_since_ = -1.0;  // the ball moved on: progress
  }
  bool blocked = false;
  if (on_ball && !ball_in_goal_area) {
    if (still_since_ < 0.0) still_since_ = view.time, still_ball_ = view.ball;
    blocked = view.time - still_since_ >= params_.relief_time;
  } else {
    still_since_ = -1.0;
  }
  owner_ = owner;
  out[owner] = ChaseFor(strategy, owner);

  // The others, in order: goal-keeper guards, one defender blocks, the rest go to a free
  // place in their own area. None of them goes for the ball, stands in the owner's path or
  // (but the goal-keeper) in the own goal area.
  const Vec2 owner_at = view.own[owner].position;
  auto path_distance = [&](Vec2 p) {
    return DistanceToOwnerPath(view.field, view.side, owner_at, view.ball, p);
  };
  std::vector<Vec2> taken;  // places already given (and the robots that stay where they are)
  taken.push_back(owner_at);
  if (keeper >= 0 && keeper != owner) {
    // On the goal line at the ball's y, but along the line away from an owner playing the
    // ball near the goal (never in its way).
    Vec2 guard = GuardPoint(view.field, view.side, view.ball, params_, robot);
    if ((guard - owner_at).Norm() < params_.path_clearance) {
      const agent::OwnFrame own{view.side};
      const Vec2 g = own.Point(guard);
      const double half_mouth = std::max(0.0, 0.5 * view.field.goal_width - 0.5 * robot);
      Vec2 best = guard;
      double best_cost = std::numeric_limits<double>::infinity();
      for (double y = -half_mouth; y <= half_mouth + 1e-9; y += 0.01) {
        const Vec2 c = own.Point({g.x, y});
        const double short_by = std::max(0.0, params_.path_clearance - (c - owner_at).Norm());
        const double cost = 10.0 * short_by + std::abs(y - g.y);
        if (cost < best_cost) best_cost = cost, best = c;
      }
      guard = best;
    }
    out[keeper] = {Task::kGuard, guard};
    taken.push_back(out[keeper].target);
  }
  bool blocking = false;  // a defender has its block task
  const Vec2 goal = view.field.GoalCentre(view.side);
  int supporter = -1;
  if (blocked) {
    std::vector<int> others;
    for (int i = 0; i < n; ++i) {
      if (i != keeper && i != owner) others.push_back(i);
    }
    supporter = nearest(others, owner);
  }
  const bool ball_own_half = ToFractions(view.field, view.side, view.ball).x < 0.0;
  // FieldGeometry::kPenaltyAreaFoulRobots of a team in its own penalty area are a free kick
  // (the sim referee's rule): a place there is for robot i only while it would not make them.
  auto penalty_area_full = [&](int i) {
    int in = 0;
    for (int k = 0; k < n; ++k)
      in += k != i && view.field.InPenaltyArea(view.side, view.own[k].position);
    return in + 1 >= FieldGeometry::kPenaltyAreaFoulRobots;
  };
  for (int i = 0; i < n; ++i) {
    if (i == owner || i == keeper) continue;
    const bool crowded = penalty_area_full(i);
    const Vec2 home = HomeSpot(view.field, view.side, strategy.robots[i].area);
    if (i == supporter) {
      // Support the blocked owner: support_distance from the ball, on the side of the own
      // goal as far as the owner's path allows, ready for the ball that comes loose.
      const Vec2 back = (goal - view.ball).Norm() > 0.0 ? (goal - view.ball) * (1.0 / (goal - view.ball).Norm())
                                                       : Vec2{1.0, 0.0};
      Vec2 best = view.ball + back * params_.support_distance;
      double best_cost = std::numeric_limits<double>::infinity();
      for (int a = 0; a < 24; ++a) {
        const double angle = (a % 2 == 0 ? 1 : -1) * ((a + 1) / 2) * (std::numbers::pi / 12.0);
        const Vec2 p = OutOfGoalArea(
            view.field, view.side,
            ClipToField(view.field, view.ball + Rotate(back, angle) * params_.support_distance,
                        params_.wall_inset),
            params_.goal_area_clearance);
        const double short_by = std::max(0.0, params_.path_clearance - path_distance(p)) +
                                std::max(0.0, params_.ball_clearance - (p - view.ball).Norm());
        const double cost = 10.0 * short_by + std::abs(angle) +
                            (crowded && view.field.InPenaltyArea(view.side, p) ? 100.0 : 0.0);
        if (cost < best_cost) best_cost = cost, best = p;
      }
      out[i] = {Task::kFree, best};
      taken.push_back(best);
      has_free_[i] = false;
      continue;
    }
    if (!blocking && strategy.robots[i].role == Role::kDefender) {
      // Between the ball and the own goal: in the own half the block point; with the ball
      // in the opponent's half, on the goal -> ball line as far out as its home spot.
      std::optional<Vec2> block;
      if (ball_own_half) {
        block = ZoneBlockPoint(view.field, view.side, view.ball, params_);
      } else {
        const Vec2 d = view.ball - goal;
        const double reach = std::min((home - goal).Norm(), d.Norm() - params_.ball_clearance);
        if (reach >= params_.block_min_distance && d.Norm() > 0.0) {
          block = ClipToField(view.field, goal + d * (reach / d.Norm()), params_.wall_inset);
        }
      }
      if (block) {
        // Out of the owner's path: back along the line towards the goal, then sideways.
        Vec2 b = *block;
        const Vec2 to_goal = goal - b;
        const double back = to_goal.Norm();
        for (double s = 0.0; s <= back && path_distance(b) < params_.path_clearance; s += 0.02) {
          b = *block + to_goal * (s / std::max(back, 1e-9));
        }
        b = OutOfGoalArea(view.field, view.side, b, params_.goal_area_clearance);
        if (path_distance(b) >= params_.path_clearance &&
            (b - view.ball).Norm() >= params_.ball_clearance &&
            !(crowded && view.field.InPenaltyArea(view.side, b))) {
          out[i] = {Task::kBlock, b};
          taken.push_back(b);
          blocking = true;
          has_free_[i] = false;
          continue;
        }
      }
    }
    // A free place in the robot's own area: on a grid, away from every other robot and the
    // places already given, clear of the ball and of the owner's path, not too far from the
    // robot's home spot.
    const Area& area = strategy.robots[i].area;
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
      const double in_path = std::max(0.0, params_.path_clearance - path_distance(p));
      return room - 0.5 * (p - home).Norm() - 4.0 * in_path;
    };
    Vec2 best = home;
    double best_score = score(home);
    for (int a = 0; a <= 9; ++a) {
      for (int b = 0; b <= 8; ++b) {
        const Vec2 uv{-0.45 + 0.1 * a, -0.4 + 0.1 * b};
        const Vec2 p = ClipToField(view.field, FromFractions(view.field, view.side, uv),
                                   params_.wall_inset);
        if (!InArea(view.field, view.side, area, p)) continue;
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
