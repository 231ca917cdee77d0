// The sweep from beside the ball (ReadinessParams::sweep_side_angle, docs/edge.md 14): off by
// default (SweepReady as it always was); when set, R may sweep from beside the ball, within a
// reach, when its run through the ball does not head into its own goal mouth.
#include <gtest/gtest.h>

#include <numbers>

#include "soty/core/hash.hpp"
#include "soty/rules/readiness.hpp"

namespace soty::rules {
namespace {

ReadinessParams Side18() {
  ReadinessParams p;
  p.sweep_side_angle = 1.8;
  return p;
}

TEST(SweepSide, OffByDefaultKeepsTheReadiness) {
  const FieldGeometry f = FieldGeometry::Mirosot96();
  const ReadinessParams off;
  EXPECT_FALSE(off.SweepSideOn());
  // R beside the ball: R -> B = (0.05, -0.2) is 1.65 rad off G_R -> B (> 0.8 and > 1.1 rad).
  const Vec2 ball{-0.35, 0.10}, robot{-0.40, 0.30};
  EXPECT_NEAR(SweepAngle(f, Side::kNegX, ball, robot), 1.647, 1e-3);
  EXPECT_FALSE(SweepFromSide(f, Side::kNegX, ball, robot, false, off));
  EXPECT_FALSE(SweepFromSide(f, Side::kNegX, ball, robot, true, off));
  EXPECT_FALSE(SweepReady(f, Side::kNegX, ball, robot, false, off));
  EXPECT_FALSE(SweepReady(f, Side::kNegX, ball, robot, true, off));
  // Lined up behind the ball: ready either way.
  EXPECT_TRUE(SweepReady(f, Side::kNegX, ball, {-0.50, 0.05}, false, off));
  EXPECT_TRUE(SweepReady(f, Side::kNegX, ball, {-0.50, 0.05}, false, Side18()));
}

TEST(SweepSide, FromBesideTheBallWithinTheAngleAndTheReach) {
  const FieldGeometry f = FieldGeometry::Mirosot96();
  const ReadinessParams p = Side18();
  const Vec2 ball{-0.35, 0.10};
  EXPECT_TRUE(SweepFromSide(f, Side::kNegX, ball, {-0.40, 0.30}, false, p));
  EXPECT_TRUE(SweepReady(f, Side::kNegX, ball, {-0.40, 0.30}, false, p));
  // 0.36 m off: beyond the 0.30 m reach (and its 0.03 m keep margin).
  EXPECT_FALSE(SweepFromSide(f, Side::kNegX, ball, {-0.44, 0.45}, true, p));
  // 2.04 rad off (R -> B = (-0.03, -0.2)): beyond 1.8 rad to start, within 2.1 rad running.
  const Vec2 goalwards{-0.32, 0.30};
  EXPECT_NEAR(SweepAngle(f, Side::kNegX, ball, goalwards), 2.04, 0.01);
  EXPECT_FALSE(SweepFromSide(f, Side::kNegX, ball, goalwards, false, p));
  EXPECT_TRUE(SweepFromSide(f, Side::kNegX, ball, goalwards, true, p));
}

TEST(SweepSide, NeverRunsTheBallIntoTheOwnMouth) {
  const FieldGeometry f = FieldGeometry::Mirosot96();
  ReadinessParams p;
  p.sweep_side_angle = std::numbers::pi;  // the mouth alone decides
  const Vec2 ball{-0.45, 0.25};
  // R -> B = (-0.05, -0.1): the ray meets the goal line x = -0.65 at y = -0.15, in the mouth.
  EXPECT_FALSE(SweepFromSide(f, Side::kNegX, ball, {-0.40, 0.35}, false, p));
  EXPECT_FALSE(SweepReady(f, Side::kNegX, ball, {-0.40, 0.35}, true, p));
  // R -> B = (-0.02, -0.1): at y = -0.75 on the goal line's extension, wide of the mouth.
  EXPECT_TRUE(SweepFromSide(f, Side::kNegX, ball, {-0.43, 0.35}, false, p));
  // Along the goal line and upfield: never at the mouth.
  EXPECT_TRUE(SweepFromSide(f, Side::kNegX, ball, {-0.45, 0.45}, false, p));
  EXPECT_TRUE(SweepFromSide(f, Side::kNegX, ball, {-0.50, 0.45}, false, p));
  // The margin widens the mouth: 0.20 + 0.60 takes in y = -0.75 too.
  p.sweep_side_mouth_margin = 0.60;
  EXPECT_FALSE(SweepFromSide(f, Side::kNegX, ball, {-0.43, 0.35}, false, p));
}

TEST(SweepSide, MirroredForTheTeamDefendingPlusX) {
  const FieldGeometry f = FieldGeometry::Mirosot96();
  ReadinessParams p;
  p.sweep_side_angle = std::numbers::pi;
  const Vec2 ball{0.45, -0.25};
  EXPECT_FALSE(SweepFromSide(f, Side::kPosX, ball, {0.40, -0.35}, false, p));
  EXPECT_TRUE(SweepFromSide(f, Side::kPosX, ball, {0.43, -0.35}, false, p));
  EXPECT_TRUE(SweepFromSide(f, Side::kPosX, {0.35, -0.10}, {0.40, -0.30}, false, Side18()));
}

TEST(SweepSide, HashedOnlyWhenSet) {
  auto hash = [](const ReadinessParams& p) {
    Hasher h;
    p.Hash(h);
    return h.value();
  };
  const ReadinessParams off;
  ReadinessParams off_other_reach;
  off_other_reach.sweep_side_reach = 0.5;  // not used while off: the old UUIDs stay
  EXPECT_EQ(hash(off), hash(off_other_reach));
  ReadinessParams on = Side18();
  EXPECT_NE(hash(off), hash(on));
  ReadinessParams on_other_reach = on;
  on_other_reach.sweep_side_reach = 0.5;
  EXPECT_NE(hash(on), hash(on_other_reach));
  EXPECT_TRUE(on.IsValid(nullptr));
  ReadinessParams bad = on;
  bad.sweep_side_angle = -0.1;
  EXPECT_FALSE(bad.IsValid(nullptr));
  bad = on;
  bad.sweep_side_for_block = 0.5;
  EXPECT_FALSE(bad.IsValid(nullptr));
}

}  // namespace
}  // namespace soty::rules
