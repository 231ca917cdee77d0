// The six actions on hand-worked positions (mirosot96: 1.30 x 0.90 m, goal mouth 0.40 m, so the
// goal lines lie at x = +-0.65 and the posts at y = +-0.20).
#include "soty/agent/actions.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "agent_test_util.hpp"

namespace soty::agent {
namespace {

constexpr double kTol = 1e-9;

using test::Config;
using test::World;

void ExpectNear(Vec2 a, Vec2 b, double tol = kTol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
}

// --- shoot --------------------------------------------------------------------------------

TEST(Shoot, GeometryAnglesOnAHandWorkedPosition) {
  // Ball at the centre, robot 0.2 m behind it: theta_b = 0; narrowed posts at y = +-0.16
  // seen from the ball at (0.65, +-0.16): theta = atan2(+-0.16, 0.65).
  const AgentConfig c = Config();
  const ShootGeometry g = ComputeShootGeometry(c, {-0.2, 0.0}, {0.0, 0.0}, 0.04);
  EXPECT_NEAR(g.theta_b, 0.0, kTol);
  EXPECT_NEAR(g.theta_l, std::atan2(-0.16, 0.65), kTol);
  EXPECT_NEAR(g.theta_h, std::atan2(0.16, 0.65), kTol);
  EXPECT_NEAR(g.distance, 0.2, kTol);
  EXPECT_TRUE(g.ball_before_goal_line);
}

TEST(Shoot, FeasibleWhenBallBetweenRobotAndGoalMouth) {
  const AgentConfig c = Config();
  EXPECT_TRUE(ShootFeasible(c, World({-0.2, 0.0}, {0.0, 0.0})));
  EXPECT_TRUE(ShootFeasible(c, World({0.2, 0.1}, {0.4, 0.05})));  // nearer the goal
}

TEST(Shoot, NotFeasibleWithRobotInFrontOfTheBall) {
  const AgentConfig c = Config();
  EXPECT_FALSE(ShootFeasible(c, World({0.2, 0.0}, {0.0, 0.0})));
}

TEST(Shoot, NotFeasibleWhenTheLineMissesTheMouth) {
  const AgentConfig c = Config();
  // Robot -> ball direction (1, -1) from the ball at the origin reaches x = 0.65 at y = -0.65.
  EXPECT_FALSE(ShootFeasible(c, World({-0.2, 0.2}, {0.0, 0.0})));
}

TEST(Shoot, BoundaryAtTheNarrowedPost) {
  const AgentConfig c = Config();
  // The line through the narrowed post (0.65, 0.16) and the ball (0, 0) passes the robot's
  // x = -0.3 at y = -0.3 * 0.16 / 0.65 = -0.073846. Just inside and just outside:
  EXPECT_TRUE(ShootFeasible(c, World({-0.3, -0.070}, {0.0, 0.0})));
  EXPECT_FALSE(ShootFeasible(c, World({-0.3, -0.078}, {0.0, 0.0})));
  // While shooting, the keep margin (0 m: the real posts at +-0.20, boundary y = -0.0923)
  // still accepts the second position.
  EXPECT_TRUE(ShootFeasible(c, World({-0.3, -0.078}, {0.0, 0.0}), /*keep=*/true));
  EXPECT_FALSE(ShootFeasible(c, World({-0.3, -0.095}, {0.0, 0.0}), /*keep=*/true));
}

TEST(Shoot, NotFeasibleFromTooFarOrWithTheBallInTheGoal) {
  const AgentConfig c = Config();
  EXPECT_FALSE(ShootFeasible(c, World({-0.45, 0.0}, {0.0, 0.0})));  // 0.45 m > 0.40 m
  EXPECT_FALSE(ShootFeasible(c, World({0.5, 0.0}, {0.7, 0.0})));    // ball behind the line
}

TEST(Shoot, MirroredForTheAgentDefendingPlusX) {
  const AgentConfig c = Config(Side::kPosX);
  EXPECT_TRUE(ShootFeasible(c, World({0.2, 0.0}, {0.0, 0.0})));
  EXPECT_FALSE(ShootFeasible(c, World({-0.2, 0.0}, {0.0, 0.0})));
  ExpectNear(ShootTarget(c, World({0.2, 0.0}, {0.0, 0.0})), {-0.70, 0.0});
}

TEST(Shoot, TargetDrivesThroughTheBallPastTheGoalLine) {
  const AgentConfig c = Config();
  // Along the robot -> ball line, shoot_overshoot = 0.05 m past x = 0.65.
  ExpectNear(ShootTarget(c, World({-0.2, 0.0}, {0.0, 0.0})), {0.70, 0.0});
  // Line (0.2, 0.02) per 0.2 in x from (-0.2, -0.02): at x = 0.70, y = -0.02 + 0.9 * 0.1.
  ExpectNear(ShootTarget(c, World({-0.2, -0.02}, {0.0, 0.0})), {0.70, 0.07});
  const auto cmd = ActionCommand(ActionId::kShoot, c, World({-0.2, 0.0}, {0.0, 0.0}));
  EXPECT_EQ(cmd.velocity_level, 7);
  EXPECT_FALSE(cmd.backwards);
  EXPECT_FALSE(cmd.avoid_obstacles);
}

// --- intercept_ball ------------------------------------------------------------------------

TEST(Intercept, StillBall) {
  const auto s = SolveIntercept({0.3, 0.4}, {0.0, 0.0}, {0.0, 0.0}, 0.5);
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->time, 1.0, kTol);  // |D| = 0.5 m at 0.5 m/s
  ExpectNear(s->point, {0.3, 0.4});
}

TEST(Intercept, BallComingTowardsTheRobot) {
  // D = (0.5, 0), v = (-0.4, 0), s = 0.6: (0.16 - 0.36) t^2 - 0.4 t + 0.25 = 0,
  // t = (-0.4 + sqrt(0.16 + 0.2)) / 0.4 = 0.5 s; the ball is then at x = 0.3.
  const auto s = SolveIntercept({0.5, 0.0}, {-0.4, 0.0}, {0.0, 0.0}, 0.6);
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->time, 0.5, kTol);
  ExpectNear(s->point, {0.3, 0.0});
}

TEST(Intercept, BallRunningAwaySlowerThanTheRobot) {
  // D = (0.2, 0), v = (0.3, 0), s = 0.6: -0.27 t^2 + 0.12 t + 0.04 = 0,
  // t = (0.12 + sqrt(0.0144 + 0.0432)) / 0.54 = 2/3 s; the ball is then at x = 0.4.
  const auto s = SolveIntercept({0.2, 0.0}, {0.3, 0.0}, {0.0, 0.0}, 0.6);
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->time, 2.0 / 3.0, kTol);
  ExpectNear(s->point, {0.4, 0.0});
}

TEST(Intercept, BallRunningAwayFasterHasNoSolution) {
  EXPECT_FALSE(SolveIntercept({0.2, 0.0}, {0.8, 0.0}, {0.0, 0.0}, 0.6));
}

TEST(Intercept, FastBallPassingByTakesTheFirstMeeting) {
  // D = (1, 0.1), v = (-1, 0), s = 0.5: 0.75 t^2 - 2 t + 1.01 = 0 has the roots
  // (2 -+ sqrt(0.97)) / 1.5 = 0.676741 and 1.989926 s; the first comes first along the path.
  const auto s = SolveIntercept({1.0, 0.1}, {-1.0, 0.0}, {0.0, 0.0}, 0.5);
  ASSERT_TRUE(s);
  const double t = (2.0 - std::sqrt(0.97)) / 1.5;
  EXPECT_NEAR(s->time, t, 1e-12);
  ExpectNear(s->point, {1.0 - t, 0.1});
  EXPECT_NEAR(s->point.Norm(), 0.5 * s->time, 1e-12);  // the robot gets there at speed s
}

TEST(Intercept, FastBallPassingTooFarHasNoRealRoot) {
  // 0.96 t^2 - 2 t + 1.25 = 0: discriminant 4 - 4.8 < 0.
  EXPECT_FALSE(SolveIntercept({1.0, 0.5}, {-1.0, 0.0}, {0.0, 0.0}, 0.2));
}

TEST(Intercept, EqualSpeedsLeaveTheLinearEquation) {
  // s == |v_b| = 0.4, D = (0.5, 0), v = (-0.4, 0): -0.4 t + 0.25 = 0, t = 0.625 s.
  const auto s = SolveIntercept({0.5, 0.0}, {-0.4, 0.0}, {0.0, 0.0}, 0.4);
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->time, 0.625, kTol);
  ExpectNear(s->point, {0.25, 0.0});
  // Moving away at the robot's own speed: never caught.
  EXPECT_FALSE(SolveIntercept({0.5, 0.0}, {0.4, 0.0}, {0.0, 0.0}, 0.4));
}

TEST(Intercept, TargetIsTheMeetingPointOrTheClippedPrediction) {
  const AgentConfig c = Config();
  const double s = InterceptSpeed(c);  // 0.6 m/s * 7/7 * 0.75 = 0.45 m/s
  EXPECT_NEAR(s, 0.45, kTol);
  const Scene towards = World({-0.3, 0.0}, {0.3, 0.0}, {-0.3, 0.0});
  const auto sol = SolveIntercept(towards.ball, towards.ball_velocity, towards.home.position, s);
  ASSERT_TRUE(sol);
  ExpectNear(InterceptTarget(c, towards), sol->point);
  // A fast ball running away: the prediction at the 1.5 s horizon, x = 0 + 0.9 * 1.5 = 1.35,
  // clipped to the field (0.65 - ball radius).
  const Scene away = World({-0.3, 0.0}, {0.0, 0.0}, {0.9, 0.0});
  ExpectNear(InterceptTarget(c, away), {0.65 - c.ball_radius, 0.0});
}

TEST(Intercept, PushesForwardOnlyFromTheGoalSide) {
  const AgentConfig c = Config();
  EXPECT_TRUE(InterceptPushesForward(c, World({-0.3, 0.0}, {0.0, 0.0}), 0.7));
  EXPECT_FALSE(InterceptPushesForward(c, World({0.3, 0.0}, {0.0, 0.0}), 0.7));
  // Way (0.3, -0.3): 45 degrees = 0.785 rad, outside a 0.7 rad cone, inside a 0.9 rad one.
  EXPECT_FALSE(InterceptPushesForward(c, World({-0.3, 0.3}, {0.0, 0.0}), 0.7));
  EXPECT_TRUE(InterceptPushesForward(c, World({-0.3, 0.3}, {0.0, 0.0}), 0.9));
  // Mirrored: defending +x, the goal side is +x.
  EXPECT_TRUE(InterceptPushesForward(Config(Side::kPosX), World({0.3, 0.0}, {0.0, 0.0}), 0.7));
}

TEST(Intercept, CommandRunsThroughTheMeetingPoint) {
  const AgentConfig c = Config();
  const auto cmd = ActionCommand(ActionId::kInterceptBall, c, World({-0.3, 0.0}, {0.0, 0.0}));
  ExpectNear(cmd.destination, {0.08, 0.0});  // the still ball at 0, plus intercept_through
  EXPECT_EQ(cmd.velocity_level, 7);
  EXPECT_FALSE(cmd.avoid_obstacles);
}

// --- position_to_shoot ---------------------------------------------------------------------

TEST(PositionToShoot, BehindTheBallOnTheGoalLine) {
  const AgentConfig c = Config();
  ExpectNear(PositionToShootTarget(c, World({-0.4, 0.3}, {0.0, 0.0})), {-0.10, 0.0});
  // Ball at (0.3, 0.2): from the goal centre (0.65, 0) through it, u = (-0.35, 0.2) / 0.403113;
  // 0.10 m further: (0.3 - 0.086824, 0.2 + 0.049614).
  const double n = std::hypot(0.35, 0.2);
  ExpectNear(PositionToShootTarget(c, World({-0.4, 0.3}, {0.3, 0.2})),
             {0.3 - 0.1 * 0.35 / n, 0.2 + 0.1 * 0.2 / n});
  // Mirrored.
  ExpectNear(PositionToShootTarget(Config(Side::kPosX), World({0.4, 0.3}, {0.0, 0.0})),
             {0.10, 0.0});
}

TEST(PositionToShoot, ReachingTheTargetMakesTheShootConditionTrue) {
  const AgentConfig c = Config();
  for (const Vec2 ball : {Vec2{0.0, 0.0}, Vec2{0.3, 0.2}, Vec2{-0.4, -0.3}, Vec2{0.5, -0.1}}) {
    const Vec2 target = PositionToShootTarget(c, World({-0.5, 0.0}, ball));
    EXPECT_TRUE(ShootFeasible(c, World(target, ball))) << ball.x << " " << ball.y;
  }
}

TEST(PositionToShoot, LeadsAMovingBall) {
  const AgentConfig c = Config();
  // Robot 0.3 m from the ball; position speed 0.6 * 6/7 * 0.75 = 0.385714 m/s, so the lead
  // would be 0.778 s, capped at lead_max_time = 0.6 s: the ball predicted at (0, 0.06).
  const Vec2 b{0.0, 0.06};
  const Vec2 u = (b - Vec2{0.65, 0.0}) / Distance(b, {0.65, 0.0});
  ExpectNear(PositionToShootTarget(c, World({-0.3, 0.0}, {0.0, 0.0}, {0.0, 0.1})), b + u * 0.1);
}

TEST(PositionToShoot, AtAWallTakesTheNearestReachablePush) {
  const AgentConfig c = Config();
  // Ball at (0, 0.42), 3 cm off the top wall: the point behind it for a push at the goal
  // centre (direction -32.9 degrees) lies outside the field (y = 0.474 > 0.4075). In steps of
  // 10 degrees, the first push whose point fits is at -32.9 + 50 = 17.1 degrees (7.1 degrees
  // misses by 0.1 mm): the ball is dribbled along the wall towards the opponent's end.
  const Vec2 ball{0.0, 0.42};
  const double a = std::atan2(-0.42, 0.65) + 5.0 * 10.0 * std::numbers::pi / 180.0;
  const Vec2 t = PositionToShootTarget(c, World({-0.3, 0.0}, ball));
  ExpectNear(t, ball - FromPolar(0.1, a), 1e-12);
  ExpectNear(ClipToField(c.field, t, 0.0425), t);
  // Lined up there (facing the push), the robot drives on through the ball, towards
  // dribble_through past it (clipped to the field: the push runs along the wall).
  const Vec2 push = FromPolar(1.0, a);
  ExpectNear(PositionToShootWaypoint(c, World(t, ball, {}, a)),
             ClipToField(c.field, ball + push * c.actions.dribble_through, 0.0425), 1e-12);
}

TEST(PositionToShoot, DeadlockFreeAtTheEndWallBesideTheGoal) {
  const AgentConfig c = Config();
  // Ball against the end wall beside the goal: no shoot, no intercept into the wall; from the
  // point behind it the robot pushes it on, never stands still.
  const Vec2 ball{0.62, -0.3};
  const Vec2 t = PositionToShootTarget(c, World({0.0, 0.0}, ball));
  const Scene there = World(t, ball);
  EXPECT_FALSE(ShootFeasible(c, there));
  const auto cmd = ActionCommand(ActionId::kPositionToShoot, c, there);
  EXPECT_GT(cmd.velocity_level, 0);
  EXPECT_GT(Distance(cmd.destination, t), 0.1);
}

TEST(PositionToShoot, DetoursAroundTheBallInsteadOfPushingItHome) {
  const AgentConfig c = Config();
  // Robot in front of the ball at (0.2, 0): the straight way to (-0.1, 0) runs through the
  // ball. Detour beside the ball on the robot's side (+y on a tie):
  // ball + n * 1.3 * 0.09 - push * 0.7 * 0.10 = (-0.07, +-0.117).
  ExpectNear(PositionToShootWaypoint(c, World({0.2, 0.0}, {0.0, 0.0})), {-0.07, 0.117});
  ExpectNear(PositionToShootWaypoint(c, World({0.2, 0.05}, {0.0, 0.0})), {-0.07, 0.117});
  ExpectNear(PositionToShootWaypoint(c, World({0.2, -0.05}, {0.0, 0.0})), {-0.07, -0.117});
  // From behind, or with a clear way, the waypoint is the target itself.
  ExpectNear(PositionToShootWaypoint(c, World({-0.4, 0.0}, {0.0, 0.0})), {-0.10, 0.0});
  ExpectNear(PositionToShootWaypoint(c, World({-0.2, 0.3}, {0.0, 0.0})), {-0.10, 0.0});
  // The command follows the waypoint, backwards when that saves a half turn (heading +x).
  const auto cmd = ActionCommand(ActionId::kPositionToShoot, c, World({0.2, 0.0}, {0.0, 0.0}));
  ExpectNear(cmd.destination, {-0.07, 0.117});
  EXPECT_TRUE(cmd.backwards);
  EXPECT_EQ(cmd.avoid_obstacles, c.actions.avoid_obstacles);
  AgentConfig avoiding = c;
  avoiding.actions.avoid_obstacles = true;
  EXPECT_TRUE(
      ActionCommand(ActionId::kPositionToShoot, avoiding, World({0.2, 0.0}, {0.0, 0.0}))
          .avoid_obstacles);
}

TEST(PositionToShoot, DetourTakesTheOpenSideAtAWall) {
  const AgentConfig c = Config();
  // Ball against the top wall, robot in front of it near the wall: the detour runs on the
  // open side, below the ball.
  const Vec2 wp = PositionToShootWaypoint(c, World({0.2, 0.41}, {0.0, 0.42}));
  EXPECT_LT(wp.y, 0.42 - c.actions.detour_clearance);
  EXPECT_GT(Distance(wp, {0.0, 0.42}), c.actions.detour_clearance);
}

// --- sweep_ball ----------------------------------------------------------------------------

TEST(Sweep, ThroughTheBallFromTheGoalSide) {
  const AgentConfig c = Config();
  const Scene w = World({-0.5, 0.05}, {-0.3, 0.0});
  EXPECT_TRUE(SweepReady(c, w));
  // Along the robot's line (0.2, -0.05) / 0.206155, 0.20 m past the ball.
  const double n = std::hypot(0.2, 0.05);
  ExpectNear(SweepTarget(c, w), {-0.3 + 0.2 * 0.2 / n, -0.2 * 0.05 / n});
  const auto cmd = ActionCommand(ActionId::kSweepBall, c, w);
  EXPECT_EQ(cmd.velocity_level, 7);
  EXPECT_FALSE(cmd.avoid_obstacles);
}

TEST(Sweep, GetsGoalSideFirstWhenInFrontOfTheBall) {
  const AgentConfig c = Config();
  const Scene w = World({-0.1, 0.0}, {-0.3, 0.0});
  EXPECT_FALSE(SweepReady(c, w));
  // Goal-side point (-0.4, 0) lies behind the ball: detour (-0.37, +0.117).
  ExpectNear(SweepTarget(c, w), {-0.37, 0.117});
}

TEST(Sweep, MirroredForTheAgentDefendingPlusX) {
  const AgentConfig c = Config(Side::kPosX);
  const Scene w = World({0.5, -0.05}, {0.3, 0.0});
  EXPECT_TRUE(SweepReady(c, w));
  const double n = std::hypot(0.2, 0.05);
  ExpectNear(SweepTarget(c, w), {0.3 - 0.2 * 0.2 / n, 0.2 * 0.05 / n});
}

// --- block ---------------------------------------------------------------------------------

TEST(Block, OnTheBallGoalLineWhereTheRobotReachesItSoonest) {
  const AgentConfig c = Config();
  // Ball at the centre: the line from the goal centre (-0.65, 0) runs along x; the point is
  // the robot's projection, between 0.16 m from the goal centre and 0.12 m short of the ball.
  ExpectNear(BlockTarget(c, World({-0.3, 0.2}, {0.0, 0.0})), {-0.3, 0.0});
  ExpectNear(BlockTarget(c, World({0.3, 0.2}, {0.0, 0.0})), {-0.12, 0.0});  // upfield
  ExpectNear(BlockTarget(c, World({-0.6, 0.1}, {0.0, 0.0})), {-0.49, 0.0});  // by the goal
  ExpectNear(BlockTarget(Config(Side::kPosX), World({0.6, -0.1}, {0.0, 0.0})), {0.49, 0.0});
  // Ball (-0.45, 0.3): u = (0.2, 0.3) / 0.360555, at most 0.360555 - 0.12 from the goal.
  const double n = std::hypot(0.2, 0.3);
  ExpectNear(BlockTarget(c, World({0.3, 0.0}, {-0.45, 0.3})),
             {-0.65 + (n - 0.12) * 0.2 / n, (n - 0.12) * 0.3 / n});
}

TEST(Block, NearerWhenTheBallIsCloseAndNeverBehindTheGoalLine) {
  const AgentConfig c = Config();
  // Ball 0.15 m from the goal centre: 0.12 m short of it is 0.03 m out, behind the limit of
  // half a robot plus the wall margin inside the goal line (x = -0.6075).
  ExpectNear(BlockTarget(c, World({0.3, 0.0}, {-0.5, 0.0})), {-0.6075, 0.0});
  const Vec2 t = BlockTarget(c, World({0.3, 0.0}, {-0.64, 0.3}));
  EXPECT_GE(t.x, -0.65 + 0.0425 - kTol);
}

TEST(Block, EngagesANearBallFromTheGoalSide) {
  const AgentConfig c = Config();
  // Robot goal-side of the ball, 0.10 m < block_engage_distance (0.30 m), facing it: straight
  // through the ball, sweep_through past it.
  const auto cmd = ActionCommand(ActionId::kBlock, c, World({-0.45, 0.0}, {-0.35, 0.0}));
  ExpectNear(cmd.destination, {-0.15, 0.0});
  EXPECT_EQ(cmd.velocity_level, 7);
  // Farther away it holds the line.
  const auto hold = ActionCommand(ActionId::kBlock, c, World({-0.45, 0.0}, {-0.1, 0.0}));
  ExpectNear(hold.destination, {-0.45, 0.0});
  EXPECT_EQ(hold.velocity_level, 0);
}

TEST(Push, StraightAlongTheAxisWhenTheBallIsInFrontOfAFace) {
  const AgentConfig c = Config();
  // Ball 0.15 m ahead, 0.02 m off the axis (< face_corridor 0.03): straight on along +x,
  // intercept_through past the ball: no turn first.
  auto cmd = ActionCommand(ActionId::kInterceptBall, c, World({-0.3, 0.0}, {-0.15, 0.02}));
  ExpectNear(cmd.destination, {-0.3 + 0.15 + 0.08, 0.0});
  EXPECT_FALSE(cmd.backwards);
  // Behind the robot: straight on backwards.
  cmd = ActionCommand(ActionId::kInterceptBall, c,
                      World({-0.3, 0.0}, {-0.15, 0.02}, {}, std::numbers::pi));
  ExpectNear(cmd.destination, {-0.3 + 0.15 + 0.08, 0.0});
  EXPECT_TRUE(cmd.backwards);
  // Off the face (robot turned by 1 rad): aim through the ball.
  cmd = ActionCommand(ActionId::kInterceptBall, c, World({-0.3, 0.0}, {-0.15, 0.02}, {}, 1.0));
  const Vec2 line = Vec2{0.15, 0.02} / std::hypot(0.15, 0.02);
  ExpectNear(cmd.destination, Vec2{-0.15, 0.02} + line * 0.08);
}

// --- stop, moves, clipping, parameters -----------------------------------------------------

TEST(Stop, HoldsStill) {
  const AgentConfig c = Config();
  const auto cmd = ActionCommand(ActionId::kStop, c, World({0.1, 0.2}, {0.0, 0.0}));
  EXPECT_EQ(cmd.velocity_level, 0);
  ExpectNear(cmd.destination, {0.1, 0.2});
}

TEST(MoveTo, BackwardsWhenTheDestinationIsBehind) {
  const AgentConfig c = Config();
  const Pose self{{0.0, 0.0}, 0.0};
  EXPECT_FALSE(MoveTo(c, self, {0.3, 0.1}, 5, true).backwards);
  EXPECT_TRUE(MoveTo(c, self, {-0.3, 0.1}, 5, true).backwards);
  EXPECT_EQ(MoveTo(c, self, {0.3, 0.1}, 5, true).velocity_level, 5);
  EXPECT_EQ(MoveTo(c, self, {0.01, 0.0}, 5, true).velocity_level, 0);  // arrived
  AgentConfig forwards = c;
  forwards.actions.allow_backwards = false;
  EXPECT_FALSE(MoveTo(forwards, self, {-0.3, 0.1}, 5, true).backwards);
}

TEST(ClipToPlayable, KeepsGoalBoxPoints) {
  const FieldGeometry f;
  ExpectNear(ClipToPlayable(f, {0.70, 0.1}, 0.02), {0.70, 0.1});     // in the +x goal box
  ExpectNear(ClipToPlayable(f, {-0.70, -0.1}, 0.02), {-0.70, -0.1});  // in the -x goal box
  ExpectNear(ClipToPlayable(f, {0.70, 0.3}, 0.02), {0.63, 0.3});      // beside the goal
  ExpectNear(ClipToPlayable(f, {0.79, 0.0}, 0.02), {0.63, 0.0});      // past the back wall
  EXPECT_TRUE(BallPlayable(f, {0.66, 0.0}));
  EXPECT_TRUE(BallPlayable(f, {-0.75, 0.19}));
  EXPECT_FALSE(BallPlayable(f, {0.66, 0.3}));
  EXPECT_FALSE(BallPlayable(f, {0.81, 0.0}));
}

TEST(ClipToField, WallsAndCornerBlocks) {
  const FieldGeometry f;
  ExpectNear(ClipToField(f, {0.1, 0.2}, 0.05), {0.1, 0.2});
  ExpectNear(ClipToField(f, {0.9, 0.0}, 0.05), {0.60, 0.0});
  // Corner (0.65, 0.45): the block's line is |x| + |y| = 1.03; projected along (1, 1).
  ExpectNear(ClipToField(f, {0.65, 0.45}, 0.0), {0.615, 0.415});
  const Vec2 q = ClipToField(f, {-0.7, -0.5}, 0.03);
  EXPECT_NEAR(std::abs(q.x) + std::abs(q.y), 1.03 - 0.03 * std::sqrt(2.0), kTol);
  EXPECT_LT(q.x, 0.0);
  EXPECT_LT(q.y, 0.0);
}

TEST(Params, AggressionScalesAroundTheDefaults) {
  AgentConfig c = Config();
  const ActionParams mid = EffectiveActionParams(c);
  EXPECT_EQ(mid.shoot_max_distance, c.actions.shoot_max_distance);
  EXPECT_EQ(mid.position_level, c.actions.position_level);
  c.aggression = 1.0;
  const ActionParams hi = EffectiveActionParams(c);
  EXPECT_NEAR(hi.shoot_max_distance, 1.3 * c.actions.shoot_max_distance, kTol);
  EXPECT_EQ(hi.position_level, 7);
  c.aggression = 0.0;
  const ActionParams lo = EffectiveActionParams(c);
  EXPECT_NEAR(lo.intercept_cone, 0.7 * c.actions.intercept_cone, kTol);
  EXPECT_EQ(lo.position_level, c.actions.position_level - 2);
}

TEST(Params, IsValidRejectsBadValues) {
  std::string why;
  EXPECT_TRUE(ActionParams{}.IsValid(&why)) << why;
  ActionParams p;
  p.shoot_level = 8;
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_NE(why.find("level"), std::string::npos);
  p = {};
  p.intercept_speed_fraction = 0.0;
  EXPECT_FALSE(p.IsValid(&why));
  p = {};
  p.shoot_keep_margin = p.shoot_post_margin + 0.01;
  EXPECT_FALSE(p.IsValid(&why));
  SupervisorParams s;
  EXPECT_TRUE(s.IsValid(&why));
  s.stuck_time = 0.0;
  EXPECT_FALSE(s.IsValid(&why));
  InterventionParams i;
  EXPECT_TRUE(i.IsValid(&why));
  i.hysteresis = 1.0;
  EXPECT_FALSE(i.IsValid(&why));
}

TEST(Feasibility, EveryActionOnOnePosition) {
  const AgentConfig c = Config();
  const Scene behind = World({-0.2, 0.0}, {0.0, 0.0});
  EXPECT_TRUE(ActionFeasible(ActionId::kShoot, c, behind));
  EXPECT_TRUE(ActionFeasible(ActionId::kInterceptBall, c, behind));
  EXPECT_TRUE(ActionFeasible(ActionId::kPositionToShoot, c, behind));
  EXPECT_TRUE(ActionFeasible(ActionId::kSweepBall, c, behind));
  EXPECT_TRUE(ActionFeasible(ActionId::kStop, c, behind));
  EXPECT_TRUE(ActionFeasible(ActionId::kBlock, c, behind));
  const Scene out = World({-0.2, 0.0}, {0.7, 0.3});  // behind the end wall
  EXPECT_FALSE(ActionFeasible(ActionId::kShoot, c, out));
  EXPECT_FALSE(ActionFeasible(ActionId::kPositionToShoot, c, out));
  EXPECT_TRUE(ActionFeasible(ActionId::kStop, c, out));
  // In the goal mouth, not yet wholly over the line: still playable, but no shoot.
  const Scene mouth = World({0.5, 0.0}, {0.66, 0.0});
  EXPECT_FALSE(ActionFeasible(ActionId::kShoot, c, mouth));
  EXPECT_TRUE(ActionFeasible(ActionId::kInterceptBall, c, mouth));
  EXPECT_FALSE(ActionFeasible(ActionId::kUnknown, c, behind));
}

}  // namespace
}  // namespace soty::agent
