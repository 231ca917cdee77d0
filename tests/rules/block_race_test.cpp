// The race to the block point (BlockPointParams::acceleration, docs/edge.md section 10): off by
// default (the point and the readiness as they always were); when set, the point is the one
// nearest the ball that R reaches first by a clear straight way, and R may block from beside
// the ball when it wins that race.
#include <gtest/gtest.h>

#include <cmath>

#include "soty/rules/readiness.hpp"

namespace soty::rules {
namespace {

constexpr double kBall = 0.02135;  // metres, the default ball's radius

TEST(BlockRace, RunTimeRampsThenHoldsTheSpeed) {
  // 0.6 m/s at 1.25 m/s^2: the ramp covers 0.144 m in 0.48 s.
  EXPECT_NEAR(RunTime(0.144, 0.6, 1.25), 0.48, 1e-9);
  EXPECT_NEAR(RunTime(0.05, 0.6, 1.25), std::sqrt(2.0 * 0.05 / 1.25), 1e-12);
  EXPECT_NEAR(RunTime(0.444, 0.6, 1.25), 0.48 + 0.5, 1e-9);
}

TEST(BlockRace, OffByDefaultKeepsThePointAndTheReadiness) {
  const FieldGeometry f = FieldGeometry::Vss3v3();
  const Vec2 g = f.GoalCentre(Side::kNegX);
  const Vec2 ball = g + Vec2{0.60, 0.0};
  const Vec2 robot = g + Vec2{0.55, 0.10};  // beside the ball, not goal-side
  const BlockPointParams off;
  BlockPointParams on;
  on.acceleration = 1.25;
  on.turn_time = 0.0;
  const RobotBody body{0.075, 0.0425, 0.45, 0.6};
  const RobotBody old_body{0.075, 0.0425, 0.45};
  const Vec2 v{-0.43, 0.0};  // a dribble towards the goal
  // Without the race the top speed is not used: the same point with or without it.
  const Vec2 p_off = BlockPoint(f, Side::kNegX, ball, v, robot, kBall, body, off);
  EXPECT_EQ(p_off, BlockPoint(f, Side::kNegX, ball, v, robot, kBall, old_body, off));
  const ReadinessParams ready;
  EXPECT_FALSE(BlockReachFirst(f, Side::kNegX, ball, v, robot, p_off, body, off, false, ready));
  // Not goal-side: today's readiness refuses the block.
  EXPECT_FALSE(BlockReady(f, Side::kNegX, ball, robot, p_off, false, ready));

  // With the race the point moves out to where R gets before the dribble, and R may block.
  const Vec2 p_on = BlockPoint(f, Side::kNegX, ball, v, robot, kBall, body, on);
  EXPECT_GT(Distance(p_on, g), Distance(p_off, g) + 0.05);
  EXPECT_TRUE(BlockReachFirst(f, Side::kNegX, ball, v, robot, p_on, body, on, false, ready));
  const double robot_time = RunTime(Distance(robot, p_on), 0.6, 1.25) + on.turn_time;
  EXPECT_LE(robot_time, Distance(ball, p_on) / 0.45 + 1e-12);
  EXPECT_NEAR(p_on.y, 0.0, 1e-9);  // on the ball's line to the goal centre
}

TEST(BlockRace, RUpfieldOfTheBallNeverWinsThroughIt) {
  const FieldGeometry f = FieldGeometry::Vss3v3();
  const Vec2 g = f.GoalCentre(Side::kNegX);
  const Vec2 ball = g + Vec2{0.45, 0.0};
  const Vec2 robot = g + Vec2{0.60, 0.0};  // straight behind the ball, as seen from the goal
  BlockPointParams on;
  on.acceleration = 1000.0;  // however fast R speeds up
  on.turn_time = 0.0;
  const RobotBody body{0.075, 0.0425, 0.45, 0.6};
  const Vec2 v{0.0, 0.0};
  const Vec2 p = BlockPoint(f, Side::kNegX, ball, v, robot, kBall, body, on);
  EXPECT_FALSE(BlockReachFirst(f, Side::kNegX, ball, v, robot, p, body, on, false, {}));
}

TEST(BlockRace, ASlowRobotLosesTheRace) {
  const FieldGeometry f = FieldGeometry::Vss3v3();
  const Vec2 g = f.GoalCentre(Side::kNegX);
  const Vec2 ball = g + Vec2{0.45, 0.0};
  const Vec2 robot = g + Vec2{0.30, 0.25};
  BlockPointParams on;
  on.acceleration = 0.2;  // a long ramp: the dribble gets there first everywhere
  const RobotBody body{0.075, 0.0425, 0.45, 0.6};
  const Vec2 v{-0.43, 0.0};
  const Vec2 p = BlockPoint(f, Side::kNegX, ball, v, robot, kBall, body, on);
  EXPECT_FALSE(BlockReachFirst(f, Side::kNegX, ball, v, robot, p, body, on, false, {}));
  std::string why;
  on.acceleration = -1.0;
  EXPECT_FALSE(on.IsValid(&why));
  EXPECT_NE(why.find("acceleration"), std::string::npos);
}

}  // namespace
}  // namespace soty::rules
