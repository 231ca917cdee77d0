// The referee's goal-area fouls (RefereeDef::fouls): penalty kick, free kick, goal kick.
#include <gtest/gtest.h>

#include "soty/rules/referee.hpp"
#include "soty/game/world_rules.hpp"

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
  explicit Game(bool fouls) : world(WorldDef{}, Robots()), referee(Def(fouls), game::PitchOf(WorldDef{}), kSides) {
    Update();  // the kick-off
    for (int i = 0; i < 30 && referee.state() != PlayState::kPlay; ++i) Frame();
  }
  static RefereeDef Def(bool fouls) {
    RefereeDef d;
    d.placement_jitter = 0;
    d.heading_jitter = 0;
    d.fouls = fouls;
    return d;
  }
  static std::vector<RobotSpec> Robots() {
    std::vector<RobotSpec> r;
    for (int t = 0; t < 2; ++t)
      for (int k = 0; k < 3; ++k) r.push_back({t, k, RobotDef{}});
    return r;
  }
  void Frame() {
    Update();
    world.StepFrame();
  }
  // Frames until an event after the first `seen`, at most n; the new events.
  std::vector<Event> Until(std::size_t seen, int n) {
    for (int i = 0; i < n && referee.events().size() == seen; ++i) Frame();
    return {referee.events().begin() + static_cast<std::ptrdiff_t>(seen), referee.events().end()};
  }
  // Team 0's robots at `p0`, `p1`, `p2` (team 1's far away), held there.
  void Team0At(Vec2 p0, Vec2 p1, Vec2 p2) {
    world.PlaceRobot(0, {p0, 0});
    world.PlaceRobot(1, {p1, 0});
    world.PlaceRobot(2, {p2, 0});
    world.PlaceRobot(3, {{0.3, -0.3}, 0});
    world.PlaceRobot(4, {{0.3, 0.0}, 0});
    world.PlaceRobot(5, {{0.3, 0.3}, 0});
  }
};

TEST(Fouls, TwoDefendersInTheGoalAreaWithTheBallIsAPenaltyKick) {
  Game g(true);
  ASSERT_EQ(g.referee.state(), PlayState::kPlay);
  const std::size_t seen = g.referee.events().size();
  g.Team0At({-0.60, 0.15}, {-0.60, -0.15}, {-0.2, 0.3});
  g.world.PlaceBall({-0.58, 0.0});
  const std::vector<Event> e = g.Until(seen, 5);
  ASSERT_FALSE(e.empty());
  EXPECT_EQ(e[0].kind, EventKind::kPenaltyKick);
  EXPECT_EQ(e[0].team, 1);  // for the attackers
  ASSERT_TRUE(g.referee.restart());
  EXPECT_EQ(*g.referee.restart(), (Restart{RestartKind::kPenaltyKick, 1}));
  // Placed by PlaceRestart: the ball on team 0's penalty mark.
  const FieldGeometry f;
  EXPECT_NEAR(g.world.ball().x, -(f.HalfLength() - f.penalty_mark), 1e-9);
}

TEST(Fouls, ThreeDefendersInThePenaltyAreaIsAFreeKickAfterCrowdTime) {
  Game g(true);
  const std::size_t seen = g.referee.events().size();
  g.Team0At({-0.60, 0.1}, {-0.45, -0.2}, {-0.45, 0.25});
  g.world.PlaceBall({0.0, 0.3});
  g.world.SetHeld(true);  // the robots stay where they are (the referee releases nothing in play)
  std::vector<Event> e = g.Until(seen, 40);  // 0.67 s: not yet
  EXPECT_TRUE(e.empty());
  e = g.Until(seen, 40);
  ASSERT_FALSE(e.empty());
  EXPECT_EQ(e[0].kind, EventKind::kFreeKick);
  EXPECT_EQ(e[0].team, 1);
}

TEST(Fouls, TheBallInAGoalAreaForGoalKickTimeIsAGoalKickForItsTeam) {
  Game g(true);
  const std::size_t seen = g.referee.events().size();
  g.Team0At({-0.2, -0.3}, {-0.2, 0.0}, {-0.2, 0.3});
  g.world.PlaceBall({0.60, 0.2});  // team 1's goal area, nobody near
  std::vector<Event> e = g.Until(seen, 170);
  EXPECT_TRUE(e.empty());
  e = g.Until(seen, 20);
  ASSERT_FALSE(e.empty());
  EXPECT_EQ(e[0].kind, EventKind::kGoalKick);
  EXPECT_EQ(e[0].team, 1);
  EXPECT_TRUE(FieldGeometry{}.InGoalArea(Side::kPosX, g.world.ball()));
}

TEST(Fouls, OffWithoutTheFlag) {
  Game g(false);
  const std::size_t seen = g.referee.events().size();
  g.Team0At({-0.60, 0.15}, {-0.60, -0.15}, {-0.45, 0.25});
  g.world.PlaceBall({-0.58, 0.0});
  g.world.SetHeld(true);
  EXPECT_TRUE(g.Until(seen, 240).empty());
}

}  // namespace
}  // namespace soty::sim
