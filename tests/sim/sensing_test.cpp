// sim::SensingDef and sim::Camera: the host's camera rate, vision latency and dropped frames.
#include "soty/sim/sensing.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "soty/core/error.hpp"
#include "soty/link/command.hpp"

namespace soty::sim {
namespace {

constexpr double kFrame = 1.0 / 60.0;

// A world whose ball rolls along +x, so that every frame's truth differs.
World RollingWorld(const WorldDef& def) {
  World w(def, {RobotSpec{}});
  w.PlaceBall({-0.3, 0.0}, {0.5, 0.0});
  return w;
}

struct Seen {
  std::vector<double> host_time;
  std::vector<double> camera_time;
  std::vector<double> age;
  std::vector<bool> observed;
  std::vector<bool> taken;
  std::vector<bool> delivered;
};

Seen SenseFrames(const SensingDef& s, int frames, std::uint64_t seed = 7) {
  WorldDef def;
  def.sensing = s;
  def.seed = seed;
  World w = RollingWorld(def);
  Camera camera(s, def.frame_period, seed);
  Seen out;
  for (int i = 0; i < frames; ++i) {
    const SensedFrame f = camera.Sense(w);
    out.host_time.push_back(f.host->time);
    out.camera_time.push_back(f.camera->time);
    out.age.push_back(f.age);
    out.observed.push_back(f.observed);
    out.taken.push_back(f.taken);
    out.delivered.push_back(f.delivered);
    w.StepFrame();
  }
  return out;
}

TEST(SensingDef, DefaultsAreIdealAndRangesNameTheFlag) {
  SensingDef s;
  EXPECT_TRUE(s.IsIdeal());
  std::string why;
  EXPECT_TRUE(s.IsValid(&why));
  s.camera_period = -0.1;
  EXPECT_FALSE(s.IsValid(&why));
  EXPECT_NE(why.find("`camera_period`"), std::string::npos) << why;
  s = {};
  s.vision_latency = 2.0;
  EXPECT_FALSE(s.IsValid(&why));
  EXPECT_NE(why.find("`vision_latency`"), std::string::npos) << why;
  s = {};
  s.frame_drop = 0.95;
  EXPECT_FALSE(s.IsValid(&why));
  EXPECT_NE(why.find("`frame_drop`"), std::string::npos) << why;
  WorldDef w;
  w.sensing.frame_drop = 1.5;
  EXPECT_FALSE(w.IsValid(&why));
  EXPECT_THROW(Camera(w.sensing, kFrame, 1), UsageError);
}

TEST(SensingDef, HashedOnlyWhenSet) {
  WorldDef a, b;
  Hasher ha, hb;
  a.Hash(ha);
  b.Hash(hb);
  EXPECT_EQ(ha.value(), hb.value());
  b.sensing.vision_latency = 0.05;
  Hasher hc;
  b.Hash(hc);
  EXPECT_NE(ha.value(), hc.value());
}

TEST(Camera, IdealSensingShowsEveryFrameAtOnce) {
  const Seen s = SenseFrames({}, 30);
  for (int i = 0; i < 30; ++i) {
    EXPECT_TRUE(s.observed[i]);
    EXPECT_DOUBLE_EQ(s.host_time[i], s.camera_time[i]);
    EXPECT_EQ(s.age[i], 0.0);
  }
}

TEST(Camera, ASlowCameraIsHeldBetweenItsFrames) {
  SensingDef d;
  d.camera_period = 0.15;  // 9 frames of 1/60 s
  const Seen s = SenseFrames(d, 40);
  for (int i = 0; i < 40; ++i) {
    EXPECT_EQ(s.taken[i], i % 9 == 0) << i;
    EXPECT_TRUE(s.observed[i]) << i;  // not lost: the log has the camera's measurement
    EXPECT_NEAR(s.host_time[i], (i / 9) * 9 * kFrame, 1e-12) << i;
    EXPECT_NEAR(s.age[i], (i % 9) * kFrame, 1e-12) << i;
  }
}

TEST(Camera, LatencyDelaysWhatTheHostHas) {
  SensingDef d;
  d.vision_latency = 0.05;  // 3 frames
  const Seen s = SenseFrames(d, 20);
  for (int i = 3; i < 20; ++i) {
    EXPECT_TRUE(s.observed[i]);
    EXPECT_NEAR(s.host_time[i], (i - 3) * kFrame, 1e-12) << i;
    EXPECT_NEAR(s.age[i], 3 * kFrame, 1e-12) << i;
  }
  // Before the first frame arrives the host has the first one.
  EXPECT_EQ(s.host_time[0], 0.0);
  EXPECT_EQ(s.host_time[2], 0.0);
}

TEST(Camera, DeliveredMarksTheFramesInWhichANewPictureReachesTheHost) {
  // The paper preset's camera: a frame every 150 ms (9 frames), each 150 ms late. The host
  // has a new picture in frame 0 (the first, shown at once) and 9 frames after each one is
  // taken; SensingDef::control_on_frames decides only then.
  SensingDef d;
  d.camera_period = 0.15;
  d.vision_latency = 0.15;
  const Seen s = SenseFrames(d, 60);
  for (int i = 0; i < 60; ++i) {
    const bool arrives = i == 0 || (i >= 9 && i % 9 == 0);
    EXPECT_EQ(s.delivered[i], arrives) << i;
    if (arrives && i > 0) {
      EXPECT_NEAR(s.host_time[i], (i - 9) * kFrame, 1e-12) << i;
    }
  }
  // Ideal sensing: every frame is new.
  const Seen ideal = SenseFrames({}, 10);
  for (int i = 0; i < 10; ++i) EXPECT_TRUE(ideal.delivered[i]) << i;
}

TEST(SensingDef, ControlOnFramesIsHashedOnlyWhenOn) {
  WorldDef a;
  a.sensing.camera_period = 0.15;
  WorldDef b = a;
  b.sensing.control_on_frames = true;
  Hasher ha, hb, hc;
  a.Hash(ha);
  b.Hash(hb);
  EXPECT_NE(ha.value(), hb.value());
  WorldDef c = a;
  c.sensing.control_on_frames = false;
  c.Hash(hc);
  EXPECT_EQ(ha.value(), hc.value());
}

TEST(Camera, DroppedFramesAreSeededAndHeld) {
  SensingDef d;
  d.frame_drop = 0.3;
  const Seen a = SenseFrames(d, 600, 11), b = SenseFrames(d, 600, 11), c = SenseFrames(d, 600, 12);
  EXPECT_EQ(a.observed, b.observed);
  EXPECT_EQ(a.observed, a.taken);
  EXPECT_NE(a.observed, c.observed);
  int lost = 0;
  for (int i = 0; i < 600; ++i) {
    if (!a.observed[i]) {
      ++lost;
      ASSERT_GT(i, 0);  // the first frame is never lost
      EXPECT_EQ(a.host_time[i], a.host_time[i - 1]) << i;  // the host keeps the last one
    } else {
      EXPECT_EQ(a.host_time[i], a.camera_time[i]);
    }
  }
  EXPECT_GT(lost, 600 * 0.2);
  EXPECT_LT(lost, 600 * 0.4);
}

TEST(Camera, DropsDoNotChangeTheCameraNoise) {
  WorldDef def;
  def.position_noise = 0.01;
  def.seed = 5;
  World w1 = RollingWorld(def), w2 = RollingWorld(def);
  SensingDef drop;
  drop.frame_drop = 0.5;
  Camera c1({}, def.frame_period, 5), c2(drop, def.frame_period, 5);
  for (int i = 0; i < 50; ++i) {
    const SensedFrame f1 = c1.Sense(w1), f2 = c2.Sense(w2);
    EXPECT_EQ(f1.camera->ball.x, f2.camera->ball.x) << i;
    w1.StepFrame();
    w2.StepFrame();
  }
}

}  // namespace
}  // namespace soty::sim

namespace soty::sim {
namespace {

// A robot told to drive 0.8 m straight: by its true pose it arrives; by encoders whose left
// wheel reads 5% long it turns off course and misses.
Vec2 DriveAcross(bool encoders, double mismatch) {
  WorldDef def;
  def.encoder_pose = encoders;
  def.encoder_mismatch = mismatch;
  World w(def, {RobotSpec{}});
  w.PlaceRobot(0, {{-0.4, 0.0}, 0.0});
  w.PlaceBall({0.0, 0.4});
  link::RobotCommand c;
  c.destination = {0.4, 0.0};
  c.velocity_level = 5;
  c.avoid_obstacles = false;
  for (int i = 0; i < 240; ++i) {
    w.Send(0, link::Encode(def.field, c));
    w.StepFrame();
  }
  return w.robot(0).position;
}

TEST(EncoderPose, TruePoseArrivesAndAMismatchedEncoderDrifts) {
  const Vec2 exact = DriveAcross(false, 0.0), perfect_encoders = DriveAcross(true, 0.0),
             drifting = DriveAcross(true, 0.05);
  EXPECT_LT(Distance(exact, {0.4, 0.0}), 0.03);
  EXPECT_LT(Distance(perfect_encoders, exact), 0.01);
  EXPECT_GT(Distance(drifting, {0.4, 0.0}), 0.03);
  WorldDef bad;
  bad.encoder_mismatch = 0.5;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("encoder_mismatch"), std::string::npos);
}

// A robot driving into a wall: its wheels stop with the body (the drive takes its wheel speeds
// from the body's motion), so its encoders stop counting too. Before 2026-12-23 the encoders
// counted each physics step's acceleration from the stall, a·h per step (0.033 m/s here, a
// figure of the step size, not of the robot), and the odometry ran on through the wall.
TEST(EncoderPose, EncodersStopWithAWallStoppedBody) {
  WorldDef def;
  def.encoder_pose = true;
  World w(def, {RobotSpec{}});
  w.PlaceRobot(0, {{0.3, 0.0}, 0.0});
  w.PlaceBall({-0.3, 0.3});
  link::RobotCommand c;
  c.destination = {0.9, 0.0};  // behind the goal's back wall: the robot pushes the wall
  c.velocity_level = 7;
  c.avoid_obstacles = false;
  c.turn = false;
  for (int i = 0; i < 300; ++i) {  // 5 s, most of them against the wall
    w.Send(0, link::Encode(def.field, c));
    w.StepFrame();
  }
  EXPECT_LT(w.robot(0).position.x, 0.82);  // it stopped at the back of the goal
  EXPECT_LT(Distance(w.odometry(0).position, w.robot(0).position), 0.01);
}

}  // namespace
}  // namespace soty::sim
