#include "soty/rules/referee.hpp"
#include "soty/game/world_rules.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "soty/core/error.hpp"

namespace soty::sim {
namespace {

using rules::Referee;
using rules::RefereeDef;

constexpr std::array<Side, 2> kSides{Side::kNegX, Side::kPosX};

struct Game {
  World world;
  Referee referee;
  game::WorldHands hands{world};
  rules::PitchState pitch;
  // The referee on the world's truth, placing through its hands (as game::RunGame does).
  void Update() { referee.Update(game::ReadPitch(world, &pitch), hands); }
  explicit Game(bool solo = false, RefereeDef def = Exact())
      : world(WorldDef{}, Robots(solo)), referee(def, game::PitchOf(WorldDef{}), kSides) {}
  static RefereeDef Exact() {
    RefereeDef d;
    d.placement_jitter = 0;
    d.heading_jitter = 0;
    return d;
  }
  static std::vector<RobotSpec> Robots(bool solo) {
    RobotSpec r, o;
    o.team = 1;
    if (solo) return {r};
    return {r, o};
  }
  // One frame as the game runner does it: the referee, then the physics.
  void Frame() {
    Update();
    world.StepFrame();
  }
  void Frames(int n) {
    for (int i = 0; i < n; ++i) Frame();
  }
};

TEST(RefereeDef, Validation) {
  std::string why;
  EXPECT_TRUE(RefereeDef{}.IsValid(&why)) << why;
  RefereeDef d;
  d.duration = 0;
  EXPECT_FALSE(d.IsValid(&why));
  EXPECT_NE(why.find("duration"), std::string::npos);
  d = {};
  d.first_kickoff_team = 2;
  EXPECT_FALSE(d.IsValid(&why));
  d = {};
  d.kickoff_distance = 0.03;  // the kicker would overlap the ball
  EXPECT_THROW(Referee(d, game::PitchOf(WorldDef{}), kSides), UsageError);
  EXPECT_THROW(Referee(RefereeDef{}, game::PitchOf(WorldDef{}), {Side::kNegX, Side::kNegX}), UsageError);
}

TEST(Referee, KickoffPlacesBallAndRobotsInTheirHalves) {
  Game g;
  g.Update();
  ASSERT_EQ(g.referee.events().size(), 1u);
  EXPECT_EQ(g.referee.events()[0], (Event{0, EventKind::kKickoff, 0}));
  EXPECT_EQ(g.referee.state(), PlayState::kKickoff);
  EXPECT_TRUE(g.world.held());
  EXPECT_EQ(g.world.ball(), Vec2(0.0, 0.0));
  const Pose r = g.world.robot(0), o = g.world.robot(1);
  const FieldGeometry f;
  EXPECT_LT(r.position.x, 0.0);  // team 0 defends -x
  EXPECT_GT(o.position.x, 0.0);
  EXPECT_LT(r.position.Norm(), f.centre_circle_radius);  // the kicker is at the ball
  EXPECT_GT(o.position.Norm(), f.centre_circle_radius + 0.5 * WorldDef{}.robot_size);
  EXPECT_NEAR(r.heading, 0.0, 1e-6);  // both face the ball
  EXPECT_NEAR(std::abs(o.heading), std::numbers::pi, 1e-6);
  // Held for restart_pause, then play.
  const int pause = static_cast<int>(std::lround(RefereeDef{}.restart_pause * 60));
  g.world.StepFrame();
  for (int i = 1; i < pause; ++i) {
    g.Frame();
    EXPECT_EQ(g.referee.state(), PlayState::kKickoff) << i;
  }
  g.Frame();
  EXPECT_EQ(g.referee.state(), PlayState::kPlay);
  EXPECT_FALSE(g.world.held());
}

TEST(Referee, PlacementJitterIsSeededAndBounded) {
  auto kickoff = [](std::uint64_t seed) {
    RefereeDef d;
    d.seed = seed;
    Game g(false, d);
    g.Update();
    return std::array<Pose, 2>{g.world.robot(0), g.world.robot(1)};
  };
  const auto exact = [] {
    Game g;
    g.Update();
    return std::array<Pose, 2>{g.world.robot(0), g.world.robot(1)};
  }();
  EXPECT_EQ(kickoff(1), kickoff(1));
  EXPECT_NE(kickoff(1), kickoff(2));
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const auto p = kickoff(seed);
    for (int k = 0; k < 2; ++k) {
      EXPECT_LE(std::abs(p[k].position.x - exact[k].position.x), RefereeDef{}.placement_jitter + 1e-6);
      EXPECT_LE(std::abs(p[k].position.y - exact[k].position.y), RefereeDef{}.placement_jitter + 1e-6);
      EXPECT_LE(std::abs(WrapAngle(p[k].heading - exact[k].heading)), RefereeDef{}.heading_jitter + 1e-6);
    }
  }
}

TEST(Referee, HeldRobotsDoNotMove) {
  Game g;
  g.Update();
  const Pose before = g.world.robot(0);
  g.world.OverrideWheels(0, link::WheelSpeeds{0.5, 0.5});
  g.world.StepFrame();
  EXPECT_EQ(g.world.robot(0), before);
}

TEST(Referee, GoalIsScoredWhenTheWholeBallIsPastTheLineInsideTheMouth) {
  Game g;
  g.Frames(30);
  ASSERT_EQ(g.referee.state(), PlayState::kPlay);
  const FieldGeometry f;
  const double r = WorldDef{}.ball_radius;
  // Half over the line: no goal.
  g.world.PlaceBall({f.HalfLength() + 0.5 * r, 0.05});
  g.Frame();
  EXPECT_EQ(g.referee.score()[0], 0);
  // All over the +x line: R (team 0, defending -x) scores.
  g.world.PlaceBall({f.HalfLength() + r + 0.002, 0.05});
  const std::int64_t goal_frame = g.world.frame();
  g.Frame();
  EXPECT_EQ(g.referee.score()[0], 1);
  EXPECT_EQ(g.referee.score()[1], 0);
  EXPECT_EQ(g.referee.events().back(), (Event{goal_frame, EventKind::kGoal, 0}));
  // Next frame: kick-off by the conceding team, ball back at the centre.
  g.Frame();
  EXPECT_EQ(g.referee.events().back(), (Event{goal_frame + 1, EventKind::kKickoff, 1}));
  EXPECT_EQ(g.referee.state(), PlayState::kKickoff);
  EXPECT_LT(g.world.ball().Norm(), 1e-9);
  EXPECT_GT(g.world.robot(1).position.x, 0.0);
  EXPECT_LT(g.world.robot(1).position.Norm(), f.centre_circle_radius);  // O kicks off now
  // And into the -x goal: O scores.
  g.Frames(30);
  g.world.PlaceBall({-(f.HalfLength() + r + 0.01), -0.1});
  g.Frame();
  EXPECT_EQ(g.referee.score()[1], 1);
  g.Frame();
  EXPECT_EQ(g.referee.events().back().kind, EventKind::kKickoff);
  EXPECT_EQ(g.referee.events().back().team, 0);
}

TEST(Referee, BallBeyondTheLineOutsideTheMouthIsNoGoal) {
  Game g;
  g.Frames(30);
  const FieldGeometry f;
  g.world.PlaceBall({f.HalfLength() + 0.03, 0.5 * f.goal_width + 0.03});
  g.Update();
  EXPECT_EQ(g.referee.score()[0], 0);
  EXPECT_EQ(g.referee.state(), PlayState::kPlay);
}

TEST(Referee, FreeBallAfterTenSecondsWithoutProgress) {
  Game g;
  g.Frames(30);
  ASSERT_EQ(g.referee.state(), PlayState::kPlay);
  // Park the robots far away; a slowly creeping ball (under stuck_radius) is no progress.
  g.world.PlaceRobot(0, {{-0.5, -0.3}, 0.0});
  g.world.PlaceRobot(1, {{0.5, -0.3}, 0.0});
  g.world.PlaceBall({0.30, 0.30});
  const std::int64_t start = g.world.frame();
  int free_at = -1;
  for (int i = 0; i < 700 && free_at < 0; ++i) {
    if (i % 60 == 0) g.world.PlaceBall({0.30 + 0.004 * (i / 60), 0.30});
    g.Frame();
    for (const Event& e : g.referee.events())
      if (e.kind == EventKind::kFreeBall) free_at = static_cast<int>(e.frame - start);
  }
  ASSERT_GT(free_at, 0);
  EXPECT_NEAR(free_at, 600, 3);  // 10 s at 60 frames per second
  EXPECT_EQ(g.referee.state(), PlayState::kFreeBall);
  // The ball goes to the nearest spot, (L/4, W/4); each robot on its own side of it.
  const FieldGeometry f;
  const Vec2 spot{0.25 * f.length, 0.25 * f.width};
  EXPECT_NEAR(Distance(g.world.ball(), spot), 0.0, 1e-6);
  EXPECT_NEAR(g.world.robot(0).position.x, spot.x - RefereeDef{}.free_ball_distance, 1e-6);
  EXPECT_NEAR(g.world.robot(1).position.x, spot.x + RefereeDef{}.free_ball_distance, 1e-6);
  EXPECT_EQ(g.referee.events().back().team, -1);
  g.Frames(30);
  EXPECT_EQ(g.referee.state(), PlayState::kPlay);
}

TEST(Referee, MovingBallIsNoFreeBall) {
  Game g;
  g.Frames(30);
  g.world.PlaceRobot(0, {{-0.5, -0.3}, 0.0});
  g.world.PlaceRobot(1, {{0.5, -0.3}, 0.0});
  for (int i = 0; i < 900; ++i) {
    if (i % 120 == 0) g.world.PlaceBall({0.1 * ((i / 120) % 3), 0.2});
    g.Frame();
  }
  for (const Event& e : g.referee.events()) EXPECT_NE(e.kind, EventKind::kFreeBall);
}

TEST(Referee, ClockEndsTheGame) {
  RefereeDef d = Game::Exact();
  d.duration = 2.0;
  Game g(false, d);
  EXPECT_EQ(g.referee.num_frames(), 120);
  int frames = 0;
  while (!g.referee.finished()) {
    g.Frame();
    ++frames;
    ASSERT_LE(frames, 200);
  }
  EXPECT_EQ(frames, 120);
  EXPECT_EQ(g.referee.events().back(), (Event{119, EventKind::kEnd, -1}));
  const std::size_t n = g.referee.events().size();
  g.Frame();  // nothing more after the end
  EXPECT_EQ(g.referee.events().size(), n);
}

TEST(Referee, SoloKickoffsScatterBallAndRobot) {
  const FieldGeometry f;
  Game g(true);
  std::vector<Vec2> balls;
  for (int goal = 0; goal < 5; ++goal) {
    g.Update();  // the kick-off placement
    const Vec2 b = g.world.ball(), r = g.world.robot(0).position;
    EXPECT_LE(std::abs(b.x), f.HalfLength() - 0.15 + 1e-12);
    EXPECT_LE(std::abs(b.y), 0.5 * f.width - 0.15 + 1e-12);
    EXPECT_GE(Distance(b, r), 0.25);
    EXPECT_GT(b.Norm(), 1e-6);  // not the centre kick-off
    for (const Vec2& earlier : balls) EXPECT_GT(Distance(b, earlier), 1e-6);
    balls.push_back(b);
    g.world.StepFrame();
    g.Frames(30);
    g.world.PlaceBall({f.HalfLength() + 0.03, 0.0});  // a goal: the next kick-off follows
    g.Frames(1);
  }
  EXPECT_EQ(g.referee.score()[0], 5);
  // Switched off: the centre kick-off.
  RefereeDef centre = Game::Exact();
  centre.solo_scatter = false;
  Game c(true, centre);
  c.Update();
  EXPECT_NEAR(c.world.ball().Norm(), 0.0, 1e-12);
  // Two-team games keep the centre kick-off whatever the setting.
  Game two(false);
  two.Update();
  EXPECT_NEAR(two.world.ball().Norm(), 0.0, 1e-12);
}

TEST(Referee, SoloRobotKicksOffAfterEveryGoal) {
  RefereeDef d = Game::Exact();
  d.first_kickoff_team = 1;  // absent in solo play: team 0 kicks off instead
  Game g(true, d);
  g.Update();
  EXPECT_EQ(g.referee.events().back().team, 0);
  g.world.StepFrame();
  g.Frames(30);
  const FieldGeometry f;
  g.world.PlaceBall({f.HalfLength() + 0.03, 0.0});
  g.Frames(2);
  EXPECT_EQ(g.referee.score()[0], 1);
  EXPECT_EQ(g.referee.events().back(), (Event{g.world.frame() - 1, EventKind::kKickoff, 0}));
}

}  // namespace
}  // namespace soty::sim
