// Issue 13: the rules' lengths follow the field and the goal, their running tolerances the
// camera's noise; on mirosot96 without noise they are the constants tuned there.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "soty/rules/readiness.hpp"
#include "soty/rules/teacher.hpp"

namespace soty::rules {
namespace {

TEST(Scale, MirosotIsTheTunedFieldAndVssIsLonger) {
  EXPECT_EQ(FieldLengthScale(FieldGeometry::Mirosot96()), 1.0);
  EXPECT_EQ(GoalWidthScale(FieldGeometry::Mirosot96()), 1.0);
  EXPECT_DOUBLE_EQ(FieldLengthScale(FieldGeometry::Vss3v3()), 1.50 / 1.30);
  EXPECT_EQ(GoalWidthScale(FieldGeometry::Vss3v3()), 1.0);
  EXPECT_DOUBLE_EQ(NoiseMargin(0.005), 3.0 * std::sqrt(2.0) * 0.005);
  EXPECT_EQ(NoiseMargin(0.0), 0.0);
}

// A frame where only the ball's distance to R's goal decides the block: O on the ball and
// heading at it, its line into R's mouth, R farther from the ball.
SituationVector BlockSituation(double ball_to_goal) {
  SituationVector v{};
  v[kThetaBO] = 0.2;
  v[kDBR] = 0.30;
  v[kDBO] = 0.05;
  v[kDBRG] = ball_to_goal;
  v[kDIRG] = 0.05;
  return v;
}

// The danger distances follow the goal mouth (a shot's range), not the field's length: scaled
// by the length they lost vss3v3 more goals (research/README.md section 4). So they are the same on
// mirosot96 and vss3v3 (both 0.40 m goals) and grow with a wider goal.
TEST(Scale, TheTeachersDangerDistanceFollowsTheGoalWidth) {
  const TeacherOptions o;
  Scene scene;  // only the ten variables count without check_readiness
  scene.ball = {0.3, 0.0};
  FieldGeometry wide = FieldGeometry::Mirosot96();
  wide.goal_width = 0.60;
  for (const FieldGeometry& f : {FieldGeometry::Mirosot96(), FieldGeometry::Vss3v3(), wide}) {
    const double limit = o.block_danger_distance * GoalWidthScale(f);
    EXPECT_EQ(JudgeFrame(f, Side::kNegX, scene, BlockSituation(limit - 0.005), LabelClass::kNone, o),
              LabelClass::kBlock) << f.name << " " << f.goal_width;
    EXPECT_EQ(JudgeFrame(f, Side::kNegX, scene, BlockSituation(limit + 0.005), LabelClass::kNone, o),
              LabelClass::kNone) << f.name << " " << f.goal_width;
  }
  // 0.65 m from the goal: beyond the 0.60 m of a 0.40 m goal, within the 0.90 m of a 0.60 m one.
  EXPECT_EQ(JudgeFrame(FieldGeometry::Vss3v3(), Side::kNegX, scene, BlockSituation(0.65),
                       LabelClass::kNone, o),
            LabelClass::kNone);
  EXPECT_EQ(JudgeFrame(wide, Side::kNegX, scene, BlockSituation(0.65), LabelClass::kNone, o),
            LabelClass::kBlock);
}

TEST(Scale, TheRunningMarginGrowsWithTheCameraNoiseOnly) {
  ReadinessParams p;
  EXPECT_EQ(p.EffectiveKeepMargin(), p.keep_margin);  // no noise: the constant
  p.position_noise = 0.005;                             // 5 mm: 0.021 m < 0.03 m
  EXPECT_EQ(p.EffectiveKeepMargin(), p.keep_margin);
  p.position_noise = 0.01;                              // 1 cm: 0.042 m
  EXPECT_DOUBLE_EQ(p.EffectiveKeepMargin(), NoiseMargin(0.01));
  // A running sweep with R 0.07 m upfield of a ball beside the goal (lined up: 0.84 rad off
  // the goal -> ball line): cut at 0 noise (0.03 + 0.03 m), kept at 1 cm (0.03 + 0.042 m).
  const FieldGeometry f = FieldGeometry::Mirosot96();
  const Vec2 ball{-0.5, 0.35}, robot{-0.43, 0.20};
  ASSERT_LT(SweepAngle(f, Side::kNegX, ball, robot), ReadinessParams{}.sweep_keep_angle);
  ReadinessParams quiet;
  EXPECT_FALSE(SweepReady(f, Side::kNegX, ball, robot, true, quiet));
  EXPECT_TRUE(SweepReady(f, Side::kNegX, ball, robot, true, p));
  std::string why;
  EXPECT_TRUE(p.IsValid(&why)) << why;
  p.position_noise = -0.001;
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_NE(why.find("position_noise"), std::string::npos);
}

TEST(Scale, TheBlockPointsDistanceFollowsTheGoalWidth) {
  FieldGeometry wide = FieldGeometry::Mirosot96();
  wide.goal_width = 0.60;
  const BlockPointParams p;
  const RobotBody body;
  // R at the goal centre, the ball far out: the point sits at the minimum distance out.
  for (const FieldGeometry& f : {FieldGeometry::Mirosot96(), wide}) {
    const Vec2 g = f.GoalCentre(Side::kNegX);
    const Vec2 point = BlockPoint(f, Side::kNegX, {0.0, 0.0}, {0.0, 0.0}, g + Vec2{0.05, 0.0},
                                  0.02135, body, p);
    EXPECT_NEAR(Distance(point, g), p.distance * GoalWidthScale(f), 1e-9) << f.goal_width;
  }
}

}  // namespace
}  // namespace soty::rules

namespace soty::rules {
namespace {

// The still speed follows the camera's noise beyond the tuned 2 mm: a standing O whose
// velocity estimate is camera noise (0.08 m/s, pointing away from the ball) faces the ball,
// and theta_BO is its heading's angle (0), not the noise's (pi).
TEST(Scale, TheStillSpeedFollowsTheCameraNoise) {
  const SituationParams tuned;
  EXPECT_EQ(NoiseAwareSituation(tuned, 0.0).still_speed, tuned.still_speed);
  EXPECT_EQ(NoiseAwareSituation(tuned, kTunedPositionNoise).still_speed, tuned.still_speed);
  EXPECT_DOUBLE_EQ(NoiseAwareSituation(tuned, 0.005).still_speed,
                   NoiseMargin(0.003) / tuned.velocity_window);
  Scene scene;
  scene.ball = {0.0, 0.0};
  scene.home.position = {-0.3, 0.0};
  scene.has_opponent = true;
  scene.opponent.position = {0.1, 0.0};
  scene.opponent.heading = std::numbers::pi;  // facing the ball
  scene.opponent_velocity = {0.08, 0.0};      // "moving" away from it: noise
  const FieldGeometry field = FieldGeometry::Mirosot96();
  EXPECT_NEAR(ComputeSituation(field, Side::kNegX, scene, tuned)[kThetaBO], std::numbers::pi,
              1e-9);
  EXPECT_NEAR(ComputeSituation(field, Side::kNegX, scene, NoiseAwareSituation(tuned, 0.005))
                  [kThetaBO],
              0.0, 1e-9);
}

// The anti-chattering hold was tuned as 6 decisions at 60 Hz (0.1 s): the same time in
// whole decisions whatever the host's loop rate, and unchanged at 60 Hz.
TEST(Scale, TheHoldFollowsTheHostsLoopRate) {
  EXPECT_EQ(DecisionPeriod(1.0 / 60.0, 0.0, false), 1.0 / 60.0);
  EXPECT_EQ(DecisionPeriod(1.0 / 60.0, 0.15, false), 1.0 / 60.0);  // decides every frame
  EXPECT_EQ(DecisionPeriod(1.0 / 60.0, 0.15, true), 0.15);         // only on camera frames
  EXPECT_EQ(DecisionPeriod(1.0 / 60.0, 0.0, true), 1.0 / 60.0);    // ideal camera
  EXPECT_EQ(DecisionsFor(6, kTunedDecisionPeriod), 6);
  EXPECT_EQ(DecisionsFor(6, 1.0 / 60.0), 6);
  EXPECT_EQ(DecisionsFor(6, 0.15), 1);  // the paper's camera: 0.15 s >= 0.1 s
  EXPECT_EQ(DecisionsFor(6, 0.05), 2);  // 20 Hz: 0.1 s
  EXPECT_EQ(DecisionsFor(6, 0.04), 3);  // 25 Hz: 0.12 s, never shorter than tuned
  EXPECT_EQ(DecisionsFor(54, 0.15), 6);
  EXPECT_EQ(DecisionsFor(0, 0.15), 0);
  EXPECT_EQ(DecisionsFor(1, 0.15), 1);
}

}  // namespace
}  // namespace soty::rules
