// soty-play serve's pieces without sockets: the lockstep gate and the pacer's flags, the
// built-in referee (soty's rules behind VSSReferee's commands, placements, STOP, GAME_ON),
// a series' seeds and the game logs it writes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <set>

#include "common/test_util.hpp"
#include "soty/core/error.hpp"
#include "soty/serve/serve.hpp"
#include "soty/serve/clock.hpp"
#include "soty/serve/referee.hpp"
#include "soty/io/gamelog.hpp"
#include "soty/net/vssref.hpp"

namespace soty::serve {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

TEST(LockstepGate, RepeatsTheFirstFrameUntilEveryClientAnsweredThenTimesOut) {
  PaceOptions p;
  p.lockstep = true;
  p.timeout = 0.05;
  p.repeat = 0.02;
  LockstepGate g(p);
  const Clock::time_point t0 = Clock::now();
  // Before the first frame: no wait (clients wait for vision), a packet counts for nothing.
  EXPECT_FALSE(g.waiting(t0));
  EXPECT_EQ(g.Remaining(t0, 10ms), 0us);
  g.Answered(0, t0);
  g.Answered(1, t0);
  EXPECT_FALSE(g.started());
  // The first frame: waits without limit, the frame due again every 20 ms.
  g.FrameSent(t0);
  EXPECT_TRUE(g.waiting(t0));
  EXPECT_FALSE(g.RepeatDue(t0 + 19ms));
  EXPECT_EQ(g.Remaining(t0 + 15ms, 10ms), 5ms);  // until the copy is due
  EXPECT_TRUE(g.RepeatDue(t0 + 20ms));
  EXPECT_EQ(g.Remaining(t0 + 20ms, 10ms), 0us);
  EXPECT_FALSE(g.TimedOut(t0 + 10s));  // no timeout before the start
  g.Repeated(t0 + 20ms);
  EXPECT_FALSE(g.RepeatDue(t0 + 30ms));
  EXPECT_TRUE(g.RepeatDue(t0 + 40ms));
  EXPECT_EQ(g.repeats(), 1);
  // Blue answers an early copy, yellow a later one: both count (copies are the same frame).
  g.Answered(0, t0 + 25ms);
  g.Repeated(t0 + 40ms);
  EXPECT_TRUE(g.waiting(t0 + 45ms));
  EXPECT_FALSE(g.started());
  g.Answered(1, t0 + 45ms);
  EXPECT_TRUE(g.started());
  EXPECT_FALSE(g.RepeatDue(t0 + 80ms));  // no copy after the start
  // Settling: one repeat period for the answers to the last copy still on their way.
  EXPECT_TRUE(g.waiting(t0 + 60ms));
  EXPECT_EQ(g.Remaining(t0 + 60ms, 10ms), 5ms);
  EXPECT_FALSE(g.TimedOut(t0 + 64ms));
  g.Answered(0, t0 + 62ms);  // blue's answer to the copy at 40 ms: still the first frame's
  EXPECT_FALSE(g.waiting(t0 + 65ms));
  EXPECT_NEAR(g.startup_seconds(), 0.065, 1e-9);
  EXPECT_EQ(g.repeats(), 2);
  // The second frame: both again, with the timeout now.
  const Clock::time_point t1 = t0 + 70ms;
  g.FrameSent(t1);
  EXPECT_TRUE(g.waiting(t1));
  EXPECT_FALSE(g.RepeatDue(t1 + 1s));
  g.Answered(1, t1);
  EXPECT_TRUE(g.waiting(t1));
  EXPECT_GT(g.Remaining(t1, 10ms), 0us);
  EXPECT_LE(g.Remaining(t1, 10ms), 10ms);
  EXPECT_FALSE(g.TimedOut(t1 + 10ms));
  EXPECT_EQ(g.Remaining(t1 + 60ms, 10ms), 0us);
  EXPECT_TRUE(g.TimedOut(t1 + 60ms));
  EXPECT_EQ(g.timeouts(), 1);
  EXPECT_FALSE(g.waiting(t1 + 60ms));
  g.FrameSent(t1 + 60ms);
  g.Answered(0, t1 + 61ms);
  g.Answered(1, t1 + 61ms);
  EXPECT_FALSE(g.waiting(t1 + 61ms));
  EXPECT_EQ(g.timeouts(), 1);
  EXPECT_EQ(g.repeats(), 2);
}

TEST(LockstepGate, OneClientAndDisabled) {
  PaceOptions p;
  p.lockstep = true;
  p.clients = {false, true};
  LockstepGate g(p);
  const Clock::time_point t0 = Clock::now();
  g.FrameSent(t0);
  g.Answered(0, t0);
  EXPECT_TRUE(g.waiting(t0));  // blue is not expected
  EXPECT_FALSE(g.started());
  g.Answered(1, t0);
  EXPECT_TRUE(g.started());
  EXPECT_FALSE(g.waiting(t0 + 1s));
  p.lockstep = false;
  LockstepGate off(p);
  EXPECT_FALSE(off.waiting(t0));
  off.FrameSent(t0);
  EXPECT_FALSE(off.waiting(t0));
  EXPECT_FALSE(off.RepeatDue(t0 + 1s));
  EXPECT_EQ(off.Remaining(t0, 10ms), 0us);
  EXPECT_EQ(off.startup_seconds(), 0.0);
}

TEST(ServePace, FlagsParseAndValidate) {
  std::string why;
  EXPECT_EQ(ParseSpeed("max", &why), 0.0);
  EXPECT_EQ(ParseSpeed("10", &why), 10.0);
  EXPECT_EQ(ParseSpeed("2.5", &why), 2.5);
  EXPECT_FALSE(ParseSpeed("0", &why));
  EXPECT_FALSE(ParseSpeed("-1", &why));
  EXPECT_FALSE(ParseSpeed("fast", &why));
  EXPECT_NE(why.find("`speed`"), std::string::npos);
  EXPECT_EQ(ParseClients("blue,yellow", &why), (std::array<bool, 2>{true, true}));
  EXPECT_EQ(ParseClients("yellow,blue", &why), (std::array<bool, 2>{true, true}));
  EXPECT_EQ(ParseClients("yellow", &why), (std::array<bool, 2>{false, true}));
  EXPECT_FALSE(ParseClients("red", &why));
  EXPECT_FALSE(ParseClients("blue,blue", &why));
  EXPECT_FALSE(ParseClients("", &why));
  PaceOptions p;
  p.speed = 0;
  EXPECT_FALSE(p.IsValid(&why));  // max without lockstep: nothing paces the frames
  EXPECT_NE(why.find("`lockstep`"), std::string::npos);
  p.lockstep = true;
  EXPECT_TRUE(p.IsValid(&why)) << why;
  ServeOptions s;
  s.yellow_robots = 0;
  s.pace.lockstep = true;  // waits for yellow, which has no robot
  EXPECT_FALSE(s.IsValid(&why));
  EXPECT_NE(why.find("`clients`"), std::string::npos);
  s.pace.clients = {true, false};
  EXPECT_TRUE(s.IsValid(&why)) << why;
  s.referee.games = 3;  // a series without the referee
  EXPECT_FALSE(s.IsValid(&why));
  EXPECT_NE(why.find("`referee`"), std::string::npos);
}

TEST(ServePacer, NeverRunsAheadOfItsSpeed) {
  ServePacer p(1.0 / 60, 10);  // 600 frames a wall second
  const Clock::time_point t0 = Clock::now();
  for (int i = 0; i < 31; ++i) p.WaitForNextFrame();  // the first call starts the clock
  EXPECT_GE(Clock::now() - t0, std::chrono::duration<double>(30.0 / 600));
  EXPECT_GT(p.seconds(), 0.0);
}

TEST(ServePacer, SpeedScalesThePeriod) {
  EXPECT_EQ(ServePacer(1.0 / 60, 0).period(), Clock::duration::zero());
  const double p1 = std::chrono::duration<double>(ServePacer(1.0 / 60, 1).period()).count();
  const double p10 = std::chrono::duration<double>(ServePacer(1.0 / 60, 10).period()).count();
  EXPECT_NEAR(p1, 1.0 / 60, 1e-9);
  EXPECT_NEAR(p10, 1.0 / 600, 1e-9);
}

// serve's world for the referee: blue 0 and yellow 0 on FIRASim's field.
struct Served {
  sim::WorldDef def;
  std::vector<sim::RobotSpec> specs{{0, 0, {}}, {1, 0, {}}};
  std::unique_ptr<sim::World> world;
  Served() {
    def.field = FieldGeometry::Vss3v3();
    def.ball_radius = 0.0215;
    world = std::make_unique<sim::World>(def, specs);
    for (int k = 0; k < 2; ++k) world->OverrideWheels(k, link::WheelSpeeds{});
  }
};

ServeRefereeOptions RefOptions() {
  ServeRefereeOptions o;
  o.enabled = true;
  o.rules.duration = 60;
  o.placement_time = 1.0;
  o.goal_placement_time = 2.0;
  o.stop_time = 0.5;
  return o;
}

// Steps world and referee one frame; returns the commands sent in it.
std::vector<net::RefereeCommand> Frame(Served& s, ServeReferee& r) {
  s.world->StepFrame();
  std::vector<net::RefereeCommand> out;
  r.Update(*s.world, &out);
  return out;
}

std::vector<std::uint8_t> PlacementBytes(net::TeamColor team, double x, double y, double deg) {
  net::Placement p;
  p.team = team;
  p.robots.push_back({0, x, y, deg});
  return net::EncodePlacement(p);
}

// A robot may be placed in a goal box (soty's own goal-kick placement puts the goal-keeper
// there, rules::PlaceRestart), not beside the goal behind the goal line.
TEST(ServeReferee, APlacementInTheGoalMouthIsTakenOneBesideTheGoalIsRefused) {
  Served s;
  ServeReferee r(RefOptions(), s.def);
  Frame(s, r);  // the kick-off
  const FieldGeometry& f = s.def.field;
  const double keeper_x = -(f.HalfLength() - f.goal_area_depth + 0.03 + 0.09);  // PlaceRestart's
  ASSERT_GT(std::abs(keeper_x), f.HalfLength() - 0.5 * s.def.robot_size);  // past the old check
  r.OnPlacement(PlacementBytes(net::TeamColor::kBlue, keeper_x, 0.0, 0));
  r.OnPlacement(PlacementBytes(net::TeamColor::kYellow, f.HalfLength() + 0.05,
                               0.5 * f.goal_width + 0.05, 180));  // behind the goal line, beside
  for (int i = 1; i <= 60; ++i) Frame(s, r);
  EXPECT_EQ(r.counters().robots_placed, 1);
  EXPECT_EQ(r.counters().robots_refused, 1);
  EXPECT_NEAR(s.world->robot(0).position.x, keeper_x, 1e-6);
}

TEST(ServeReferee, KickoffPlacementStopGameOnThenAGoal) {
  Served s;
  ServeReferee r(RefOptions(), s.def);
  // Frame 0: the kick-off, for the team the seed drew; every robot held.
  std::vector<net::RefereeCommand> c = Frame(s, r);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].foul, net::Foul::kKickoff);
  ASSERT_NE(c[0].team, net::TeamColor::kNone);
  EXPECT_TRUE(s.world->held());
  EXPECT_EQ(r.events().front().kind, EventKind::kKickoff);
  // Blue answers: robot 0 at (-0.3, 0.2) facing +y. Not moved before the window closes.
  r.OnPlacement(PlacementBytes(net::TeamColor::kBlue, -0.3, 0.2, 90));
  r.OnPlacement(PlacementBytes(net::TeamColor::kYellow, 5.0, 0.0, 0));  // off the field
  int frames = 1;
  for (; frames < 60; ++frames) {
    ASSERT_TRUE(Frame(s, r).empty()) << frames;
    EXPECT_TRUE(s.world->held());
  }
  EXPECT_GT(std::abs(s.world->robot(0).position.y - 0.2), 0.01);
  // Frame 60 (1 s): the window closes: blue 0 placed, yellow's off-field robot refused, STOP.
  c = Frame(s, r);
  ++frames;
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].foul, net::Foul::kStop);
  EXPECT_NEAR(c[0].timestamp, 1.0, 1e-9);
  EXPECT_NEAR(s.world->robot(0).position.x, -0.3, 1e-6);
  EXPECT_NEAR(s.world->robot(0).position.y, 0.2, 1e-6);
  EXPECT_NEAR(s.world->robot(0).heading, std::numbers::pi / 2, 1e-6);
  EXPECT_EQ(r.counters().placements, 2);
  EXPECT_EQ(r.counters().robots_placed, 1);
  EXPECT_EQ(r.counters().robots_refused, 1);
  EXPECT_TRUE(s.world->held());
  // 0.5 s later: GAME_ON, play.
  for (; frames < 90; ++frames) ASSERT_TRUE(Frame(s, r).empty());
  c = Frame(s, r);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].foul, net::Foul::kGameOn);
  EXPECT_FALSE(s.world->held());
  // A placement now is late.
  r.OnPlacement(PlacementBytes(net::TeamColor::kBlue, -0.3, 0.2, 90));
  EXPECT_EQ(r.counters().placements_late, 1);
  r.OnPlacement(std::vector<std::uint8_t>{0xff, 0xff, 0xff});
  EXPECT_EQ(r.counters().placements_malformed, 1);
  // The ball into yellow's goal (+x): blue scores; next frame the kick-off is yellow's, with
  // the goal's longer window (2 s).
  s.world->PlaceBall({0.8, 0.0}, {0.5, 0.0});
  c = Frame(s, r);
  EXPECT_TRUE(c.empty());
  EXPECT_EQ(r.score(), (std::array<int, 2>{1, 0}));
  c = Frame(s, r);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].foul, net::Foul::kKickoff);
  EXPECT_EQ(c[0].team, net::TeamColor::kYellow);
  int quiet = 0;
  while (Frame(s, r).empty() && quiet < 500) ++quiet;
  EXPECT_EQ(quiet, 119);  // STOP in the 120th frame after the kick-off: 2 s
}

TEST(ServeReferee, ThreeASideSendsTheGoalAreaFoulsWithTheKickersColour) {
  Served s;
  s.specs.clear();
  for (int t = 0; t < 2; ++t)
    for (int k = 0; k < 3; ++k) s.specs.push_back({t, k, {}});
  s.world = std::make_unique<sim::World>(s.def, s.specs);
  for (int k = 0; k < 6; ++k) s.world->OverrideWheels(k, link::WheelSpeeds{});
  ServeRefereeOptions o = RefOptions();
  o.rules.fouls = true;
  o.placement_time = 0;
  o.stop_time = 0;
  ServeReferee r(o, s.def);
  bool on = false;
  for (int i = 0; i < 60 && !on; ++i)
    for (const net::RefereeCommand& c : Frame(s, r)) on = on || c.foul == net::Foul::kGameOn;
  ASSERT_TRUE(on);
  // Two blue robots (blue defends -x) in blue's goal area with the ball: yellow's penalty.
  s.world->PlaceRobot(0, {{-0.70, 0.15}, 0.0});
  s.world->PlaceRobot(1, {{-0.70, -0.15}, 0.0});
  s.world->PlaceBall({-0.66, 0.0});
  // (The rules' own 0.25 s pause after the kick-off ends first.)
  std::vector<net::RefereeCommand> c;
  for (int i = 0; i < 40 && c.empty(); ++i)
    for (const net::RefereeCommand& x : Frame(s, r))
      if (x.foul != net::Foul::kGameOn) c.push_back(x);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].foul, net::Foul::kPenaltyKick);
  EXPECT_EQ(c[0].team, net::TeamColor::kYellow);
  EXPECT_EQ(r.events().back().kind, EventKind::kPenaltyKick);
  // serve placed the ball on blue's penalty mark.
  const FieldGeometry& f = s.def.field;
  EXPECT_NEAR(s.world->ball().x, -(f.HalfLength() - f.penalty_mark), 1e-6);
}

TEST(ServeReferee, FreeBallCarriesTheQuadrant) {
  Served s;
  ServeRefereeOptions o = RefOptions();
  o.rules.stuck_time = 1.0;
  o.placement_time = 0;
  o.stop_time = 0;
  ServeReferee r(o, s.def);
  std::vector<net::RefereeCommand> all;
  for (int i = 0; i < 200; ++i) {
    const std::vector<net::RefereeCommand> c = Frame(s, r);
    all.insert(all.end(), c.begin(), c.end());
  }
  // Nobody moves: a free ball after 1 s of play, its quadrant that of soty's spot.
  bool free_ball = false;
  for (const net::RefereeCommand& c : all)
    if (c.foul == net::Foul::kFreeBall) {
      free_ball = true;
      EXPECT_GE(c.quadrant, 1);
      EXPECT_LE(c.quadrant, 4);
      EXPECT_EQ(c.team, net::TeamColor::kNone);
    }
  EXPECT_TRUE(free_ball);
  const Vec2 b = s.world->ball();
  EXPECT_EQ(all.back().foul, net::Foul::kGameOn);
  EXPECT_GT(std::abs(b.x), 0.1);  // on a free-ball spot, not the centre
}

TEST(ServeReferee, SeriesSeedsTheKickoffsAndEnds) {
  std::set<int> first;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    Served s;
    ServeRefereeOptions o = RefOptions();
    o.seed = seed;
    ServeReferee r(o, s.def);
    const net::TeamColor kicker = Frame(s, r)[0].team;
    first.insert(static_cast<int>(kicker));
    Served s2;  // the same seed: the same kick-off
    ServeReferee r2(o, s2.def);
    EXPECT_EQ(Frame(s2, r2)[0].team, kicker);
  }
  EXPECT_EQ(first.size(), 2u);  // both colours kick off first in some game
  // A short game ends with HALT; the next starts at frame 0 with the next seed.
  Served s;
  ServeRefereeOptions o = RefOptions();
  o.rules.duration = 2.0;
  o.placement_time = 0.1;
  o.stop_time = 0.1;
  o.games = 2;
  ServeReferee r(o, s.def);
  bool halt = false;
  for (int i = 0; i < 1000 && !r.game_over(); ++i)
    for (const net::RefereeCommand& c : Frame(s, r)) halt = halt || c.foul == net::Foul::kHalt;
  EXPECT_TRUE(r.game_over());
  EXPECT_TRUE(halt);
  EXPECT_EQ(r.events().back().kind, EventKind::kEnd);
  EXPECT_EQ(r.events().front().frame, 0);
  r.NextGame();
  EXPECT_EQ(r.game(), 1);
  EXPECT_EQ(r.game_seed(), o.seed + 1);
  EXPECT_FALSE(r.game_over());
  EXPECT_EQ(r.score(), (std::array<int, 2>{0, 0}));
  ASSERT_FALSE(Frame(s, r).empty());
  EXPECT_EQ(r.events().front().frame, 0);  // counted from this game's first frame
  EXPECT_EQ(r.events().front().kind, EventKind::kKickoff);
}

TEST(ServeRecorder, WritesAGameLogPerGame) {
  soty::test::TempDir tmp;
  const fs::path dir = tmp.Path("series");
  Served s;
  ServeRefereeOptions o = RefOptions();
  o.rules.duration = 1.0;
  o.placement_time = 0.1;
  o.stop_time = 0.1;
  o.games = 2;
  o.record_dir = dir.string();
  ServeRecorder rec(o, s.def.field, s.def.frame_period, s.specs);
  rec.CheckPaths();
  ServeReferee r(o, s.def);
  rec.Open(0, r.game_seed(), "test");
  sim::Snapshot snap;
  std::vector<net::RefereeCommand> c;
  while (!r.game_over()) {
    s.world->StepFrame();
    r.Update(*s.world, &c);
    s.world->Observe(&snap);
    const double t = static_cast<double>(r.game_frame() - 1) * s.def.frame_period;
    rec.Append(t, snap, {{t, -t}, {1.5, 2.5}});
  }
  const std::string path = rec.Close(r.events());
  EXPECT_EQ(path, (dir / "game-000.h5").string());
  const io::GameLog g = io::ReadGameLog(path);
  EXPECT_EQ(g.header.num_robots(), 2);
  EXPECT_EQ(g.header.seed, o.seed);
  EXPECT_EQ(g.header.team_names[0], "blue");
  EXPECT_EQ(g.num_frames(), r.game_frame());
  EXPECT_EQ(g.events.front().kind, EventKind::kKickoff);
  EXPECT_EQ(g.events.back().kind, EventKind::kEnd);
  EXPECT_EQ(g.action[0], -1);
  ASSERT_TRUE(g.header.has_wheels);
  ASSERT_EQ(g.wheels.size(), 2 * g.time.size());
  EXPECT_EQ(g.wheels[2 * 10], (std::array<double, 2>{g.time[10], -g.time[10]}));
  EXPECT_EQ(g.wheels[2 * 10 + 1], (std::array<double, 2>{1.5, 2.5}));
  // Without --overwrite the next series refuses the existing log before playing.
  ServeRecorder again(o, s.def.field, s.def.frame_period, s.specs);
  EXPECT_THROW(again.CheckPaths(), UsageError);
}

}  // namespace
}  // namespace soty::serve
