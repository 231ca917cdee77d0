// Issue 13: the order in which Box2D's bodies were created decides contested contacts, which
// made the plain ASM on team 0 (its body created first) beat the same ASM on team 1 by +0.86
// goals a game under 5 mm camera noise. Here a shoving match over the ball between two equal
// robots from mirrored spots shows the order at work; World's reverse_body_order mirrors the
// outcome exactly and keeps robot k = robots[k].
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "soty/sim/world.hpp"

namespace soty::sim {
namespace {

// Two equal robots (team 0 at -x facing +x, team 1 at +x facing -x) drive at full speed at a
// ball between them for `frames`; returns the ball's x then (0 = neither won).
double ShovingMatch(bool reverse_body_order, int frames, double dy = 0.0, double dh = 0.0) {
  WorldDef d = WorldDef::Default();
  RobotSpec a, b;
  a.team = 0;
  b.team = 1;
  World w(d, {a, b}, reverse_body_order);
  EXPECT_EQ(w.robot_spec(0).team, 0);
  EXPECT_EQ(w.robot_spec(1).team, 1);
  w.PlaceBall({0.0, dy});
  const double gap = 0.5 * d.robot_size + d.ball_radius + 0.002;
  w.PlaceRobot(0, {{-gap, 0.0}, dh});
  w.PlaceRobot(1, {{gap, 0.0}, std::numbers::pi - dh});
  const double v = a.def.max_wheel_speed;
  for (int i = 0; i < frames; ++i) {
    w.OverrideWheels(0, link::WheelSpeeds{v, v});
    w.OverrideWheels(1, link::WheelSpeeds{v, v});
    w.StepFrame();
  }
  return w.ball().x;
}

TEST(BodyOrder, TheOrderDecidesAMirroredShovingMatchAndReversingItMirrorsTheOutcome) {
  // Ball 5 mm off the axis, both robots turned 0.1 rad the same way round: a scene that is
  // its own mirror image (rotation by pi about the ball's line), so the equal robots should
  // draw. They do not: the solver's order decides it, and with the bodies created the other
  // way round the ball goes exactly the other way.
  const double first = ShovingMatch(false, 120, 0.005, 0.1);
  const double reversed = ShovingMatch(true, 120, 0.005, 0.1);
  EXPECT_NEAR(first, -reversed, 1e-4);  // float physics: 0.1 mm of a 0.1 m push
  // If the physics ever became order-free this fails, and GameConfig::first_body_team (the
  // tournament's balancing of it) could go.
  EXPECT_GT(std::abs(first), 0.02) << "ball at x = " << first;
}

}  // namespace
}  // namespace soty::sim
