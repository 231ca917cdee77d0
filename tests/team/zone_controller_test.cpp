// The zone controllers on scripted frames: which robot runs its ASM, the goal-keeper's sweep,
// positioning moves, the operator's strategy switch and set plays after a restart.
#include <gtest/gtest.h>

#include "soty/agent/actions.hpp"
#include "soty/core/error.hpp"
#include "soty/rules/placement.hpp"
#include "soty/team/zone_controller.hpp"

namespace soty::team {
namespace {

std::vector<agent::Agent> Agents(Side side, int n = 3) {
  std::vector<agent::Agent> a;
  agent::AgentConfig cfg;
  cfg.side = side;
  for (int i = 0; i < n; ++i) a.emplace_back(cfg);
  return a;
}

ZoneController Make(const char* strategy, Zone zone, bool set_plays = false,
                    Side side = Side::kNegX) {
  ZoneControllerConfig c;
  c.strategy = *BuiltinStrategies().Find(strategy);
  c.zone = zone;
  if (set_plays) c.set_plays = BuiltinSetPlays();
  return ZoneController(c, Agents(side));
}

TeamObservation Obs(double t, Vec2 ball_uv, std::vector<Vec2> own_uv, Side side = Side::kNegX) {
  TeamObservation o;
  o.time = t;
  o.field = FieldGeometry::Mirosot96();
  o.side = side;
  o.team = side == Side::kNegX ? 0 : 1;
  o.ball = FromFractions(o.field, side, ball_uv);
  for (Vec2 p : own_uv) o.own.push_back({FromFractions(o.field, side, p), 0.0});
  o.opponents.push_back({FromFractions(o.field, side, {0.3, -0.3}), 0.0});
  return o;
}

bool GoesForBall(agent::ActionId a) {
  return a == agent::ActionId::kShoot || a == agent::ActionId::kInterceptBall ||
         a == agent::ActionId::kPositionToShoot || a == agent::ActionId::kSweepBall;
}

TEST(ZoneController, PlainLetsTwoRobotsGoForABoundaryBallModifiedOne) {
  for (Zone zone : {Zone::kPlain, Zone::kModified}) {
    ZoneController c = Make("1-1-1", zone);
    int chasers = 0;
    for (int f = 0; f < 3; ++f) {
      const auto d = c.Step(Obs(f / 60.0, {0.0, 0.0}, {{0.12, -0.12}, {-0.1, 0.1}, {-0.46, 0}}));
      ASSERT_EQ(d.size(), 3u);
      chasers = 0;
      for (const auto& x : d) chasers += GoesForBall(x.action);
    }
    EXPECT_EQ(chasers, zone == Zone::kPlain ? 2 : 1) << ZoneName(zone);
  }
}

TEST(ZoneController, PlainHoldsHomeSpotsModifiedGuardsTheGoal) {
  const TeamObservation o = Obs(0.0, {0.3, 0.2}, {{0.12, -0.12}, {-0.1, 0.1}, {-0.2, 0.1}});
  ZoneController plain = Make("1-1-1", Zone::kPlain);
  const auto p = plain.Step(o);
  const Vec2 keeper_home = HomeSpot(o.field, o.side, plain.strategy().robots[2].area);
  EXPECT_NEAR((p[2].command.destination - keeper_home).Norm(), 0.0, 1e-9);
  EXPECT_EQ(plain.assignments()[2].task, Task::kHold);
  ZoneController mod = Make("1-1-1", Zone::kModified);
  const auto m = mod.Step(o);
  EXPECT_EQ(mod.assignments()[2].task, Task::kGuard);
  EXPECT_EQ(m[2].action, agent::ActionId::kBlock);
  EXPECT_GT(m[2].command.velocity_level, 0);
}

TEST(ZoneController, TheOperatorSwitchesTheStrategy) {
  ZoneController c = Make("1-1-1", Zone::kModified);
  const TeamObservation o = Obs(0.0, {-0.42, 0.0}, {{0.12, -0.12}, {-0.1, 0.1}, {-0.46, 0}});
  c.Step(o);
  EXPECT_EQ(c.assignments()[2].task, Task::kSweep);  // the goal-keeper's area
  c.SetStrategy(*BuiltinStrategies().Find("3-0-0"));
  EXPECT_EQ(c.strategy().name, "3-0-0");
  TeamObservation o2 = o;
  o2.time = 1.0 / 60;
  c.Step(o2);
  EXPECT_EQ(c.assignments()[2].task, Task::kFree);  // no goal-keeper any more
  EXPECT_EQ(c.assignments()[1].task, Task::kPlay);   // the centre lane's striker
  Strategy two = c.strategy();
  two.robots.pop_back();
  EXPECT_THROW(c.SetStrategy(two), UsageError);
}

TEST(ZoneController, APenaltyAgainstUsIsSweptByTheGoalKeeper) {
  for (bool with_plays : {false, true}) {
    ZoneController c = Make("1-1-1", Zone::kModified, with_plays);
    // The referee holds play for the penalty taken by the other team (1), ball on its spot.
    TeamObservation held = Obs(0.0, {-0.25, 0.0}, {{0.1, -0.3}, {0.1, 0.3}, {-0.49, 0}});
    held.state = PlayState::kKickoff;
    held.restart = Restart{RestartKind::kPenaltyKick, 1};
    for (int f = 0; f < 5; ++f) {
      held.time = f / 60.0;
      const auto d = c.Step(held);
      for (const auto& x : d) EXPECT_EQ(x.command.velocity_level, 0);
    }
    TeamObservation go = held;
    go.state = PlayState::kPlay;
    go.restart.reset();
    std::vector<agent::Decision> d;
    for (int f = 5; f < 5 + 120; ++f) {  // 2 s of play, the ball lies still
      go.time = f / 60.0;
      d = c.Step(go);
      EXPECT_EQ(c.set_play_active(), with_plays);
    }
    if (with_plays) {
      EXPECT_EQ(d[2].action, agent::ActionId::kSweepBall);  // the play's "then"
      EXPECT_EQ(d[0].action, agent::ActionId::kStop);       // the striker holds the centre
      EXPECT_NEAR(d[0].command.destination.x, 0.0, 0.01);
    } else {
      // The ball (u = -0.25) lies in the defender's area: the defender plays it.
      EXPECT_EQ(c.assignments()[1].task, Task::kPlay);
    }
  }
}

TEST(ZoneController, ASetPlayRunsForItsSecondsOnly) {
  ZoneController c = Make("1-1-1", Zone::kModified, true);
  TeamObservation o = Obs(0.0, {0.0, 0.0}, {{-0.06, 0.0}, {-0.2, 0.1}, {-0.46, 0}});
  o.state = PlayState::kKickoff;
  o.restart = Restart{RestartKind::kKickoff, 0};
  c.Step(o);
  o.state = PlayState::kPlay;
  o.restart.reset();
  const double seconds = BuiltinSetPlays().Select(RestartKind::kKickoff, Taker::kUs)->seconds;
  for (int f = 1; f < 60 * 3; ++f) {
    o.time = f / 60.0;
    c.Step(o);
    EXPECT_EQ(c.set_play_active(), o.time - 1.0 / 60 <= seconds + 1e-9) << o.time;
  }
}

// The referee places the two teams alike as seen from above (rules::PlaceRestart: a team's
// waiting rows at the same y whichever goal it defends, the mirror image x -> -x), and a
// team plays in its own frame, turned half a turn for the goal at +x. A set play must come
// out as that mirror image for either side; as written in its own frame, a sideways point
// (v != 0) lay on the other side of the placed robots for one side only, and there the
// robots' ways crossed (the goal kick's striker and defender, the kick-off's striker and
// the defender's block): vss3v3's control collided 10.6 times a game for the team at -x,
// 4.3 for the one at +x (docs/team.md "A level control").
TEST(ZoneController, SetPlaysAfterThePlacementAreMirrorImagesOnTheTwoSides) {
  const FieldGeometry f = FieldGeometry::Vss3v3();
  const std::array<Side, 2> sides = {Side::kNegX, Side::kPosX};
  std::vector<rules::RobotSlot> slots;
  for (int t = 0; t < 2; ++t)
    for (int id = 0; id < 3; ++id) slots.push_back({t, id});
  struct Case {
    RestartKind kind;
    bool ours;
  };
  int sideways = 0;  // moves of the plays checked with a sideways point
  for (const Case k :
       {Case{RestartKind::kGoalKick, true}, Case{RestartKind::kGoalKick, false},
        Case{RestartKind::kKickoff, true}, Case{RestartKind::kKickoff, false},
        Case{RestartKind::kFreeKick, true}, Case{RestartKind::kFreeKick, false},
        Case{RestartKind::kPenaltyKick, true}, Case{RestartKind::kPenaltyKick, false}}) {
    const SetPlay* play = BuiltinSetPlays().Select(k.kind, k.ours ? Taker::kUs : Taker::kThem);
    ASSERT_NE(play, nullptr);
    for (const SetPlayMove& m : play->moves) sideways += m.at.y != 0.0;
    std::array<std::vector<Vec2>, 2> dest;
    for (int t = 0; t < 2; ++t) {
      const Restart restart{k.kind, k.ours ? t : 1 - t};
      const rules::Placement p = rules::PlaceRestart(f, sides, slots, restart, {}, {});
      ZoneControllerConfig cfg;
      cfg.strategy = *BuiltinStrategies().Find("1-1-1");
      cfg.set_plays = BuiltinSetPlays();
      std::vector<agent::Agent> agents;
      agent::AgentConfig a;
      a.field = f;
      a.side = sides[static_cast<std::size_t>(t)];
      for (int i = 0; i < 3; ++i) agents.emplace_back(a);
      ZoneController c(cfg, std::move(agents));
      TeamObservation o;
      o.field = f;
      o.side = a.side;
      o.team = t;
      o.ball = p.ball;
      for (std::size_t r = 0; r < p.robots.size(); ++r)
        (slots[r].team == t ? o.own : o.opponents).push_back(p.robots[r]);
      o.state = PlayState::kKickoff;
      o.restart = restart;
      c.Step(o);
      o.state = PlayState::kPlay;
      o.restart.reset();
      o.time = 1.0 / 60;
      for (const agent::Decision& d : c.Step(o))
        dest[static_cast<std::size_t>(t)].push_back(d.command.destination);
      ASSERT_TRUE(c.set_play_active());
    }
    for (std::size_t r = 0; r < 3; ++r) {
      EXPECT_NEAR(dest[0][r].x, -dest[1][r].x, 1e-9)
          << RestartName(k.kind) << (k.ours ? " us" : " them") << ", robot " << r;
      EXPECT_NEAR(dest[0][r].y, dest[1][r].y, 1e-9)
          << RestartName(k.kind) << (k.ours ? " us" : " them") << ", robot " << r;
    }
  }
  EXPECT_GE(sideways, 3);  // the plays checked have sideways points to get wrong
}

}  // namespace
}  // namespace soty::team

namespace soty::team {
namespace {

TEST(ZoneController, TheGoalKeeperSweepsTheBallOutTowardsTheOpponent) {
  for (Side side : {Side::kNegX, Side::kPosX}) {
    ZoneController c = Make("1-1-1", Zone::kModified, false, side);
    // Ball in the keeper's area, the keeper between it and the own goal.
    std::vector<agent::Decision> d;
    for (int f = 0; f < 3; ++f) {
      d = c.Step(Obs(f / 60.0, {-0.4, 0.1}, {{0.1, 0}, {-0.25, -0.2}, {-0.47, 0.08}}, side));
    }
    ASSERT_EQ(c.assignments()[2].task, Task::kSweep);
    EXPECT_EQ(d[2].action, agent::ActionId::kSweepBall);
    const FieldGeometry f = FieldGeometry::Mirosot96();
    const double ball_u = ToFractions(f, side, FromFractions(f, side, {-0.4, 0.1})).x;
    const double dest_u = ToFractions(f, side, d[2].command.destination).x;
    EXPECT_GT(dest_u, ball_u) << "the sweep goes away from the own goal";
  }
}

TEST(ZoneController, TheGoalKeeperSteersRoundATeammateInItsWay) {
  // The ball in the goal-keeper's area: it sweeps. The defender (leaving, not on the ball)
  // stands between it and the ball: the sweep steers round it (IR obstacle avoidance on);
  // with the defender off its way, or the ball coming at the goal, it goes straight.
  for (Side side : {Side::kNegX, Side::kPosX}) {
    const Vec2 ball{-0.38, 0.0};
    struct Case {
      Vec2 defender;
      Vec2 ball_step;  ///< fractions of the field a frame
      bool avoid;
    };
    for (const Case& k :
         {Case{{-0.425, 0.03}, {0.0, 0.0}, true}, Case{{-0.3, 0.25}, {0.0, 0.0}, false},
          Case{{-0.425, 0.03}, {-0.002, 0.0}, false}}) {
      ZoneController c = Make("1-1-1", Zone::kModified, false, side);
      std::vector<agent::Decision> d;
      for (int f = 0; f < 6; ++f) {
        const Vec2 b = ball + k.ball_step * f;
        d = c.Step(Obs(f / 60.0, b, {{0.1, 0}, k.defender, {-0.47, 0.0}}, side));
      }
      ASSERT_EQ(c.assignments()[2].task, Task::kSweep);
      EXPECT_EQ(d[2].action, agent::ActionId::kSweepBall);
      EXPECT_EQ(d[2].command.avoid_obstacles, k.avoid)
          << "side " << static_cast<int>(side) << " defender " << k.defender.x << ","
          << k.defender.y;
      EXPECT_GT(d[2].command.velocity_level, 0);
    }
  }
}

TEST(ZoneController, ModifiedKeepsFieldRobotsOutOfTheOwnGoalArea) {
  // Balls round the own goal area; the field robots' destinations never lie in it (a second
  // robot there with the ball in it is a penalty kick), the plain zone's may.
  const FieldGeometry f = FieldGeometry::Mirosot96();
  const std::vector<Vec2> balls = {{-0.47, -0.4}, {-0.47, 0.38}, {-0.4, 0.0}, {-0.44, 0.3}};
  bool plain_enters = false;
  for (Zone zone : {Zone::kModified, Zone::kPlain}) {
    for (Vec2 b : balls) {
      ZoneController c = Make("1-1-1", zone);
      for (int fr = 0; fr < 30; ++fr) {
        const auto d = c.Step(Obs(fr / 60.0, b, {{0.1, 0}, {-0.47, 0.1}, {-0.46, -0.05}}));
        for (int k = 0; k < 2; ++k) {
          const bool in = f.InGoalArea(Side::kNegX, d[k].command.destination);
          if (zone == Zone::kModified) {
            EXPECT_FALSE(in) << "robot " << k << " ball " << b.x << "," << b.y;
          }
          plain_enters = plain_enters || in;
        }
      }
    }
  }
  EXPECT_TRUE(plain_enters);  // the scenes are ones that lead a field robot in
}

TEST(ZoneController, ARobotWaitingAtItsSpotIsNotBackedOffAsStuck) {
  // The striker has a ball far upfield; the defender waits at its block point and the keeper
  // at its guard point. Their own ASMs would send them elsewhere: the supervisor must watch
  // the command they were sent (stand still), not its own, or it backs them off as stuck.
  ZoneController c = Make("1-1-1", Zone::kModified);
  TeamObservation o = Obs(0.0, {0.3, 0.2}, {{0.0, 0.2}, {-0.25, 0.0}, {-0.46, 0.0}});
  c.Step(o);
  o.own[1].position = c.assignments()[1].target;
  o.own[2].position = c.assignments()[2].target;
  bool striker_stuck = false;
  for (int f = 1; f < 180; ++f) {
    o.time = f / 60.0;
    const auto d = c.Step(o);
    EXPECT_FALSE(d[1].stuck) << o.time;
    EXPECT_FALSE(d[2].stuck) << o.time;
    striker_stuck = striker_stuck || d[0].stuck;  // told to move, it does not: stuck
  }
  EXPECT_TRUE(striker_stuck);
}

}  // namespace
}  // namespace soty::team
