#include "soty/sim/world.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "soty/core/error.hpp"

namespace soty::sim {
namespace {

constexpr double kPi = std::numbers::pi;

WorldDef Def() { return WorldDef::Default(); }

TEST(WorldDef, DefaultsAreValidAndBadValuesAreNamed) {
  std::string why;
  EXPECT_TRUE(Def().IsValid(&why)) << why;
  WorldDef d = Def();
  d.substeps = 0;
  EXPECT_FALSE(d.IsValid(&why));
  EXPECT_NE(why.find("substeps"), std::string::npos);
  d = Def();
  d.ball_restitution = 1.5;
  EXPECT_FALSE(d.IsValid(&why));
  EXPECT_NE(why.find("restitution"), std::string::npos);
  d = Def();
  d.wheel_track = 0.2;
  EXPECT_FALSE(d.IsValid(&why));
  d = Def();
  d.position_noise = -1;
  EXPECT_FALSE(d.IsValid(&why));
  EXPECT_THROW(World(d, {}), UsageError);
  RobotSpec bad;
  bad.def.max_wheel_speed = 0;
  EXPECT_THROW(World(Def(), {bad}), UsageError);
  EXPECT_NEAR(Def().PhysicsStep(), 1.0 / 120.0, 1e-15);
}

TEST(World, BallStaysInsideTheWallsAndBounces) {
  for (const FieldGeometry& f : {FieldGeometry::Mirosot96(), FieldGeometry::Vss3v3()}) {
    WorldDef d = Def();
    d.field = f;
    World w(d, {});
    w.PlaceBall({0.1, 0.05}, {2.0, 1.3});
    double min_vx = 0;
    for (int i = 0; i < 600; ++i) {
      w.StepFrame();
      const Vec2 b = w.ball();
      // Inside the outer box of field plus goals, with the ball's radius.
      ASSERT_LE(std::abs(b.x), f.HalfLength() + f.goal_depth) << f.name << " frame " << i;
      ASSERT_LE(std::abs(b.y), f.HalfWidth()) << f.name << " frame " << i;
      min_vx = std::min(min_vx, w.ball_velocity().x);
    }
    EXPECT_LT(min_vx, -0.3) << "the ball should have bounced back off the +x end";
  }
}

TEST(World, FastBallsNeverLeaveTheField) {
  // A hard shot is about 1.5 m/s (a 0.9 m/s robot, restitution 0.5). At 2.5 m/s in every
  // direction, into corners and goals, the walls hold by themselves; at 6 m/s the rescue
  // (ball_rescues) keeps the ball inside.
  for (const FieldGeometry& f : {FieldGeometry::Mirosot96(), FieldGeometry::Vss3v3()}) {
    for (double speed : {2.5, 6.0}) {
      WorldDef d = Def();
      d.field = f;
      d.ball_linear_damping = 0.0;
      World w(d, {});
      for (int dir = 0; dir < 32; ++dir) {
        w.PlaceBall({0.05, -0.03}, FromPolar(speed, dir * kPi / 16 + 0.01));
        for (int i = 0; i < 120; ++i) {
          w.StepFrame();
          ASSERT_TRUE(f.InPlayingArea(w.ball()) ||
                      (std::abs(w.ball().x) <= f.HalfLength() + f.goal_depth &&
                       std::abs(w.ball().y) <= 0.5 * f.goal_width))
              << f.name << " speed " << speed << " direction " << dir << " frame " << i;
        }
      }
      if (speed < 3) {
        EXPECT_EQ(w.ball_rescues(), 0) << f.name;
      }
    }
  }
}

TEST(World, WallRestitutionIsAboutAHalf) {
  World w(Def(), {});
  // Straight at the top wall, away from corners and goals.
  w.PlaceBall({0.0, 0.2}, {0.0, 1.0});
  double vy_in = 0, vy_out = 0;
  for (int i = 0; i < 60; ++i) {
    const double vy = w.ball_velocity().y;
    w.StepFrame();
    if (vy > 0 && w.ball_velocity().y < 0) {
      vy_in = vy;
      vy_out = w.ball_velocity().y;
      break;
    }
  }
  ASSERT_GT(vy_in, 0.0);
  EXPECT_NEAR(-vy_out / vy_in, 0.5, 0.05);
}

TEST(World, BallDecelerationMatchesDragAndDamping) {
  WorldDef d = Def();
  World w(d, {});
  w.PlaceBall({-0.5, 0.0}, {0.5, 0.0});
  for (int i = 0; i < 60; ++i) w.StepFrame();  // 1 s
  // dv/dt = -drag - damping * v, integrated over 1 s from 0.5 m/s.
  const double c = d.ball_linear_damping, a = d.ball_rolling_drag;
  const double expected = (0.5 + a / c) * std::exp(-c * 1.0) - a / c;
  EXPECT_NEAR(w.ball_velocity().x, expected, 0.01);
  EXPECT_NEAR(w.ball_velocity().y, 0.0, 1e-6);
  // A slow ball comes to rest and stays there.
  w.PlaceBall({0.0, 0.0}, {0.02, 0.0});
  for (int i = 0; i < 120; ++i) w.StepFrame();
  EXPECT_EQ(w.ball_velocity().x, 0.0);
}

TEST(World, NonFiniteInputsNeverReachBox2D) {
  // Box2D 2.4 reports no errors: a NaN handed to it spreads through the world. The world
  // refuses one with a UsageError and keeps its state.
  RobotSpec r;
  World w(Def(), {r});
  w.PlaceBall({0.1, 0.2});
  w.PlaceRobot(0, {{-0.3, 0.0}, 0.0});
  const double nan = std::nan("");
  EXPECT_THROW(w.PlaceBall({nan, 0.0}), UsageError);
  EXPECT_THROW(w.PlaceBall({0.0, 0.0}, {0.0, INFINITY}), UsageError);
  EXPECT_THROW(w.PlaceRobot(0, {{0.0, nan}, 0.0}), UsageError);
  EXPECT_THROW(w.PlaceRobot(0, {{0.0, 0.0}, nan}), UsageError);
  EXPECT_THROW(w.OverrideWheels(0, link::WheelSpeeds{nan, 0.0}), UsageError);
  w.StepFrame();
  EXPECT_NEAR(w.ball().x, 0.1, 1e-6);
  EXPECT_NEAR(w.ball().y, 0.2, 1e-6);
  EXPECT_NEAR(w.robot(0).position.x, -0.3, 1e-3);
}

TEST(World, DifferentialDriveWithAccelerationLimit) {
  RobotSpec r;
  r.def.max_wheel_speed = 0.5;
  r.def.max_wheel_acceleration = 2.0;
  World w(Def(), {r});
  w.PlaceRobot(0, {{-0.3, 0.0}, 0.0});
  w.OverrideWheels(0, link::WheelSpeeds{1.0, 1.0});  // more than the top speed
  w.StepFrame();
  // One frame at 2 m/s^2 gives 2/60 m/s.
  EXPECT_NEAR(w.wheels(0).left, 2.0 / 60.0, 1e-6);
  for (int i = 0; i < 60; ++i) w.StepFrame();
  EXPECT_NEAR(w.wheels(0).left, 0.5, 1e-6);
  EXPECT_NEAR(w.robot_velocity(0).x, 0.5, 1e-3);
  EXPECT_NEAR(w.robot(0).heading, 0.0, 1e-4);
  // Spin on the spot: equal and opposite wheels.
  w.PlaceRobot(0, {{0.0, 0.0}, 0.0});
  w.OverrideWheels(0, link::WheelSpeeds{-0.3, 0.3});
  for (int i = 0; i < 60; ++i) w.StepFrame();
  EXPECT_NEAR(w.robot_angular_velocity(0), 0.6 / Def().wheel_track, 1e-2);
  EXPECT_LT(w.robot(0).position.Norm(), 1e-3);
}

TEST(World, NoSidewaysSkid) {
  // Constant wheel speeds l, r: with no skid the robot runs on a circle of radius
  // track/2 * (r + l) / (r - l) about a fixed centre, and its velocity stays along its heading.
  RobotSpec spec;
  World w(Def(), {spec});
  const double l = 0.4, r = 0.5, track = Def().wheel_track;
  w.PlaceRobot(0, {{0.0, -0.1}, 0.0});
  w.OverrideWheels(0, link::WheelSpeeds{l, r});
  for (int i = 0; i < 30; ++i) w.StepFrame();  // reach the wheel speeds
  const double radius = 0.5 * track * (r + l) / (r - l);
  const Pose p0 = w.robot(0);
  const Vec2 centre = p0.position + FromPolar(radius, p0.heading + kPi / 2);
  for (int i = 0; i < 30; ++i) {
    w.StepFrame();
    const Pose p = w.robot(0);
    ASSERT_NEAR(Distance(p.position, centre), radius, 2e-4) << i;
    const Vec2 side = FromPolar(1.0, p.heading + kPi / 2);
    // Box2D keeps the velocity of the mid-step heading: off by half a step's turn at the end.
    ASSERT_NEAR(Dot(w.robot_velocity(0), side), 0.0,
                1.1 * 0.5 * 0.45 * (r - l) / track * Def().PhysicsStep());
  }
}

TEST(World, RobotPushesTheBall) {
  RobotSpec r;
  World w(Def(), {r});
  w.PlaceRobot(0, {{-0.3, 0.0}, 0.0});
  w.PlaceBall({-0.15, 0.0});
  w.OverrideWheels(0, link::WheelSpeeds{0.6, 0.6});
  for (int i = 0; i < 60; ++i) w.StepFrame();
  EXPECT_GT(w.ball().x, 0.0);
  EXPECT_NEAR(w.ball().y, 0.0, 0.01);
}

TEST(World, WallStopsARobot) {
  RobotSpec r;
  World w(Def(), {r});
  w.PlaceRobot(0, {{0.0, 0.3}, kPi / 2});
  w.OverrideWheels(0, link::WheelSpeeds{0.6, 0.6});
  for (int i = 0; i < 120; ++i) w.StepFrame();
  EXPECT_LE(w.robot(0).position.y, Def().field.HalfWidth() - 0.5 * Def().robot_size + 0.005);
  EXPECT_NEAR(w.robot_velocity(0).Norm(), 0.0, 0.05);
}

TEST(World, SameSeedSameTrajectoryAndNoiseIsSeeded) {
  auto run = [](std::uint64_t seed, double noise) {
    WorldDef d = Def();
    d.seed = seed;
    d.position_noise = noise;
    d.heading_noise = noise;
    RobotSpec a, b;
    b.team = 1;
    World w(d, {a, b});
    w.PlaceRobot(0, {{-0.3, 0.05}, 0.0});
    w.PlaceRobot(1, {{0.3, 0.0}, kPi});
    w.OverrideWheels(0, link::WheelSpeeds{0.6, 0.55});
    w.OverrideWheels(1, link::WheelSpeeds{0.5, 0.6});
    w.PlaceBall({0.0, 0.0}, {0.1, 0.3});
    std::vector<double> trace;
    Snapshot s;
    for (int i = 0; i < 240; ++i) {
      w.StepFrame();
      w.Observe(&s);
      trace.insert(trace.end(), {s.ball.x, s.ball.y, s.robots[0].position.x,
                                 s.robots[1].position.y, s.robots[1].heading});
    }
    return trace;
  };
  EXPECT_EQ(run(1, 0.0), run(1, 0.0));
  EXPECT_EQ(run(1, 0.0), run(2, 0.0));  // no noise: the seed does not matter
  EXPECT_EQ(run(3, 0.002), run(3, 0.002));
  EXPECT_NE(run(3, 0.002), run(4, 0.002));
  EXPECT_NE(run(3, 0.002), run(3, 0.0));
}

TEST(World, ObservationNoiseHasTheRequestedSpread) {
  WorldDef d = Def();
  d.position_noise = 0.003;
  World w(d, {});
  w.PlaceBall({0.1, 0.2});
  Snapshot s;
  double sum = 0, sum2 = 0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    w.Observe(&s);
    const double e = s.ball.x - 0.1;
    sum += e;
    sum2 += e * e;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.0003);
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.003, 0.0003);
}

TEST(World, MovesKeepTheWorldUsable) {
  RobotSpec r;
  World a(Def(), {r});
  a.PlaceBall({0.0, 0.0}, {0.3, 0.0});
  World b = std::move(a);
  b.StepFrame();
  EXPECT_GT(b.ball().x, 0.0);
  EXPECT_EQ(b.frame(), 1);
  EXPECT_NEAR(b.time(), 1.0 / 60.0, 1e-15);
}

// Box2D's wall-clock profile timers are off (lib/src/sim/world.cpp): a world that moved many
// frames has a zero profile. Fails where the dynamic linker binds libbox2d's timers inside the
// library, which would cost a quarter of a recording's CPU (docs/speed.md).
TEST(World, Box2DReadsNoClock) {
  // Two robots driving into each other and a ball among them, 10 s: with the timers on, the
  // wall clock's microseconds show in many of these steps' phases (2.3 ms in all, measured).
  World w(Def(), {RobotSpec{0, 0, RobotDef{}}, RobotSpec{1, 0, RobotDef{}}});
  w.PlaceRobot(0, {{-0.2, 0.0}, 0.0});
  w.PlaceRobot(1, {{0.2, 0.0}, kPi});
  w.PlaceBall({0.0, 0.01}, {0.0, 0.5});
  double profile = 0.0;
  for (int i = 0; i < 600; ++i) {
    w.OverrideWheels(0, link::WheelSpeeds{0.6, 0.5});
    w.OverrideWheels(1, link::WheelSpeeds{0.5, 0.6});
    w.StepFrame();
    profile += w.Box2DProfileMs();
  }
  EXPECT_EQ(profile, 0.0);
}

}  // namespace
}  // namespace soty::sim
