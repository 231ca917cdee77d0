// Plain and modified zone defense on scripted scenes, and the modified one's conflict
// resolution (never two robots going for the ball) over many random scenes.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "soty/agent/actions.hpp"
#include "soty/team/zone.hpp"

namespace soty::team {
namespace {

int Chasers(const std::vector<Assignment>& a) {
  int n = 0;
  for (const Assignment& x : a) n += TaskChasesBall(x.task);
  return n;
}

TeamView View(Side side, Vec2 ball_uv, std::vector<Vec2> own_uv, std::vector<Vec2> opp_uv = {},
              FieldGeometry field = FieldGeometry::Mirosot96()) {
  TeamView v;
  v.field = field;
  v.side = side;
  v.ball = FromFractions(field, side, ball_uv);
  for (Vec2 p : own_uv) v.own.push_back({FromFractions(field, side, p), 0.0});
  for (Vec2 p : opp_uv) v.opponents.push_back({FromFractions(field, side, p), 0.0});
  return v;
}

const Strategy& S(const char* name) { return *BuiltinStrategies().Find(name); }

TEST(Zone, PlainActsOnlyInTheAreaAndHoldsHomeElsewhere) {
  for (Side side : {Side::kNegX, Side::kPosX}) {
    const TeamView v = View(side, {0.3, 0.1}, {{0.1, 0}, {-0.25, 0}, {-0.46, 0}});
    const auto a = AssignPlain(S("1-1-1"), v);
    EXPECT_EQ(a[0].task, Task::kPlay);
    EXPECT_EQ(a[2].task, Task::kHold);
    EXPECT_EQ(a[1].task, Task::kHold);
    const Vec2 home = HomeSpot(v.field, side, S("1-1-1").robots[1].area);
    EXPECT_NEAR((a[1].target - home).Norm(), 0.0, 1e-12);
  }
}

TEST(Zone, PlainSendsTwoRobotsAtABallOnABoundaryAndModifiedOne) {
  // u = 0 lies in the defender's and in the striker's area of 1-1-1: the paper's collision.
  const TeamView v = View(Side::kNegX, {0.0, 0.0}, {{0.12, -0.12}, {-0.1, 0.1}, {-0.46, 0}});
  const auto plain = AssignPlain(S("1-1-1"), v);
  EXPECT_EQ(plain[1].task, Task::kPlay);
  EXPECT_EQ(plain[0].task, Task::kPlay);
  EXPECT_EQ(Chasers(plain), 2);
  ModifiedZone zone;
  const auto mod = zone.Assign(S("1-1-1"), v);
  EXPECT_EQ(Chasers(mod), 1);
  EXPECT_EQ(zone.owner(), 1);  // the defender is nearer
  EXPECT_EQ(mod[2].task, Task::kGuard);
  EXPECT_EQ(mod[0].task, Task::kFree);
}

TEST(Zone, TheGoalKeeperSweepsABallInItsArea) {
  const TeamView v = View(Side::kPosX, {-0.42, 0.1}, {{0.1, 0}, {-0.25, 0}, {-0.46, 0}});
  ModifiedZone zone;
  const auto a = zone.Assign(S("1-1-1"), v);
  EXPECT_EQ(a[2].task, Task::kSweep);
  EXPECT_EQ(Chasers(a), 1);
  EXPECT_EQ(AssignPlain(S("1-1-1"), v)[2].task, Task::kSweep);
}

TEST(Zone, ABallInNobodysAreaStallsPlainButNotModified) {
  // 0-2-1 leaves the opponent's last 30% to nobody.
  const TeamView v = View(Side::kNegX, {0.4, 0.0}, {{-0.22, 0.2}, {0.1, -0.2}, {-0.46, 0}});
  EXPECT_EQ(Chasers(AssignPlain(S("0-2-1"), v)), 0);
  ModifiedZone zone;
  const auto a = zone.Assign(S("0-2-1"), v);
  EXPECT_EQ(Chasers(a), 1);
  EXPECT_EQ(a[1].task, Task::kPlay);  // the nearer defender
  EXPECT_EQ(a[2].task, Task::kGuard);
}

TEST(Zone, ADefenderBlocksABallInTheOwnHalfItDoesNotOwn) {
  // 0-2-1: ball on the left defender's side of the own half.
  const TeamView v = View(Side::kNegX, {-0.15, 0.25}, {{-0.2, 0.2}, {-0.2, -0.2}, {-0.46, 0}});
  ModifiedZone zone;
  const auto a = zone.Assign(S("0-2-1"), v);
  EXPECT_EQ(a[0].task, Task::kPlay);
  EXPECT_EQ(a[1].task, Task::kBlock);
  const ZoneParams p;
  EXPECT_GE((a[1].target - v.ball).Norm(), p.ball_clearance - 1e-9);
  EXPECT_FALSE(v.field.InGoalArea(v.side, a[1].target));
  // On the goal -> ball line.
  const Vec2 g = v.field.GoalCentre(Side::kNegX);
  EXPECT_NEAR(Cross(a[1].target - g, v.ball - g), 0.0, 1e-9);
}

TEST(Zone, TheOwnerKeepsThePriorityWhileItsAreaHoldsTheBall) {
  ModifiedZone zone;
  TeamView v = View(Side::kNegX, {0.0, 0.0}, {{0.12, -0.12}, {-0.1, 0.1}, {-0.46, 0}});
  v.ball_velocity = {0.3, 0.0};
  zone.Assign(S("1-1-1"), v);
  ASSERT_EQ(zone.owner(), 1);
  // The striker comes nearer, the ball stays in both areas: no switch.
  v.own[0].position = v.ball + Vec2{0.05, 0.0};
  v.time += 0.1;
  zone.Assign(S("1-1-1"), v);
  EXPECT_EQ(zone.owner(), 1);
  // The ball leaves the defender's area: the striker takes over.
  v.ball = FromFractions(v.field, v.side, {0.2, 0.0});
  v.time += 0.1;
  zone.Assign(S("1-1-1"), v);
  EXPECT_EQ(zone.owner(), 0);
}

TEST(Zone, ABlockedOwnerKeepsThePriorityAndATeammateComesToSupportIt) {
  ZoneParams p;
  ModifiedZone zone(p);
  // Striker on a still ball deep in the opponent's half, an opponent against it: the paper's
  // stall. Nobody else may go for the ball; the defender comes to support after relief_time.
  TeamView v = View(Side::kNegX, {0.4, 0.1}, {{0.36, 0.1}, {-0.1, 0}, {-0.46, 0}}, {{0.44, 0.1}});
  bool supported = false;
  for (int f = 0; f < 200; ++f) {
    v.time = f / 60.0;
    // The ball shakes on the spot (pushed from both sides) but goes nowhere.
    v.ball = FromFractions(v.field, v.side, {0.4 + 0.01 * (f % 2), 0.1});
    const auto a = zone.Assign(S("1-1-1"), v);
    ASSERT_EQ(Chasers(a), 1);
    ASSERT_EQ(zone.owner(), 0);
    EXPECT_EQ(a[2].task, Task::kGuard);
    const bool near = a[1].task == Task::kFree &&
                      std::abs((a[1].target - v.ball).Norm() - p.support_distance) < 0.02;
    if (v.time < p.relief_time - 1e-9) {
      EXPECT_FALSE(near) << v.time;
    }
    if (v.time > p.relief_time + 1e-9) {
      EXPECT_TRUE(near) << v.time;
      EXPECT_GE(DistanceToOwnerPath(v.field, v.side, v.own[0].position, v.ball, a[1].target),
                p.path_clearance - 1e-9);
      supported = true;
    }
  }
  EXPECT_TRUE(supported);
  // The ball moves on: no more support.
  v.ball = FromFractions(v.field, v.side, {0.3, -0.2});
  v.own[0].position = v.ball + Vec2{-0.05, 0.0};
  v.time += 1.0 / 60;
  const auto a = zone.Assign(S("1-1-1"), v);
  EXPECT_NE(a[1].task, Task::kFree);  // the defender is back at its block
}

TEST(Zone, NoThirdRobotIsSentIntoACrowdedOwnPenaltyArea) {
  ZoneParams p;
  ModifiedZone zone(p);
  // The defender is blocked on a still ball at the edge of its own penalty area, standing in
  // it with the goal-keeper: the striker comes to support, but not into the penalty area
  // (three robots there are a free kick against the team, the sim referee's rule).
  TeamView v = View(Side::kNegX, {-0.24, 0.25}, {{0.2, 0.0}, {-0.285, 0.25}, {-0.46, 0.0}},
                    {{-0.20, 0.25}});
  ASSERT_TRUE(v.field.InPenaltyArea(v.side, v.own[1].position));
  ASSERT_TRUE(v.field.InPenaltyArea(v.side, v.own[2].position));
  bool supported = false;
  for (int f = 0; f < 200; ++f) {
    v.time = f / 60.0;
    v.ball = FromFractions(v.field, v.side, {-0.24 + 0.01 * (f % 2), 0.25});
    const auto a = zone.Assign(S("1-1-1"), v);
    ASSERT_EQ(Chasers(a), 1);
    ASSERT_EQ(zone.owner(), 1);
    EXPECT_FALSE(v.field.InPenaltyArea(v.side, a[0].target)) << "frame " << f;
    supported = supported || (a[0].task == Task::kFree &&
                              (a[0].target - v.ball).Norm() < p.support_distance + 0.1);
  }
  EXPECT_TRUE(supported);
}

TEST(Zone, TheGoalKeeperFinishesItsSweepInThePenaltyArea) {
  ModifiedZone zone;
  TeamView v = View(Side::kNegX, {-0.42, 0.1}, {{0.1, 0}, {-0.25, 0.0}, {-0.46, 0.08}});
  zone.Assign(S("1-1-1"), v);
  ASSERT_EQ(zone.owner(), 2);
  // The sweep carries the ball out of the keeper's area, still in the penalty area, the
  // keeper nearer than the defender: it keeps the ball.
  v.ball = FromFractions(v.field, v.side, {-0.33, 0.1});
  v.own[2].position = FromFractions(v.field, v.side, {-0.37, 0.1});
  v.time += 1.0 / 60;
  zone.Assign(S("1-1-1"), v);
  EXPECT_EQ(zone.owner(), 2);
  // Out of the penalty area: the defender's.
  v.ball = FromFractions(v.field, v.side, {-0.2, 0.1});
  v.time += 1.0 / 60;
  zone.Assign(S("1-1-1"), v);
  EXPECT_EQ(zone.owner(), 1);
}

TEST(Zone, TheGuardStepsAsideForAnOwnerOnTheGoalLine) {
  // 1-1-1: the defender plays a ball in its corner strip by the goal line; the goal-keeper's
  // guard point (the post nearest the ball) would be in its way.
  const ZoneParams p;
  const TeamView v = View(Side::kNegX, {-0.47, -0.4}, {{0.1, 0}, {-0.46, -0.2}, {-0.46, 0}});
  ModifiedZone zone(p);
  const auto a = zone.Assign(S("1-1-1"), v);
  ASSERT_EQ(zone.owner(), 1);
  ASSERT_EQ(a[2].task, Task::kGuard);
  EXPECT_GE((a[2].target - v.own[1].position).Norm(), p.path_clearance - 1e-9);
  // Still on the guard line, in the goal mouth.
  const Vec2 g = GuardPoint(v.field, v.side, v.ball, p, 0.075);
  EXPECT_NEAR(a[2].target.x, g.x, 1e-9);
  EXPECT_LE(std::abs(a[2].target.y), 0.5 * v.field.goal_width);
}

TEST(Zone, WaysOutOfAndAroundTheOwnGoalArea) {
  const FieldGeometry f = FieldGeometry::Mirosot96();
  for (Side side : {Side::kNegX, Side::kPosX}) {
    const agent::OwnFrame own{side};
    const double front = -f.HalfLength() + f.goal_area_depth;
    // Inside, near the front edge: out through the front.
    const Vec2 in = own.Point({front - 0.02, 0.05});
    ASSERT_TRUE(f.InGoalArea(side, in));
    const Vec2 out = OutOfGoalArea(f, side, in, 0.03);
    EXPECT_NEAR(own.Point(out).x, front + 0.03, 1e-9);
    EXPECT_FALSE(NearGoalArea(f, side, out, 0.03 - 1e-9));
    // Beside the area (at the goal line) heading for the front: the way leads round its corner.
    const Vec2 from = own.Point({-f.HalfLength() + 0.03, -0.5 * f.goal_area_width - 0.06});
    const Vec2 to = own.Point({front + 0.1, 0.1});
    const Vec2 w = AroundGoalArea(f, side, from, to, 0.03);
    EXPECT_NEAR(own.Point(w).x, front + 0.03, 1e-9);
    EXPECT_NEAR(own.Point(w).y, -0.5 * f.goal_area_width - 0.03, 1e-9);
    // A clear way stays as it is.
    const Vec2 clear = own.Point({front + 0.2, 0.3});
    EXPECT_NEAR((AroundGoalArea(f, side, to, clear, 0.03) - clear).Norm(), 0.0, 1e-12);
  }
}

TEST(Zone, NonOwnersKeepOutOfTheOwnersPathAndTheGoalArea) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-0.49, 0.49);
  int blocks = 0, frees = 0;
  for (const FieldGeometry& f : {FieldGeometry::Mirosot96(), FieldGeometry::Vss3v3()}) {
    for (const Strategy& s : BuiltinStrategies().strategies) {
      for (Side side : {Side::kNegX, Side::kPosX}) {
        for (int k = 0; k < 200; ++k) {
          ModifiedZone zone;  // no history: the targets of one scene
          const TeamView v =
              View(side, {u(rng), u(rng)}, {{u(rng), u(rng)}, {u(rng), u(rng)}, {u(rng), u(rng)}},
                   {{u(rng), u(rng)}, {u(rng), u(rng)}, {u(rng), u(rng)}}, f);
          if (!BallPlayable(f, v.ball)) continue;
          const auto a = zone.Assign(s, v);
          const int owner = zone.owner();
          for (int i = 0; i < 3; ++i) {
            if (i == owner) continue;
            const Vec2 t = a[i].target;
            if (a[i].task == Task::kBlock) {
              ++blocks;
              EXPECT_GE(DistanceToOwnerPath(f, side, v.own[owner].position, v.ball, t),
                        zone.params().path_clearance - 1e-9);
            }
            if (a[i].task == Task::kFree) {
              ++frees;
              EXPECT_TRUE(InArea(f, side, s.robots[i].area, t)) << s.name << " robot " << i;
            }
            if (i != s.GoalKeeper()) {
              EXPECT_FALSE(f.InGoalArea(side, t)) << s.name;
            }
          }
        }
      }
    }
  }
  EXPECT_GT(blocks, 100);
  EXPECT_GT(frees, 1000);
}

TEST(Zone, ABallInTheOwnGoalAreaIsTheGoalKeepersAlone) {
  // 1-1-1: the defender's corner strip reaches the goal area's side; the defender is nearer.
  const TeamView v = View(Side::kNegX, {-0.46, 0.27}, {{0.1, 0}, {-0.44, 0.3}, {-0.46, -0.1}});
  ASSERT_TRUE(v.field.InGoalArea(v.side, v.ball));
  ModifiedZone zone;
  const auto a = zone.Assign(S("1-1-1"), v);
  EXPECT_EQ(a[2].task, Task::kSweep);
  EXPECT_EQ(Chasers(a), 1);
  for (const Assignment& x : a) {
    if (x.task == Task::kFree) {
      EXPECT_FALSE(v.field.InPenaltyArea(v.side, x.target));
    }
  }
}

TEST(Zone, AFieldRobotOnTheBallBesideTheGoalAreaKeepsItTillTheBallIsIn) {
  // 1-1-1: the defender plays a ball in its corner strip by the own goal line; the ball rolls
  // to the goal area's side (the goal-keeper's ground, outside the goal area): the defender,
  // still on it, keeps the priority (handed over, the goal-keeper's sweep ran through it);
  // in the goal area the ball is the goal-keeper's.
  for (Side side : {Side::kNegX, Side::kPosX}) {
    for (double sign : {1.0, -1.0}) {
      TeamView v = View(side, {-0.45, sign * 0.40}, {{0.1, 0}, {-0.40, sign * 0.42}, {-0.46, 0}});
      ModifiedZone zone;
      zone.Assign(S("1-1-1"), v);
      ASSERT_EQ(zone.owner(), 1);
      v.ball = FromFractions(v.field, side, {-0.45, sign * 0.29});
      v.own[1].position = FromFractions(v.field, side, {-0.40, sign * 0.33});
      ASSERT_FALSE(v.field.InGoalArea(side, v.ball));
      ASSERT_TRUE(NearGoalArea(v.field, side, v.ball, ZoneParams{}.keeper_margin));
      v.time += 1.0 / 60;
      auto a = zone.Assign(S("1-1-1"), v);
      EXPECT_EQ(zone.owner(), 1);
      EXPECT_EQ(a[1].task, Task::kPlay);
      EXPECT_EQ(a[2].task, Task::kGuard);
      EXPECT_EQ(Chasers(a), 1);
      // A robot not on the ball does not keep it: the goal-keeper's.
      ModifiedZone fresh;
      TeamView far = v;
      far.own[1].position = FromFractions(v.field, side, {-0.2, 0.0});
      fresh.Assign(S("1-1-1"), far);
      EXPECT_EQ(fresh.owner(), 2);
      // Into the goal area: the goal-keeper's alone.
      v.ball = FromFractions(v.field, side, {-0.45, sign * 0.25});
      ASSERT_TRUE(v.field.InGoalArea(side, v.ball));
      v.time += 1.0 / 60;
      a = zone.Assign(S("1-1-1"), v);
      EXPECT_EQ(zone.owner(), 2);
      EXPECT_EQ(a[2].task, Task::kSweep);
    }
  }
}

TEST(Zone, TheTeammateInAWayIsTheNearestAheadWithinTheLookAhead) {
  // Robot 0 at the origin heading for (1, 0): robot 1 ahead and 0.05 m off the way, robot 2
  // ahead but 0.3 m off, robot 3 behind on the line.
  std::vector<Pose> own = {
      {{0.0, 0.0}, 0.0}, {{0.15, 0.05}, 0.0}, {{0.1, 0.3}, 0.0}, {{-0.08, 0.0}, 0.0}};
  EXPECT_EQ(TeammateInWay(own, 0, {1.0, 0.0}, 0.12, 0.2), 1);
  EXPECT_EQ(TeammateInWay(own, 0, {-1.0, 0.0}, 0.12, 0.2), 3);  // now robot 3 is ahead
  EXPECT_EQ(TeammateInWay(own, 0, {0.0, 1.0}, 0.12, 0.2), -1);  // 1 is 0.15 m off, 2 0.14 m
  own[1].position = {0.45, 0.05};  // beyond the look-ahead (but within the way's end)
  EXPECT_EQ(TeammateInWay(own, 0, {1.0, 0.0}, 0.12, 0.2), -1);
  EXPECT_EQ(TeammateInWay(own, 0, {1.0, 0.0}, 0.12, 0.5), 1);
  own[2].position = {0.1, -0.02};  // nearer, also in the way
  EXPECT_EQ(TeammateInWay(own, 0, {1.0, 0.0}, 0.12, 0.5), 2);
  EXPECT_EQ(TeammateInWay(own, 0, own[0].position, 0.12, 0.5), -1);  // no way at all
}

TEST(Zone, ModifiedNeverAssignsTwoChasers) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.49, 0.49);
  int scenes = 0;
  for (const FieldGeometry& f : {FieldGeometry::Mirosot96(), FieldGeometry::Vss3v3()}) {
    for (const Strategy& s : BuiltinStrategies().strategies) {
      for (Side side : {Side::kNegX, Side::kPosX}) {
        ModifiedZone zone;
        for (int k = 0; k < 300; ++k) {
          TeamView v = View(side, {u(rng), u(rng)}, {{u(rng), u(rng)}, {u(rng), u(rng)}, {u(rng), u(rng)}},
                            {{u(rng), u(rng)}, {u(rng), u(rng)}, {u(rng), u(rng)}}, f);
          v.time = k / 60.0;
          if (!BallPlayable(f, v.ball)) continue;
          const auto a = zone.Assign(s, v);
          ASSERT_EQ(Chasers(a), 1) << s.name << " scene " << k;
          for (const Assignment& x : a) {
            if (x.task == Task::kBlock || x.task == Task::kFree) {
              EXPECT_GE((x.target - v.ball).Norm(), zone.params().ball_clearance - 1e-9);
            }
          }
          ++scenes;
        }
      }
    }
  }
  EXPECT_GT(scenes, 3000);
}

}  // namespace
}  // namespace soty::team
