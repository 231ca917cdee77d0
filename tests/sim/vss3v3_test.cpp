// The vss3v3 preset against FIRASim (issue 15): each row of the table in docs/simulator.md
// ("Presets"), measured on sim::World the way scripts/firasim_probe.py measures FIRASim and
// `soty-play serve` through their vision: robot from rest, braking, top and peak speed, turn
// on the spot, rolling ball, wall bounce, push, and the command-to-vision delay. Speeds are
// position differences over two frames (one at the wall bounce) over the frames' times; the
// command goes out right after a frame is seen, and times count from that frame. Each check is
// within 15% of FIRASim's figure (restitution within 0.1, delay within one frame), as the
// issue asks; the tighter checks beside them pin soty's own figures.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "soty/sim/world.hpp"

namespace soty::sim {
namespace {

constexpr double kWheelRadius = 0.02;  // metres: FIRASim's wheel rad/s times this is m/s
constexpr double kFrame = 1.0 / 60.0;

// FIRASim's figures (issue 15's table).
constexpr double kFiraTopSpeed = 0.80;     // m/s at 40 rad/s
constexpr double kFiraPeakSpeed = 0.95;    // m/s at 60 rad/s and above
constexpr double kFiraT90 = 0.61;          // s to 90% of 0.8 m/s from rest
constexpr double kFiraRamp = 1.25;         // m/s^2
constexpr double kFiraBrake = 0.13;        // s from 0.8 m/s to below 10% of it
constexpr double kFiraTurn = 4.7;          // rad/s at wheels -10/+10 rad/s
constexpr double kFiraBallAt100ms = 0.70;  // m/s, 0.1 s after being given 1.0 m/s
constexpr double kFiraRolling = 0.075;     // m/s^2 after that
constexpr double kFiraRestitution = 0.32;  // 0.75 m/s in, 0.24 m/s out
constexpr double kFiraPush = 0.51;         // m/s, a still ball hit by a robot at 0.5 m/s
constexpr double kFiraDelay = 0.034;       // s, command to vision

void ExpectWithin15(double soty, double firasim, const char* what) {
  std::printf("%-28s soty %.4f  FIRASim %.4f\n", what, soty, firasim);
  EXPECT_NEAR(soty, firasim, 0.15 * firasim) << what << ": soty " << soty << ", FIRASim " << firasim;
}

struct Sample {
  double t;      // seconds from the reference frame, at the middle of the frame interval
  Vec2 v;        // m/s over the interval
  double speed;  // m/s
  double turn;   // rad/s over the interval (robots)
};

class Rig {
 public:
  Rig() : world_(WorldDef::Preset(FieldGeometry::Vss3v3()), Robots()) {
    world_.PlaceBall({0.6, 0.55});
    world_.PlaceRobot(0, {{0.0, 0.0}, 0.0});
    Wheels(0, 0);
    Run(10);
  }
  static std::vector<RobotSpec> Robots() {
    RobotSpec r;
    r.def = RobotDef::Preset(FieldGeometry::Vss3v3());
    return {r};
  }
  World& world() { return world_; }
  void Wheels(double left_rad_s, double right_rad_s) {
    world_.OverrideWheels(0, link::WheelSpeeds{left_rad_s * kWheelRadius, right_rad_s * kWheelRadius});
  }
  // Steps `frames` frames; returns the snapshots seen, the current one (the reference,
  // time 0) first.
  std::vector<Snapshot> Run(int frames) {
    std::vector<Snapshot> out(1);
    world_.Observe(&out[0]);
    for (int i = 0; i < frames; ++i) {
      world_.StepFrame();
      out.emplace_back();
      world_.Observe(&out.back());
    }
    return out;
  }

 private:
  World world_;
};

// Over `span` frames, as the probe does (two; one at the wall bounce). robot < 0: the ball.
std::vector<Sample> Samples(const std::vector<Snapshot>& s, int robot, std::size_t span = 2) {
  std::vector<Sample> out;
  for (std::size_t i = span; i < s.size(); ++i) {
    const Snapshot& p = s[i - span];
    const double dt = s[i].time - p.time;
    const Vec2 a = robot < 0 ? p.ball : p.robots[robot].position;
    const Vec2 b = robot < 0 ? s[i].ball : s[i].robots[robot].position;
    double turn = 0;
    if (robot >= 0)
      turn = std::remainder(s[i].robots[robot].heading - p.robots[robot].heading,
                            2 * std::numbers::pi) / dt;
    const Vec2 v = (b - a) * (1.0 / dt);
    out.push_back({0.5 * (s[i].time + p.time) - s[0].time, v, v.Norm(), turn});
  }
  return out;
}

// First time the speed reaches `level` going up (up) or down, interpolated between samples.
double Crossing(const std::vector<Sample>& s, double level, bool up) {
  for (std::size_t i = 1; i < s.size(); ++i) {
    const bool hit = up ? s[i].speed >= level : s[i].speed <= level;
    if (hit) {
      const double f = (level - s[i - 1].speed) / (s[i].speed - s[i - 1].speed);
      return s[i - 1].t + f * (s[i].t - s[i - 1].t);
    }
  }
  return 1e9;
}

// Least-squares line speed = a + b t over the samples `keep` accepts.
template <typename Keep>
std::pair<double, double> Fit(const std::vector<Sample>& s, Keep keep) {
  double n = 0, st = 0, sv = 0, stt = 0, stv = 0;
  for (const Sample& x : s)
    if (keep(x)) {
      n += 1;
      st += x.t;
      sv += x.speed;
      stt += x.t * x.t;
      stv += x.t * x.speed;
    }
  const double b = (n * stv - st * sv) / (n * stt - st * st);
  return {(sv - b * st) / n, b};
}

template <typename Get>
double MeanOver(const std::vector<Sample>& s, double from, double to, Get get) {
  double sum = 0;
  int n = 0;
  for (const Sample& x : s)
    if (x.t >= from && x.t <= to) {
      sum += get(x);
      ++n;
    }
  return n ? sum / n : 0.0;
}

TEST(Vss3v3Preset, PresetsAreValidAndMirosotKeepsThePapersRobots) {
  std::string why;
  EXPECT_TRUE(WorldDef::Preset(FieldGeometry::Vss3v3()).IsValid(&why)) << why;
  EXPECT_TRUE(RobotDef::Preset(FieldGeometry::Vss3v3()).IsValid(&why)) << why;
  // mirosot96's preset is the defaults (the paper's robots and ball, no link delay).
  Hasher a, b, c, d;
  WorldDef::Preset(FieldGeometry::Mirosot96()).Hash(a);
  WorldDef{}.Hash(b);
  EXPECT_EQ(a.value(), b.value());
  RobotDef::Preset(FieldGeometry::Mirosot96()).Hash(c);
  RobotDef{}.Hash(d);
  EXPECT_EQ(c.value(), d.value());
  EXPECT_EQ(WorldDef{}.CommandDelayFrames(), 0);
  EXPECT_EQ(WorldDef::Preset(FieldGeometry::Vss3v3()).CommandDelayFrames(), 2);
  // ApplyPreset keeps the team's top speed and the game's own settings.
  RobotDef r;
  r.max_wheel_speed = 0.7;
  r.ApplyPreset(FieldGeometry::Vss3v3());
  EXPECT_EQ(r.max_wheel_speed, 0.7);
  EXPECT_EQ(r.max_wheel_acceleration, 1.25);
  WorldDef w;
  w.position_noise = 0.002;
  w.ApplyPreset(FieldGeometry::Vss3v3());
  EXPECT_EQ(w.position_noise, 0.002);
  EXPECT_EQ(w.field.name, "vss3v3");
  // A bad motor response is named.
  RobotDef bad = RobotDef::Preset(FieldGeometry::Vss3v3());
  bad.wheel_peak_command = 0.5;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("wheel_peak_command"), std::string::npos) << why;
}

TEST(Vss3v3Preset, TheWorldsRobotsAndBallAreTheLeaguesHardware) {
  // One place for the league's sizes and braking (link::HardwareOf), which the live host
  // takes without the physics.
  for (const FieldGeometry& f : {FieldGeometry::Mirosot96(), FieldGeometry::Vss3v3()}) {
    const link::LeagueHardware h = link::HardwareOf(f);
    const WorldDef w = WorldDef::Preset(f);
    EXPECT_EQ(w.robot_size, h.robot_size) << f.name;
    EXPECT_EQ(w.ball_radius, h.ball_radius) << f.name;
    EXPECT_EQ(w.wheel_track, h.wheel_track) << f.name;
    EXPECT_EQ(RobotDef::Preset(f).max_wheel_deceleration, h.max_wheel_deceleration) << f.name;
  }
  EXPECT_EQ(WorldDef::Preset(FieldGeometry::Mirosot96()).ball_radius, WorldDef{}.ball_radius);
}

TEST(Vss3v3Preset, MotorResponse) {
  const RobotDef r = RobotDef::Preset(FieldGeometry::Vss3v3());
  EXPECT_DOUBLE_EQ(r.Response(0.5), 0.5);
  EXPECT_DOUBLE_EQ(r.Response(-0.8), -0.8);
  EXPECT_DOUBLE_EQ(r.Response(1.2), 0.95);
  EXPECT_DOUBLE_EQ(r.Response(2.0), 0.95);
  EXPECT_NEAR(r.Response(1.0), 0.875, 1e-12);
  const RobotDef m;  // mirosot96: no saturation below the clamp
  EXPECT_EQ(m.Response(0.55), 0.55);
}

// Rows "robot top speed", "acceleration from rest", "braking", "delay": 40 rad/s from rest
// for 1.0 s, then 0.
TEST(Vss3v3Preset, RobotFromRestAndBraking) {
  Rig rig;
  rig.world().PlaceRobot(0, {{-0.6, -0.3}, 0.0});
  rig.Wheels(0, 0);
  rig.Run(5);
  rig.Wheels(40, 40);
  const std::vector<Sample> run = Samples(rig.Run(60), 0);
  const double t90 = Crossing(run, 0.9 * 0.8, true);
  ExpectWithin15(t90, kFiraT90, "time to 90% of 0.8 m/s");
  const auto [a, b] = Fit(run, [](const Sample& x) { return x.speed > 0.1 && x.speed < 0.7; });
  ExpectWithin15(b, kFiraRamp, "ramp");
  const double delay = -a / b;
  std::printf("%-28s soty %.4f  FIRASim %.4f\n", "delay", delay, kFiraDelay);
  EXPECT_NEAR(delay, kFiraDelay, kFrame) << "delay (ramp's intercept)";
  const double top = MeanOver(run, t90 + 0.15, 1.0, [](const Sample& x) { return x.speed; });
  ExpectWithin15(top, kFiraTopSpeed, "top speed at 40 rad/s");
  EXPECT_NEAR(top, kFiraTopSpeed, 0.01);
  rig.Wheels(0, 0);
  const std::vector<Sample> brake = Samples(rig.Run(30), 0);
  ExpectWithin15(Crossing(brake, 0.1 * 0.8, false), kFiraBrake, "braking to 10%");
  EXPECT_LT(brake.back().speed, 1e-3);
}

// Row "robot top speed": peak 0.95 m/s at 60 rad/s and above.
TEST(Vss3v3Preset, PeakSpeed) {
  for (double rad_s : {60.0, 80.0}) {
    Rig rig;
    rig.world().PlaceRobot(0, {{-0.65, 0.3}, 0.0});
    rig.Wheels(0, 0);
    rig.Run(5);
    rig.Wheels(rad_s, rad_s);
    const std::vector<Sample> run = Samples(rig.Run(66), 0);
    const double peak = MeanOver(run, 0.9, 1.1, [](const Sample& x) { return x.speed; });
    ExpectWithin15(peak, kFiraPeakSpeed, "peak speed");
    EXPECT_NEAR(peak, kFiraPeakSpeed, 0.01) << rad_s;
  }
}

// Row "turn on the spot": wheels -10/+10 rad/s.
TEST(Vss3v3Preset, TurnOnTheSpot) {
  Rig rig;
  rig.Wheels(-10, 10);
  const std::vector<Snapshot> s = rig.Run(90);
  const std::vector<Sample> run = Samples(s, 0);
  const double rate = MeanOver(run, 0.5, 1.5, [](const Sample& x) { return x.turn; });
  ExpectWithin15(rate, kFiraTurn, "turn rate");
  EXPECT_NEAR(rate, kFiraTurn, 0.05);
  EXPECT_LT(Distance(s.back().robots[0].position, {0, 0}), 0.005) << "turns on the spot";
}

// Row "ball given 1.0 m/s": slides to 0.70 m/s within 0.1 s, then rolls at about 0.075 m/s^2.
TEST(Vss3v3Preset, RollingBall) {
  Rig rig;
  rig.world().PlaceRobot(0, {{0.5, 0.5}, 0.0});
  rig.Run(2);
  rig.world().PlaceBall({-0.6, -0.45}, {1.0, 0.0});
  const std::vector<Sample> run = Samples(rig.Run(78), -1);
  const double at100 = MeanOver(run, 0.09, 0.11, [](const Sample& x) { return x.speed; });
  ExpectWithin15(at100, kFiraBallAt100ms, "ball 0.1 s after 1.0 m/s");
  const auto [a, b] = Fit(run, [](const Sample& x) { return x.t >= 0.15 && x.t <= 1.25; });
  ExpectWithin15(-b, kFiraRolling, "rolling deceleration");
  // FIRASim: 0.705 to 0.618 m/s over 1.15 s.
  EXPECT_NEAR(a + b * 0.1, 0.705, 0.05);
  EXPECT_NEAR(a + b * 1.25, 0.618, 0.05);
}

// Row "ball against a wall at 0.75 m/s": restitution from the speeds before and after.
TEST(Vss3v3Preset, WallBounce) {
  Rig rig;
  rig.world().PlaceRobot(0, {{-0.5, -0.5}, 0.0});
  rig.Run(2);
  rig.world().PlaceBall({0.3, 0.40}, {0.0, 1.07});  // slides to about 0.75 m/s, then the wall
  const std::vector<Sample> run = Samples(rig.Run(60), -1, 1);
  std::size_t b = 0;
  while (b < run.size() && run[b].v.y >= 0) ++b;
  ASSERT_GE(b, 5u);
  ASSERT_LT(b + 4, run.size());
  const double in = (run[b - 4].v.y + run[b - 3].v.y + run[b - 2].v.y) / 3;
  const double out = -(run[b + 1].v.y + run[b + 2].v.y + run[b + 3].v.y) / 3;
  std::printf("%-28s in %.4f out %.4f restitution %.4f\n", "wall", in, out, out / in);
  EXPECT_NEAR(in, 0.75, 0.05);
  EXPECT_NEAR(out / in, kFiraRestitution, 0.1);
  EXPECT_NEAR(out / in, kFiraRestitution, 0.03);
}

// Row "robot driving at 0.5 m/s into a still ball": the ball's speed as it leaves.
TEST(Vss3v3Preset, PushAStillBall) {
  Rig rig;
  rig.world().PlaceRobot(0, {{-0.55, 0.2}, 0.0});
  rig.world().PlaceBall({-0.3, 0.2});
  rig.Wheels(0, 0);
  rig.Run(5);
  rig.Wheels(25, 25);
  const std::vector<Sample> run = Samples(rig.Run(90), -1);
  std::size_t c = 0;
  while (c < run.size() && run[c].speed < 0.02) ++c;
  ASSERT_LT(c, run.size());
  // The ball's mean speed from 0.05 s to 0.35 s after it starts to move.
  const double t = run[c].t;
  const double leave = MeanOver(run, t + 0.05, t + 0.35, [](const Sample& x) { return x.speed; });
  ExpectWithin15(leave, kFiraPush, "ball pushed at 0.5 m/s");
  // Carried along, not kicked: never much faster than the robot.
  for (const Sample& x : run) EXPECT_LT(x.speed, 0.6) << x.t;
}

// The link's delay holds commands, in order, for the game runner's packets too.
TEST(Vss3v3Preset, TheLinkDelaysCommandsByWholeFrames) {
  Rig rig;
  rig.Wheels(20, 20);
  rig.Run(2);  // two frames in the link
  EXPECT_EQ(rig.world().wheels(0).left, 0.0);
  rig.Wheels(-20, -20);  // a later command does not overtake the first
  rig.Run(1);
  EXPECT_GT(rig.world().wheels(0).left, 0.0);
  rig.Run(2);
  EXPECT_LT(rig.world().wheels(0).left, rig.world().wheels(0).right + 1e-12);
  EXPECT_LT(rig.world().robot_velocity(0).x, 0.1);
}

}  // namespace
}  // namespace soty::sim
