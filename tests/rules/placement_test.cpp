// Every restart's placement (rules::PlaceRestart): one on one as before, three a side legal.
#include "soty/rules/placement.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "soty/core/error.hpp"

namespace soty::rules {
namespace {

constexpr std::array<Side, 2> kSides{Side::kNegX, Side::kPosX};

std::vector<RobotSlot> Slots(int k) {
  std::vector<RobotSlot> s;
  for (int t = 0; t < 2; ++t)
    for (int i = 0; i < k; ++i) s.push_back({t, i});
  return s;
}

TEST(PlaceRestart, OneOnOneIsTheOriginalPlacement) {
  const FieldGeometry f;
  const PlacementGeometry g;
  const Placement k = PlaceRestart(f, kSides, Slots(1), {RestartKind::kKickoff, 1}, {}, g);
  EXPECT_EQ(k.ball, (Vec2{0, 0}));
  // R (team 0, -x) waits outside the centre circle, O kicks off 0.09 m behind the ball.
  EXPECT_DOUBLE_EQ(k.robots[0].position.x, -(f.centre_circle_radius + 0.75 * g.robot_size));
  EXPECT_DOUBLE_EQ(k.robots[1].position.x, g.kickoff_distance);
  EXPECT_DOUBLE_EQ(k.robots[0].heading, 0.0);
  EXPECT_DOUBLE_EQ(std::abs(k.robots[1].heading), std::numbers::pi);
  const Placement b = PlaceRestart(f, kSides, Slots(1), {RestartKind::kFreeBall, -1}, {0.3, 0.3}, g);
  EXPECT_EQ(b.ball, (Vec2{0.25 * f.length, 0.25 * f.width}));
  EXPECT_DOUBLE_EQ(b.robots[0].position.x, b.ball.x - g.free_ball_distance);
  EXPECT_DOUBLE_EQ(b.robots[1].position.x, b.ball.x + g.free_ball_distance);
}

class ThreeASide : public ::testing::TestWithParam<std::string> {};

TEST_P(ThreeASide, EveryRestartIsLegalAndCallsNoFoulAtOnce) {
  const FieldGeometry f = *FieldGeometry::FromName(GetParam());
  PlacementGeometry g;
  const std::vector<RobotSlot> slots = Slots(3);
  const std::vector<Restart> restarts = {
      {RestartKind::kKickoff, 0},     {RestartKind::kKickoff, 1},     {RestartKind::kPenaltyKick, 0},
      {RestartKind::kPenaltyKick, 1}, {RestartKind::kFreeKick, 0},    {RestartKind::kFreeKick, 1},
      {RestartKind::kGoalKick, 0},    {RestartKind::kGoalKick, 1},    {RestartKind::kFreeBall, -1}};
  for (const Restart& r : restarts)
    for (const Vec2 where : {Vec2{0.4, 0.3}, Vec2{-0.4, -0.3}, Vec2{0.1, -0.2}}) {
      const Placement p = PlaceRestart(f, kSides, slots, r, where, g);
      const std::string what = "kind " + std::to_string(static_cast<int>(r.kind)) + " team " +
                               std::to_string(r.team);
      ASSERT_EQ(p.robots.size(), 6u) << what;
      EXPECT_TRUE(f.InPlayingArea(p.ball)) << what;
      std::array<int, 2> in_goal_area{}, in_penalty_area{};
      for (std::size_t i = 0; i < p.robots.size(); ++i) {
        const Vec2 q = p.robots[i].position;
        const int team = slots[i].team;
        EXPECT_TRUE(f.InPlayingArea(q)) << what << " robot " << i;
        // Clear of the ball and of each other.
        EXPECT_GT(Distance(q, p.ball), 0.5 * std::numbers::sqrt2 * g.robot_size + 0.02135)
            << what << " robot " << i;
        for (std::size_t j = 0; j < i; ++j)
          EXPECT_GT(Distance(q, p.robots[j].position), std::numbers::sqrt2 * g.robot_size)
              << what << " robots " << j << ", " << i;
        in_goal_area[team] += f.InGoalArea(kSides[team], q);
        in_penalty_area[team] += f.InPenaltyArea(kSides[team], q);
      }
      for (int t = 0; t < 2; ++t) {
        EXPECT_LE(in_goal_area[t], 1) << what << " team " << t;
        EXPECT_LE(in_penalty_area[t], 2) << what << " team " << t;
      }
      // The goal-keeper slot (id 2) is in its goal area except when it takes a goal kick.
      for (int t = 0; t < 2; ++t)
        EXPECT_TRUE(f.InGoalArea(kSides[t], p.robots[static_cast<std::size_t>(3 * t + 2)].position))
            << what << " team " << t;
      const double own0 = Sign(kSides[r.team >= 0 ? r.team : 0]);
      switch (r.kind) {
        case RestartKind::kKickoff:
          EXPECT_EQ(p.ball, (Vec2{0, 0}));
          EXPECT_NEAR(Distance(p.robots[static_cast<std::size_t>(3 * r.team)].position, p.ball),
                      g.kickoff_distance, 1e-12);
          break;
        case RestartKind::kPenaltyKick:  // at the defenders' penalty mark
          EXPECT_NEAR(std::abs(p.ball.x), f.HalfLength() - f.penalty_mark, 1e-12);
          EXPECT_LT(p.ball.x * own0, 0.0) << what;
          break;
        case RestartKind::kFreeKick:
          EXPECT_LT(p.ball.x * own0, 0.0) << what;
          EXPECT_FALSE(f.InPenaltyArea(Opposite(kSides[r.team]), p.ball)) << what;
          break;
        case RestartKind::kGoalKick:
          EXPECT_TRUE(f.InGoalArea(kSides[r.team], p.ball)) << what;
          break;
        case RestartKind::kFreeBall:
          EXPECT_EQ(p.ball, NearestFreeBallSpot(f, where));
          break;
      }
    }
  EXPECT_THROW(PlaceRestart(f, kSides, slots, {RestartKind::kPenaltyKick, -1}, {}, g), UsageError);
}

// The two teams are placed alike: a free ball at the mirrored spot (x -> -x) puts each robot
// of one team at the mirror image of where the same robot of the other team stood. Before
// 2026-12-24 team 0's supporter went 0.2 m across from the ball and team 1's 0.35 m wherever
// the ball was, so three a side the teams were placed differently (docs/team.md "A level
// control").
TEST_P(ThreeASide, FreeBallsPlaceTheTwoTeamsAlike) {
  const FieldGeometry f = *FieldGeometry::FromName(GetParam());
  const PlacementGeometry g;
  const std::vector<RobotSlot> slots = Slots(3);
  for (const Vec2 where : {Vec2{0.4, 0.3}, Vec2{-0.4, -0.3}, Vec2{0.3, -0.2}, Vec2{-0.2, 0.25}}) {
    const Placement a = PlaceRestart(f, kSides, slots, {RestartKind::kFreeBall, -1}, where, g);
    const Placement b =
        PlaceRestart(f, kSides, slots, {RestartKind::kFreeBall, -1}, {-where.x, where.y}, g);
    ASSERT_EQ(b.ball, (Vec2{-a.ball.x, a.ball.y}));
    for (std::size_t i = 0; i < 6; ++i) {
      const std::size_t j = (i + 3) % 6;  // the same slot of the other team
      EXPECT_NEAR(b.robots[j].position.x, -a.robots[i].position.x, 1e-12) << i;
      EXPECT_NEAR(b.robots[j].position.y, a.robots[i].position.y, 1e-12) << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Presets, ThreeASide, ::testing::Values("mirosot96", "vss3v3"));

TEST(FieldGeometry, AreasOfThePresets) {
  const FieldGeometry m = FieldGeometry::Mirosot96(), v = FieldGeometry::Vss3v3();
  std::string why;
  EXPECT_TRUE(m.IsValid(&why)) << why;
  EXPECT_TRUE(v.IsValid(&why)) << why;
  EXPECT_TRUE(m.InGoalArea(Side::kNegX, {-0.60, 0.2}));
  EXPECT_FALSE(m.InGoalArea(Side::kNegX, {-0.60, 0.3}));
  EXPECT_FALSE(m.InGoalArea(Side::kPosX, {-0.60, 0.2}));
  EXPECT_TRUE(m.InGoalArea(Side::kPosX, {0.70, 0.1}));  // in the goal box
  EXPECT_TRUE(m.InPenaltyArea(Side::kNegX, {-0.40, 0.3}));
  EXPECT_FALSE(m.InPenaltyArea(Side::kNegX, {-0.30, 0.3}));
  EXPECT_TRUE(v.InGoalArea(Side::kNegX, {-0.65, 0.3}));
  EXPECT_FALSE(m.InGoalArea(Side::kNegX, {-0.65 + 0.2, 0.0}));
  FieldGeometry bad = m;
  bad.goal_area_depth = 0.5;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("goal_area_depth"), std::string::npos);
  // A field with the preset's areas hashes as before the areas existed; other areas differ.
  Hasher a, b;
  m.Hash(a);
  bad = m;
  bad.penalty_mark = 0.3;
  bad.Hash(b);
  EXPECT_NE(a.value(), b.value());
}

}  // namespace
}  // namespace soty::rules
