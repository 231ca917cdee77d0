// The encoder mismatch (sim::WorldDef::encoder_mismatch) is a symmetry of the game: the
// symmetry that swaps the teams is the half turn about the centre spot (each team's own
// frame), so a team 1 robot driven the half-turned way must drift the half-turned way.
// Team 1 with the mirror error (its right encoder long, before the fix) drifted to the other
// side and made the paper preset's control lean against team 0 (docs/edge.md section
// 17).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "soty/link/command.hpp"
#include "soty/sim/world.hpp"

namespace soty::sim {
namespace {

Vec2 HalfTurn(Vec2 p) { return {-p.x, -p.y}; }

TEST(EncoderSymmetry, BothTeamsRobotsDriftTheHalfTurnedWay) {
  WorldDef def;
  def.encoder_pose = true;
  def.turn_efficiency = 0.94;
  def.encoder_mismatch = 0.05;  // large, so the drift is centimetres
  RobotSpec a, b;
  a.team = 0;
  b.team = 1;
  World w(def, {a, b});
  const Pose start{{-0.5, -0.2}, 0.3};
  w.PlaceRobot(0, start);
  w.PlaceRobot(1, {HalfTurn(start.position), WrapAngle(start.heading + std::numbers::pi)});
  w.PlaceBall({0.0, 0.0});
  // Each robot driven across its own half and back (never near the ball or the other).
  const Vec2 legs[] = {{-0.1, -0.35}, {-0.45, -0.05}, {-0.2, -0.3}};
  for (const Vec2& p : legs) {
    link::RobotCommand c;
    c.destination = p;
    c.velocity_level = 5;
    c.avoid_obstacles = false;
    link::RobotCommand c1 = c;
    c1.destination = HalfTurn(p);
    for (int i = 0; i < 150; ++i) {
      w.Send(0, link::Encode(def.field, c));
      w.Send(1, link::Encode(def.field, c1));
      w.StepFrame();
    }
  }
  const Pose t0 = w.robot(0), t1 = w.robot(1), o0 = w.odometry(0), o1 = w.odometry(1);
  ASSERT_GT(Distance(o0.position, t0.position), 0.02);  // the encoders did drift
  // Team 1's true pose and believed pose are team 0's, half turned.
  EXPECT_LT(Distance(t1.position, HalfTurn(t0.position)), 0.005);
  EXPECT_LT(std::abs(WrapAngle(t1.heading - t0.heading - std::numbers::pi)), 0.01);
  EXPECT_LT(Distance(o1.position, HalfTurn(o0.position)), 0.005);
  EXPECT_LT(std::abs(WrapAngle(o1.heading - o0.heading - std::numbers::pi)), 0.01);
}

}  // namespace
}  // namespace soty::sim
