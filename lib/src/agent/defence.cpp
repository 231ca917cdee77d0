#include "soty/agent/defence.hpp"

#include <algorithm>
#include <cmath>

#include "soty/agent/actions.hpp"

namespace soty::agent {

namespace {

Vec2 UnitOr(Vec2 v, Vec2 fallback) {
  const double n = v.Norm();
  return n > 1e-9 ? Vec2{v.x / n, v.y / n} : fallback;
}

// The depth of the guard spot from the own goal centre: guard_depth, nearer when the ball is
// nearer (at most half the way to the ball), metres.
double GuardDepth(double to_ball, const DefenceParams& p) {
  return std::min(p.guard_depth, 0.5 * to_ball);
}

}  // namespace

std::string_view DefenceMoveName(DefenceMove move) {
  switch (move) {
    case DefenceMove::kGuard:
      return "guard";
    case DefenceMove::kKeeperOut:
      return "keeper_out";
    case DefenceMove::kClearWing:
      return "clear_wing";
  }
  return "unknown";
}

std::optional<DefenceMove> DefenceMoveFromName(std::string_view name) {
  for (DefenceMove m : {DefenceMove::kGuard, DefenceMove::kKeeperOut, DefenceMove::kClearWing})
    if (DefenceMoveName(m) == name) return m;
  return std::nullopt;
}

Vec2 DefenceTarget(DefenceMove move, const AgentConfig& config, const Observation& observation,
                   const DefenceParams& p) {
  const OwnFrame own{config.side};
  const Vec2 ball = own.Point(observation.ball);
  const Vec2 self = own.Point(observation.self.position);
  const Vec2 goal{-config.field.HalfLength(), 0.0};
  const double half = 0.5 * config.robot_size;
  Vec2 target;
  switch (move) {
    case DefenceMove::kGuard:
    case DefenceMove::kKeeperOut: {
      const Vec2 u = UnitOr(ball - goal, {1.0, 0.0});
      const double to_ball = Distance(ball, goal);
      double depth = GuardDepth(to_ball, p);
      if (move == DefenceMove::kKeeperOut) depth = std::max(depth, to_ball - p.keeper_gap);
      target = goal + depth * u;
      target.x = std::max(target.x, goal.x + half + 0.01);  // in front of the goal line
      break;
    }
    case DefenceMove::kClearWing: {
      const double wing = ball.y >= 0.0 ? 1.0 : -1.0;
      const Vec2 d = UnitOr(Vec2{p.clear_forward, wing}, {0.0, wing});
      const Vec2 from_ball = self - ball;
      const double behind = -Dot(from_ball, d);  // > 0: the robot is behind the ball
      const double aim = std::acos(std::clamp(Dot(UnitOr(ball - self, d), d), -1.0,
                                              1.0));  // robot -> ball against the clear
      if (behind > 0.0 && aim < p.clear_cone && from_ball.Norm() < p.clear_behind + 0.10) {
        target = ball + p.clear_through * d;  // lined up: run through the ball
      } else if (behind > 0.02) {
        target = ball - p.clear_behind * d;  // behind it: line up
      } else {
        // On the ball's far side: round it on the robot's side, clear of the ball.
        const Vec2 perp{-d.y, d.x};
        const double side = Cross(d, from_ball) >= 0.0 ? 1.0 : -1.0;
        target = ball - 0.5 * p.clear_behind * d + side * (p.clear_behind + 0.02) * perp;
      }
      break;
    }
  }
  return ClipToField(config.field, own.Point(target), half);
}

link::RobotCommand DefenceCommand(DefenceMove move, const AgentConfig& config,
                                  const Observation& observation, const DefenceParams& p) {
  const bool avoid = move != DefenceMove::kClearWing && config.actions.avoid_obstacles;
  return MoveTo(config, observation.self, DefenceTarget(move, config, observation, p), p.level,
                avoid);
}

}  // namespace soty::agent
