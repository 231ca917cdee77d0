#include "soty/rules/placement.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "soty/core/error.hpp"

namespace soty::rules {

std::array<Vec2, 4> FreeBallSpots(const FieldGeometry& f) {
  const double qx = 0.25 * f.length, qy = 0.25 * f.width;
  return {Vec2{-qx, -qy}, Vec2{qx, -qy}, Vec2{qx, qy}, Vec2{-qx, qy}};
}

Vec2 NearestFreeBallSpot(const FieldGeometry& f, Vec2 p) {
  const std::array<Vec2, 4> spots = FreeBallSpots(f);
  Vec2 spot = spots[0];
  for (const Vec2& s : spots)
    if ((s - p).SquaredNorm() < (spot - p).SquaredNorm()) spot = s;
  return spot;
}

RestartKind RestartOf(EventKind kind) {
  switch (kind) {
    case EventKind::kKickoff: return RestartKind::kKickoff;
    case EventKind::kFreeBall: return RestartKind::kFreeBall;
    case EventKind::kPenaltyKick: return RestartKind::kPenaltyKick;
    case EventKind::kFreeKick: return RestartKind::kFreeKick;
    case EventKind::kGoalKick: return RestartKind::kGoalKick;
    case EventKind::kGoal:
    case EventKind::kEnd: break;
  }
  throw UsageError("placement: event kind " + std::to_string(static_cast<int>(kind)) +
                   " is no restart");
}

EventKind EventOf(RestartKind kind) {
  switch (kind) {
    case RestartKind::kKickoff: return EventKind::kKickoff;
    case RestartKind::kFreeBall: return EventKind::kFreeBall;
    case RestartKind::kPenaltyKick: return EventKind::kPenaltyKick;
    case RestartKind::kFreeKick: return EventKind::kFreeKick;
    case RestartKind::kGoalKick: return EventKind::kGoalKick;
  }
  return EventKind::kFreeBall;
}

namespace {

double Facing(Vec2 from, Vec2 to) { return (to - from).Angle(); }

// One-on-one: the original placements, formula for formula (their logs' golden hashes).
Pose LegacyKickoff(const FieldGeometry& f, std::array<Side, 2> sides, const RobotSlot& r,
                   int kicker, const PlacementGeometry& g) {
  const double sgn = Sign(sides[static_cast<std::size_t>(r.team)]);  // own half
  const double x = r.team == kicker ? sgn * g.kickoff_distance
                                    : sgn * (f.centre_circle_radius + 0.75 * g.robot_size);
  const double y = 0.15 * static_cast<double>((r.id + 1) / 2) * (r.id % 2 ? 1.0 : -1.0);
  const Vec2 p{x, y};
  return {p, Facing(p, {0.0, 0.0})};
}

Pose LegacyFreeBall(std::array<Side, 2> sides, const RobotSlot& r, Vec2 spot,
                    const PlacementGeometry& g) {
  const double sgn = Sign(sides[static_cast<std::size_t>(r.team)]);  // towards its own goal
  const double y = 0.12 * static_cast<double>((r.id + 1) / 2) * (r.id % 2 ? 1.0 : -1.0);
  const Vec2 p{spot.x + sgn * g.free_ball_distance, spot.y + y};
  return {p, Facing(p, spot)};
}

enum class Slot { kTaker, kSupporter, kKeeper };

Slot SlotOf(int id, int team_size) {
  if (id == 0) return Slot::kTaker;
  if (team_size >= 2 && id == team_size - 1) return Slot::kKeeper;
  return Slot::kSupporter;
}

// The k-th of a row of waiting spots across the field: y = +-spacing, +-2 spacing, ...
double RowY(int k, double spacing) {
  return spacing * static_cast<double>(k / 2 + 1) * (k % 2 ? -1.0 : 1.0);
}

}  // namespace

Placement PlaceRestart(const FieldGeometry& f, std::array<Side, 2> sides,
                       const std::vector<RobotSlot>& robots, const Restart& restart, Vec2 where,
                       const PlacementGeometry& g) {
  const int t = restart.team;
  if (restart.kind != RestartKind::kFreeBall && t != 0 && t != 1)
    throw UsageError("placement: the restart needs the team that takes it (0 or 1), not " +
                     std::to_string(t));
  std::array<int, 2> size{};
  for (const RobotSlot& r : robots) {
    if (r.team != 0 && r.team != 1)
      throw UsageError("placement: robot of team " + std::to_string(r.team));
    size[static_cast<std::size_t>(r.team)] = std::max(size[static_cast<std::size_t>(r.team)], r.id + 1);
  }
  Placement out;
  out.robots.reserve(robots.size());
  const bool one_on_one = size[0] <= 1 && size[1] <= 1;
  if (one_on_one && restart.kind == RestartKind::kKickoff) {
    out.ball = {0.0, 0.0};
    for (const RobotSlot& r : robots) out.robots.push_back(LegacyKickoff(f, sides, r, t, g));
    return out;
  }
  if (one_on_one && restart.kind == RestartKind::kFreeBall) {
    out.ball = NearestFreeBallSpot(f, where);
    for (const RobotSlot& r : robots) out.robots.push_back(LegacyFreeBall(sides, r, out.ball, g));
    return out;
  }

  const double hl = f.HalfLength();
  const double inset = 0.5 * std::numbers::sqrt2 * g.robot_size + 0.01;
  auto own = [&](int team) { return Sign(sides[static_cast<std::size_t>(team)]); };
  auto keeper_spot = [&](int team) {
    const double s = own(team);
    const Vec2 p{s * (hl - 0.5 * f.goal_area_depth), 0.0};
    return Pose{p, s > 0 ? std::numbers::pi : 0.0};
  };
  // The defending team of a penalty, free kick or goal kick: the goal the restart is about.
  const int goal_team = restart.kind == RestartKind::kGoalKick ? t : 1 - t;
  const double sg = t >= 0 ? own(goal_team) : 1.0;  // towards that goal
  const double spacing = 0.2;
  switch (restart.kind) {
    case RestartKind::kKickoff:
      out.ball = {0.0, 0.0};
      break;
    case RestartKind::kFreeBall:
      out.ball = NearestFreeBallSpot(f, where);
      break;
    case RestartKind::kPenaltyKick:
      out.ball = {sg * (hl - f.penalty_mark), 0.0};
      break;
    case RestartKind::kFreeKick:
      out.ball = {sg * (hl - f.penalty_area_depth - 0.1), 0.0};
      break;
    case RestartKind::kGoalKick:
      out.ball = {sg * (hl - f.goal_area_depth + 0.03), 0.0};  // 3 cm inside the goal area
      break;
  }
  const Vec2 b = out.ball;
  std::array<int, 2> waiting{};  // robots of each team placed in a waiting row so far
  for (const RobotSlot& r : robots) {
    const Slot slot = SlotOf(r.id, size[static_cast<std::size_t>(r.team)]);
    const double s = own(r.team);
    const bool taking = r.team == t;
    int& w = waiting[static_cast<std::size_t>(r.team)];
    Vec2 p;
    switch (restart.kind) {
      case RestartKind::kKickoff:
        if (slot == Slot::kKeeper) {
          out.robots.push_back(keeper_spot(r.team));
          continue;
        }
        if (slot == Slot::kTaker)
          p = {taking ? s * g.kickoff_distance
                      : s * (f.centre_circle_radius + 0.75 * g.robot_size), 0.0};
        else
          p = {s * (f.centre_circle_radius + 0.75 * g.robot_size), RowY(w++, spacing)};
        break;
      case RestartKind::kFreeBall:
        if (slot == Slot::kKeeper) {
          out.robots.push_back(keeper_spot(r.team));
          continue;
        }
        if (slot == Slot::kTaker)
          p = {b.x + s * g.free_ball_distance, b.y};
        else  // 0.1 m nearer the centre line than the ball, across the field from it: the
              // side whose half holds the ball 0.35 m across, the other 0.2 m (by half, not by
              // team index, so that the two sides' placements are mirror images; team 0 got
              // 0.2 m wherever the ball was, which left its three-a-side control unlevel:
              // docs/team.md "A level control")
          p = {b.x - std::copysign(0.1, b.x),
               b.y - std::copysign((b.x == 0.0 ? (r.team == 0 ? 0.2 : 0.35)
                                    : s * b.x > 0.0 ? 0.35
                                                    : 0.2) +
                                       0.3 * w++,
                                   b.y)};
        break;
      case RestartKind::kPenaltyKick:
        if (!taking && slot == Slot::kKeeper) {  // on its goal line
          p = {sg * (hl - 0.5 * g.robot_size - 0.01), 0.0};
          out.robots.push_back({p, sg > 0 ? std::numbers::pi : 0.0});
          continue;
        }
        if (taking && slot == Slot::kTaker) {
          p = {b.x - sg * g.kickoff_distance, 0.0};
          break;
        }
        if (taking && slot == Slot::kKeeper) {
          out.robots.push_back(keeper_spot(r.team));
          continue;
        }
        // Everybody else waits in the other half.
        p = {-sg * 0.15, (taking ? 1.0 : -1.0) * spacing * (1 + w++)};
        break;
      case RestartKind::kFreeKick:
        if (slot == Slot::kKeeper) {
          out.robots.push_back(keeper_spot(r.team));
          continue;
        }
        if (taking && slot == Slot::kTaker) {
          p = {b.x - sg * g.kickoff_distance, 0.0};
        } else if (taking) {
          p = {b.x - sg * 0.2, RowY(w++, 0.25)};
        } else {  // beside the ball, free_ball_distance and more away, outside the area
          p = {b.x, RowY(w++, g.free_ball_distance + 0.05)};
        }
        break;
      case RestartKind::kGoalKick:
        if (taking && (slot == Slot::kKeeper || size[static_cast<std::size_t>(r.team)] == 1)) {
          // Between ball and its goal, its back in the goal mouth (not clipped).
          p = {b.x + sg * g.kickoff_distance, 0.0};
          out.robots.push_back({p, Facing(p, b)});
          continue;
        }
        if (slot == Slot::kKeeper) {
          out.robots.push_back(keeper_spot(r.team));
          continue;
        }
        if (taking)
          p = {sg * (hl - f.penalty_area_depth - 0.05), RowY(w++, 0.25)};
        else
          p = {sg * 0.1, RowY(w++, spacing)};
        break;
    }
    p = ClipToField(f, p, inset);
    out.robots.push_back({p, Facing(p, b)});
  }
  return out;
}

}  // namespace soty::rules
