#include "soty/link/firmware.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "soty/sim/world.hpp"

namespace soty::sim {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

link::RobotCommand Move(Vec2 dest, int level = 7, bool backwards = false) {
  link::RobotCommand c;
  c.destination = dest;
  c.velocity_level = level;
  c.backwards = backwards;
  c.avoid_obstacles = false;
  return c;
}

// A pose at `p` facing the destination of `c` as the robot decodes it (quantised).
Pose Aimed(Vec2 p, const link::RobotCommand& c) {
  const FieldGeometry f;
  const Vec2 d = link::Decode(f, link::Encode(f, c)).destination;
  return {p, (d - p).Angle()};
}

struct Trace {
  int first_move_frame = -1;    // first frame the robot's centre has moved 5 mm
  double heading_at_move = 0;   // heading then
  int idle_frame = -1;          // first frame the firmware went idle
};

// Sends `c` every frame (as the host does) for up to `frames` frames.
Trace Drive(World& w, int k, const link::RobotCommand& c, int frames) {
  const link::Packet p = link::Encode(w.def().field, c);
  const Vec2 start = w.robot(k).position;
  Trace t;
  for (int i = 0; i < frames; ++i) {
    w.Send(k, p);
    w.StepFrame();
    if (t.first_move_frame < 0 && Distance(w.robot(k).position, start) > 0.005) {
      t.first_move_frame = i;
      t.heading_at_move = w.robot(k).heading;
    }
    if (t.idle_frame < 0 && i > 0 && w.firmware(k).mode() == link::MoveMode::kIdle) t.idle_frame = i;
  }
  return t;
}

TEST(Firmware, DefaultsValid) {
  std::string why;
  EXPECT_TRUE(link::FirmwareDef{}.IsValid(&why)) << why;
  link::FirmwareDef d;
  d.align_tolerance = 1.0;  // larger than realign_angle
  EXPECT_FALSE(d.IsValid(&why));
}

TEST(Firmware, VelocityLevelsMapLinearlyToWheelSpeed) {
  link::Firmware f(link::FirmwareDef{}, FieldGeometry{}, 0.7, 4.0, 0.065);
  for (int l = 0; l <= 7; ++l) EXPECT_NEAR(f.LevelSpeed(l), 0.1 * l, 1e-12);
}

TEST(Firmware, RotatesFirstThenRunsAndStopsAtTheDestination) {
  RobotSpec r;
  World w(WorldDef{}, {r});
  w.PlaceRobot(0, {{-0.3, -0.2}, 0.0});
  const link::RobotCommand c = Move({-0.3, 0.2});
  const Vec2 dest = link::Decode(w.def().field, link::Encode(w.def().field, c)).destination;
  const Trace t = Drive(w, 0, c, 240);
  ASSERT_GE(t.first_move_frame, 0);
  // It turned on the spot to face the destination (within a few degrees: the tolerance is
  // 1 degree, the rest is the braking of the wheels) before it started to run.
  EXPECT_NEAR(t.heading_at_move, kPi / 2, 3 * kDeg);
  ASSERT_GE(t.idle_frame, 0);
  EXPECT_LT(Distance(w.robot(0).position, dest), 0.015);
  EXPECT_LT(w.robot_velocity(0).Norm(), 1e-6);
  EXPECT_NEAR(w.robot(0).heading, kPi / 2, 3 * kDeg);
}

TEST(Firmware, FasterLevelArrivesSooner) {
  auto frames_to_arrive = [](int level) {
    RobotSpec r;
    World w(WorldDef{}, {r});
    w.PlaceRobot(0, {{-0.4, 0.0}, 0.0});
    return Drive(w, 0, Move({0.4, 0.0}, level), 600).idle_frame;
  };
  const int slow = frames_to_arrive(2), fast = frames_to_arrive(7);
  ASSERT_GT(slow, 0);
  ASSERT_GT(fast, 0);
  EXPECT_LT(fast, slow);
  // Level 7 of 0.6 m/s over 0.8 m: about 1.3 s plus acceleration and braking.
  EXPECT_LT(fast, 120);
}

TEST(Firmware, BackwardsFlagDrivesBackFirst) {
  RobotSpec r;
  World w(WorldDef{}, {r});
  w.PlaceRobot(0, {{0.0, 0.0}, 0.0});  // facing +x
  const link::RobotCommand c = Move({-0.3, 0.0}, 7, /*backwards=*/true);
  const Trace t = Drive(w, 0, c, 240);
  // The destination lies straight behind: no turn, it reverses.
  EXPECT_LT(t.first_move_frame, 10);
  EXPECT_NEAR(w.robot(0).heading, 0.0, 2 * kDeg);
  EXPECT_NEAR(w.robot(0).position.x, -0.3, 0.015);
}

TEST(Firmware, BackwardsTurnsItsBackTowardsTheDestination) {
  RobotSpec r;
  World w(WorldDef{}, {r});
  w.PlaceRobot(0, {{0.0, -0.2}, 0.0});
  Drive(w, 0, Move({0.0, 0.2}, 5, true), 300);
  EXPECT_NEAR(WrapAngle(w.robot(0).heading + kPi / 2), 0.0, 3 * kDeg);  // faces -y
  EXPECT_NEAR(w.robot(0).position.y, 0.2, 0.015);
}

TEST(Firmware, TurnFlagTurnsOnTheSpotOnly) {
  RobotSpec r;
  World w(WorldDef{}, {r});
  w.PlaceRobot(0, {{0.1, 0.1}, 0.0});
  link::RobotCommand c = Move({0.1, -0.3}, 4);
  c.turn = true;
  const Trace t = Drive(w, 0, c, 120);
  EXPECT_EQ(t.first_move_frame, -1);
  EXPECT_LT(Distance(w.robot(0).position, {0.1, 0.1}), 0.003);
  EXPECT_NEAR(w.robot(0).heading, -kPi / 2, 3 * kDeg);
  EXPECT_EQ(w.firmware(0).mode(), link::MoveMode::kIdle);
}

TEST(Firmware, StopsOnPassingTheDestination) {
  // Firmware alone, fed a pose that has run past the destination: it must stop, not turn back.
  link::Firmware f(link::FirmwareDef{}, FieldGeometry{}, 0.6, 4.0, 0.065);
  link::RobotCommand c = Move({0.2, 0.0});
  f.Receive(link::Encode(FieldGeometry{}, c));
  link::IrReadings none;
  none.fill(link::kIrNothing);
  link::WheelSpeeds s = f.Update({{0.0, 0.0}, 0.0}, none, 1.0 / 240);
  EXPECT_EQ(f.mode(), link::MoveMode::kRun);
  EXPECT_GT(s.left, 0.0);
  s = f.Update({{0.1, 0.0}, 0.0}, none, 1.0 / 240);
  EXPECT_EQ(f.mode(), link::MoveMode::kRun);
  s = f.Update({{0.25, 0.02}, 0.0}, none, 1.0 / 240);  // overshot, off to one side
  EXPECT_EQ(f.mode(), link::MoveMode::kIdle);
  EXPECT_EQ(s.left, 0.0);
  EXPECT_EQ(s.right, 0.0);
  // The same command again does not restart the move...
  f.Receive(link::Encode(FieldGeometry{}, c));
  f.Update({{0.25, 0.02}, 0.0}, none, 1.0 / 240);
  EXPECT_EQ(f.mode(), link::MoveMode::kIdle);
  // ...the exit bit does.
  c.exit_action = true;
  f.Receive(link::Encode(FieldGeometry{}, c));
  f.Update({{0.25, 0.02}, 0.0}, none, 1.0 / 240);
  EXPECT_EQ(f.mode(), link::MoveMode::kRotate);
}

TEST(Firmware, FinishMovesRunsEachMoveToItsEndUnlessToldToExit) {
  // FirmwareDef::finish_moves (the paper preset): a new destination waits for the move's end.
  link::FirmwareDef def;
  def.finish_moves = true;
  const FieldGeometry field;
  link::IrReadings none;
  none.fill(link::kIrNothing);
  const double dt = 1.0 / 240;
  link::Firmware f(def, field, 0.6, 4.0, 0.065);
  const link::RobotCommand first = Move({0.2, 0.0});
  f.Receive(link::Encode(field, first));
  f.Update({{0.0, 0.0}, 0.0}, none, dt);
  ASSERT_EQ(f.mode(), link::MoveMode::kRun);
  // A new destination (same flags) while running: the robot keeps going to the first one.
  const link::RobotCommand second = Move({0.0, 0.3});
  f.Receive(link::Encode(field, second));
  f.Update({{0.05, 0.0}, 0.0}, none, dt);
  EXPECT_EQ(f.mode(), link::MoveMode::kRun);
  EXPECT_NEAR(f.command().destination.x, first.destination.x, 0.01);
  // At the first destination it takes the newest command received meanwhile.
  const link::WheelSpeeds at_end = f.Update({{0.2, 0.0}, 0.0}, none, dt);
  EXPECT_EQ(f.mode(), link::MoveMode::kIdle);
  EXPECT_EQ(at_end.left, 0.0);
  f.Update({{0.2, 0.0}, 0.0}, none, dt);
  EXPECT_EQ(f.mode(), link::MoveMode::kRotate);
  EXPECT_NEAR(f.command().destination.y, second.destination.y, 0.01);
  // The exit bit ends a move at once.
  link::RobotCommand third = Move({-0.3, 0.0});
  third.exit_action = true;
  f.Receive(link::Encode(field, third));
  f.Update({{0.2, 0.0}, 0.0}, none, dt);
  EXPECT_NEAR(f.command().destination.x, third.destination.x, 0.01);
  // Without finish_moves the same sequence updates the run on the fly.
  link::Firmware g(link::FirmwareDef{}, field, 0.6, 4.0, 0.065);
  g.Receive(link::Encode(field, first));
  g.Update({{0.0, 0.0}, 0.0}, none, dt);
  g.Receive(link::Encode(field, second));
  EXPECT_NEAR(g.command().destination.y, second.destination.y, 0.01);
  // Hashed only when on, so every log before it keeps its UUID.
  Hasher ha, hb, hc;
  link::FirmwareDef{}.Hash(ha);
  def.Hash(hb);
  def.finish_moves = false;
  def.Hash(hc);
  EXPECT_NE(ha.value(), hb.value());
  EXPECT_EQ(ha.value(), hc.value());
}

TEST(Firmware, VelocityLevelZeroStops) {
  link::Firmware f(link::FirmwareDef{}, FieldGeometry{}, 0.6, 4.0, 0.065);
  f.Receive(link::Encode(FieldGeometry{}, Move({0.3, 0.3}, 0)));
  link::IrReadings none;
  none.fill(link::kIrNothing);
  const link::WheelSpeeds s = f.Update({{0.0, 0.0}, 0.0}, none, 1.0 / 240);
  EXPECT_EQ(s.left, 0.0);
  EXPECT_EQ(f.mode(), link::MoveMode::kIdle);
}

TEST(IrSensors, ReadTheBinsOfTheNearestObstacle) {
  const double size = 0.075, h = 0.5 * size;
  const Pose self{{0.0, 0.0}, 0.0};
  auto read = [&](Vec2 at) {
    const Pose ob{at, 0.0};
    return link::SenseIr(self, size, std::span(&ob, 1), size);
  };
  // Obstacle straight ahead, faces 4 cm apart: front sensors read 5 cm, others nothing.
  link::IrReadings r = read({2 * h + 0.04, 0.0});
  EXPECT_EQ(r[4], 0.05);
  EXPECT_EQ(r[5], 0.05);
  EXPECT_EQ(r[6], link::kIrNothing);
  EXPECT_EQ(r[7], link::kIrNothing);
  EXPECT_EQ(r[1], link::kIrNothing);  // the left-rear sensor looks sideways, past the obstacle
  r = read({2 * h + 0.08, 0.0});
  EXPECT_EQ(r[4], 0.10);
  r = read({2 * h + 0.15, 0.0});
  EXPECT_EQ(r[4], 0.20);
  r = read({2 * h + 0.25, 0.0});
  EXPECT_EQ(r[4], link::kIrNothing);
  // On the left, 7 cm away: the left sensors read 10 cm.
  r = read({0.0, 2 * h + 0.07});
  EXPECT_EQ(r[0], 0.10);
  EXPECT_EQ(r[1], 0.10);
  EXPECT_EQ(r[2], link::kIrNothing);
  EXPECT_EQ(r[3], link::kIrNothing);
  // Behind on the right: the back and right sensors.
  r = read({-(2 * h + 0.03), -0.03});
  EXPECT_EQ(r[7], 0.05);
  EXPECT_EQ(r[4], link::kIrNothing);
  // Rotating the robot rotates what it sees.
  const Pose turned{{0.0, 0.0}, kPi / 2};
  const Pose ob{{0.0, 2 * h + 0.04}, 0.3};
  r = link::SenseIr(turned, size, std::span(&ob, 1), size);
  EXPECT_EQ(r[4], 0.05);
  EXPECT_EQ(r[5], 0.05);
}

// A robot at `start` drives to `dest` past a parked robot in the way.
struct AvoidRun {
  bool touched = false;
  bool avoided = false;  // the firmware ran the Fig. 9 manoeuvre
  double final_distance = 0;
};
AvoidRun DriveAroundObstacle(bool avoid) {
  RobotSpec mover, parked;
  parked.team = 1;
  World w(WorldDef{}, {mover, parked});
  w.PlaceRobot(0, {{-0.4, 0.01}, 0.0});
  w.PlaceRobot(1, {{0.0, 0.0}, 0.0});
  w.OverrideWheels(1, link::WheelSpeeds{0.0, 0.0});
  link::RobotCommand c = Move({0.4, 0.0}, 5);
  c.avoid_obstacles = avoid;
  const link::Packet p = link::Encode(w.def().field, c);
  AvoidRun out;
  for (int i = 0; i < 600; ++i) {
    w.Send(0, p);
    w.StepFrame();
    out.touched |= w.RobotsTouching(0, 1);
    const link::MoveMode m = w.firmware(0).mode();
    out.avoided |= m == link::MoveMode::kAvoidTurn || m == link::MoveMode::kAvoidRun;
  }
  out.final_distance = Distance(w.robot(0).position, {0.4, 0.0});
  return out;
}

TEST(Firmware, Fig9AvoidanceGoesAroundTheObstacle) {
  const AvoidRun on = DriveAroundObstacle(true);
  EXPECT_TRUE(on.avoided);
  EXPECT_FALSE(on.touched);
  EXPECT_LT(on.final_distance, 0.02);
  const AvoidRun off = DriveAroundObstacle(false);
  EXPECT_FALSE(off.avoided);
  EXPECT_TRUE(off.touched);
}

TEST(Firmware, AvoidanceTurnsAwayFromTheCloserSide) {
  // Obstacle ahead and a little to the left: the robot must turn right (heading decreases).
  link::Firmware f(link::FirmwareDef{}, FieldGeometry{}, 0.6, 4.0, 0.065);
  link::RobotCommand c = Move({0.5, 0.0});
  c.avoid_obstacles = true;
  f.Receive(link::Encode(FieldGeometry{}, c));
  const Pose self = Aimed({0.0, 0.0}, c);
  const Pose ob{{0.11, 0.04}, 0.0};
  const link::IrReadings ir = link::SenseIr(self, 0.075, std::span(&ob, 1), 0.075);
  ASSERT_EQ(ir[4], 0.05);  // the front-left sensor reads closer than the front-right
  ASSERT_EQ(ir[5], 0.10);
  const link::WheelSpeeds s = f.Update(self, ir, 1.0 / 240);
  EXPECT_EQ(f.mode(), link::MoveMode::kAvoidTurn);
  EXPECT_GT(s.left, s.right);  // clockwise: to the right
  // Mirrored: obstacle to the right, turn left.
  link::Firmware g(link::FirmwareDef{}, FieldGeometry{}, 0.6, 4.0, 0.065);
  g.Receive(link::Encode(FieldGeometry{}, c));
  const Pose ob2{{0.11, -0.04}, 0.0};
  const link::WheelSpeeds s2 = g.Update(self, link::SenseIr(self, 0.075, std::span(&ob2, 1), 0.075), 1.0 / 240);
  EXPECT_EQ(g.mode(), link::MoveMode::kAvoidTurn);
  EXPECT_LT(s2.left, s2.right);
}

TEST(Firmware, NoAvoidanceForAnObstacleBeyondTheDestination) {
  link::Firmware f(link::FirmwareDef{}, FieldGeometry{}, 0.6, 4.0, 0.065);
  link::RobotCommand c = Move({0.05, 0.0});
  c.avoid_obstacles = true;
  f.Receive(link::Encode(FieldGeometry{}, c));
  const Pose self = Aimed({0.0, 0.0}, c);
  const Pose ob{{0.16, 0.0}, 0.0};  // 8.5 cm ahead, the destination only 5 cm ahead
  f.Update(self, link::SenseIr(self, 0.075, std::span(&ob, 1), 0.075), 1.0 / 240);
  EXPECT_EQ(f.mode(), link::MoveMode::kRun);
}

}  // namespace
}  // namespace soty::sim
