// The defence moves (soty/agent/defence.hpp) on hand-worked positions (mirosot96: goal lines
// at x = +-0.65), for a robot defending -x and, half-turned, one defending +x.
#include "soty/agent/defence.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "agent_test_util.hpp"

namespace soty::agent {
namespace {

using test::Config;

Observation At(Vec2 ball, Vec2 self, Side side = Side::kNegX) {
  const double s = side == Side::kNegX ? 1.0 : -1.0;  // the half turn for +x
  Observation o;
  o.ball = s * ball;
  o.self = {s * self, 0.0};
  o.opponent = {Vec2{0.5, 0.3} * s, 0.0};
  return o;
}

void ExpectNear(Vec2 a, Vec2 b, double tol = 1e-9) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
}

TEST(Defence, NamesRoundTrip) {
  for (DefenceMove m : {DefenceMove::kGuard, DefenceMove::kKeeperOut, DefenceMove::kClearWing})
    EXPECT_EQ(DefenceMoveFromName(DefenceMoveName(m)), m);
  EXPECT_FALSE(DefenceMoveFromName("sweep_ball"));
}

TEST(Defence, GuardStandsOnTheBallGoalLineAtItsDepth) {
  for (Side side : {Side::kNegX, Side::kPosX}) {
    const double s = side == Side::kNegX ? 1.0 : -1.0;
    const AgentConfig c = Config(side);
    // Ball 0.6 m straight out from the goal centre (-0.65, 0): the spot 0.30 m out.
    ExpectNear(DefenceTarget(DefenceMove::kGuard, c, At({-0.05, 0.0}, {0.3, 0.2}, side)),
               s * Vec2{-0.35, 0.0});
    // Ball at (-0.17, 0.36): 0.6 m away along (0.8, 0.6); the spot 0.30 m along it.
    ExpectNear(DefenceTarget(DefenceMove::kGuard, c, At({-0.17, 0.36}, {0.3, 0.2}, side)),
               s * Vec2{-0.41, 0.18});
    // Ball 0.4 m out: nearer, half-way.
    ExpectNear(DefenceTarget(DefenceMove::kGuard, c, At({-0.25, 0.0}, {0.3, 0.2}, side)),
               s * Vec2{-0.45, 0.0});
  }
}

TEST(Defence, KeeperStepsOutToJustShortOfTheBall) {
  const AgentConfig c = Config();
  ExpectNear(DefenceTarget(DefenceMove::kKeeperOut, c, At({-0.05, 0.0}, {-0.6, 0.0})),
             {-0.17, 0.0});
  // Never nearer the goal than the guard spot.
  ExpectNear(DefenceTarget(DefenceMove::kKeeperOut, c, At({-0.45, 0.0}, {-0.6, 0.0})),
             {-0.55, 0.0});
}

TEST(Defence, ClearWingLinesUpThenRunsThroughTowardsTheNearerTouchline) {
  const AgentConfig c = Config();
  const DefenceParams p;
  const double n = std::hypot(p.clear_forward, 1.0);
  const Vec2 up{p.clear_forward / n, 1.0 / n};  // the ball at y > 0: towards +y
  const Vec2 ball{-0.3, 0.1};
  // Lined up behind the ball: run through it.
  ExpectNear(DefenceTarget(DefenceMove::kClearWing, c, At(ball, ball - 0.08 * up)),
             ball + p.clear_through * up);
  // Behind but off the line: go to the start of the run.
  ExpectNear(DefenceTarget(DefenceMove::kClearWing, c, At(ball, ball - 0.3 * up + Vec2{0.2, -0.1})),
             ball - p.clear_behind * up);
  // On the far side (between the ball and the wing): round the ball, never through it.
  const Vec2 t = DefenceTarget(DefenceMove::kClearWing, c, At(ball, ball + 0.1 * up));
  EXPECT_GT(Distance(t, ball), p.clear_behind);
  EXPECT_LT(Dot(t - ball, up), 0.0);
  // The ball at y < 0 clears towards -y.
  const Vec2 down{up.x, -up.y};
  const Vec2 low{-0.3, -0.1};
  ExpectNear(DefenceTarget(DefenceMove::kClearWing, c, At(low, low - 0.08 * down)),
             low + p.clear_through * down);
  // The command drives there at the move's level.
  const link::RobotCommand cmd =
      DefenceCommand(DefenceMove::kClearWing, c, At(ball, ball - 0.08 * up));
  ExpectNear(cmd.destination, ball + p.clear_through * up);
  EXPECT_GT(cmd.velocity_level, 0);
}

}  // namespace
}  // namespace soty::agent
