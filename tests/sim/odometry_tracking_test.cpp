// link::OdometryTracker against sim::World's dead reckoning (WorldDef::encoder_pose): the
// host that replays the encoders over what its camera sees keeps the pose the firmware
// believes, and destinations sent in that frame bring the robot where the host meant.
#include <gtest/gtest.h>

#include <vector>

#include "soty/link/command.hpp"
#include "soty/link/odometry.hpp"
#include "soty/sim/world.hpp"

namespace soty::sim {
namespace {

WorldDef PaperEncoders() {
  WorldDef def;
  def.encoder_pose = true;
  def.turn_efficiency = 0.94;   // game::kPaperTurnEfficiency
  def.encoder_mismatch = 0.01;  // game::kPaperEncoderMismatch
  return def;
}

struct Tour {
  double worst_miss = 0.0;        // m: the farthest the robot stopped from a waypoint
  double drift = 0.0;             // m: odometry against the true pose at the end
  double tracker_position = 0.0;  // m: the tracker's believed position against the odometry's
  double tracker_heading = 0.0;   // rad
};

// Robot `team` driven round a tour of waypoints, one move each, the host seeing its true pose
// every 9 frames (0.15 s, as the paper's camera); `shift` sends each waypoint in the believed
// frame of the tracker.
constexpr int kObserveEvery = 9;
Tour DriveTour(bool shift, int team) {
  const WorldDef def = PaperEncoders();
  RobotSpec spec;
  spec.team = team;
  World w(def, {spec});
  w.PlaceRobot(0, {{-0.4, 0.0}, 0.0});
  w.PlaceBall({0.62, 0.42});  // in a corner, out of the tour's way
  link::OdometryTracker tracker(
      link::EncoderCalibration{def.wheel_track, def.turn_efficiency,
                               def.encoder_mismatch});
  tracker.Reset(w.time());
  // Away from the walls, which would stall the wheels (the encoders count the wheels' turning,
  // the camera sees no motion: a drift no host can replay).
  const std::vector<Vec2> waypoints = {{0.3, 0.0},   {0.3, 0.2},   {-0.3, -0.2}, {0.0, 0.2},
                                       {0.3, -0.2},  {-0.3, 0.15}, {-0.1, -0.2}, {0.25, 0.15},
                                       {-0.25, 0.0}, {0.2, -0.15}, {-0.1, 0.2},  {0.1, 0.0}};
  Tour out;
  for (const Vec2& p : waypoints) {
    link::RobotCommand c;
    c.destination = p;
    c.velocity_level = 5;
    c.avoid_obstacles = false;
    for (int i = 0; i < 300; ++i) {
      if (w.frame() % kObserveEvery == 0) tracker.Observe(w.time(), w.robot(0));
      w.Send(0, link::Encode(def.field, shift ? tracker.Shift(c) : c));
      w.StepFrame();
    }
    out.worst_miss = std::max(out.worst_miss, Distance(w.robot(0).position, p));
  }
  tracker.Observe(w.time(), w.robot(0));
  out.drift = Distance(w.odometry(0).position, w.robot(0).position);
  out.tracker_position = Distance(tracker.believed().position, w.odometry(0).position);
  out.tracker_heading = std::abs(WrapAngle(tracker.believed().heading - w.odometry(0).heading));
  return out;
}

TEST(OdometryTracking, TheHostKeepsTheFirmwaresBelievedPose) {
  for (int team : {0, 1}) {
    const Tour t = DriveTour(false, team);
    EXPECT_GT(t.drift, 0.05) << team;  // the encoders drift off over the tour
    EXPECT_LT(t.tracker_position, 0.01) << team;
    EXPECT_LT(t.tracker_heading, 0.02) << team;
  }
}

TEST(OdometryTracking, DestinationsInTheBelievedFrameArrive) {
  for (int team : {0, 1}) {
    const Tour plain = DriveTour(false, team), shifted = DriveTour(true, team);
    EXPECT_GT(plain.worst_miss, 0.05) << team;
    EXPECT_LT(shifted.worst_miss, 0.02) << team;
  }
}

TEST(OdometryTracking, NothingToDoBeforeTheFirstFrameOrWithoutDrift) {
  link::OdometryTracker t(link::EncoderCalibration{0.065, 1.0, 0.0});
  EXPECT_FALSE(t.tracking());
  EXPECT_EQ(t.ToBelieved({0.3, -0.2}).x, 0.3);
  t.Reset(1.0);
  t.Observe(0.5, {{0.1, 0.1}, 0.3});  // taken before the placement: ignored
  EXPECT_FALSE(t.tracking());
  t.Observe(1.0, {{0.1, 0.1}, 0.3});
  t.Observe(1.15, {{0.15, 0.12}, 0.5});
  ASSERT_TRUE(t.tracking());
  // Ideal encoders follow the body: the destination stays where it is (up to the arc model).
  const Vec2 d = t.ToBelieved({0.4, -0.2});
  EXPECT_NEAR(d.x, 0.4, 0.005);
  EXPECT_NEAR(d.y, -0.2, 0.005);
}

}  // namespace
}  // namespace soty::sim
