// The referee on plain state (rules::PitchState, rules::Hands): no simulator, as the live host
// runs it on a vision feed.
#include <gtest/gtest.h>

#include <vector>

#include "soty/rules/referee.hpp"

namespace soty::rules {
namespace {

// Hands that only write down what they were asked to do.
struct Recorder final : Hands {
  std::vector<Vec2> balls;
  std::vector<std::pair<int, Pose>> robots;
  bool held = false;
  void PlaceBall(Vec2 p) override { balls.push_back(p); }
  void PlaceRobot(int k, const Pose& p) override { robots.push_back({k, p}); }
  void SetHeld(bool h) override { held = h; }
};

PitchState TwoRobots() {
  PitchState s;
  s.robots = {{{-0.3, 0.0}, 0.0}, {{0.3, 0.0}, 3.1}};
  s.slots = {{0, 0}, {1, 0}};
  return s;
}

TEST(RefereeOnPlainState, KicksOffHoldsThenCallsAGoalFromTheStateAlone) {
  RefereeDef d;
  d.placement_jitter = 0;
  d.heading_jitter = 0;
  PitchDef pitch;
  Referee referee(d, pitch, {Side::kNegX, Side::kPosX});
  Recorder hands;
  PitchState s = TwoRobots();
  referee.Update(s, hands);
  // The kick-off is placed through the hands: ball on the centre spot, both robots.
  ASSERT_EQ(hands.balls.size(), 1u);
  EXPECT_EQ(hands.balls[0], Vec2(0, 0));
  ASSERT_EQ(hands.robots.size(), 2u);
  EXPECT_LT(hands.robots[0].second.position.x, 0.0);  // R kicks off from its own half
  EXPECT_GT(hands.robots[1].second.position.x, 0.0);
  EXPECT_TRUE(hands.held);
  EXPECT_EQ(referee.state(), PlayState::kKickoff);
  // The source moves the robots as placed; after the pause play starts.
  s.robots = {hands.robots[0].second, hands.robots[1].second};
  const auto pause = std::llround(d.restart_pause / pitch.frame_period);
  for (std::int64_t f = 1; f <= pause; ++f) {
    s.frame = f;
    referee.Update(s, hands);
  }
  EXPECT_EQ(referee.state(), PlayState::kPlay);
  EXPECT_FALSE(hands.held);
  // The ball wholly past O's goal line inside the mouth: R scores, O kicks off next frame.
  s.frame = pause + 1;
  s.ball = {pitch.field.HalfLength() + pitch.ball_radius + 0.001, 0.0};
  referee.Update(s, hands);
  EXPECT_EQ(referee.score()[0], 1);
  ASSERT_FALSE(referee.events().empty());
  EXPECT_EQ(referee.events().back().kind, EventKind::kGoal);
  EXPECT_EQ(referee.events().back().frame, pause + 1);
  s.frame = pause + 2;
  referee.Update(s, hands);
  EXPECT_EQ(referee.events().back().kind, EventKind::kKickoff);
  EXPECT_EQ(referee.events().back().team, 1);
  EXPECT_EQ(hands.balls.size(), 2u);
}

TEST(RefereeOnPlainState, RefusesAStateWhoseSlotsDoNotMatchItsRobots) {
  Referee referee(RefereeDef{}, PitchDef{}, {Side::kNegX, Side::kPosX});
  Recorder hands;
  PitchState s = TwoRobots();
  s.slots.pop_back();
  EXPECT_ANY_THROW(referee.Update(s, hands));
}

}  // namespace
}  // namespace soty::rules
