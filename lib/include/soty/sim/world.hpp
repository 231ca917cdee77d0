#pragma once
// A top-down Box2D 2.4 world for one-on-one (or solo) robot soccer: zero gravity, walls from
// FieldGeometry::Outline() (45-degree corner blocks, goals with depth), a golf ball and square
// differential-drive robots with no sideways skid. Stepped synchronously (no wall clock) in
// frames of `frame_period`, each `substeps` physics steps; deterministic for a seed.
// Each robot runs its own firmware (firmware.hpp) on the packets the host sends it.
// See docs/simulator.md for every parameter.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "soty/core/hash.hpp"
#include "soty/core/options.hpp"
#include "soty/geometry/field.hpp"
#include "soty/link/command.hpp"
#include "soty/link/firmware.hpp"

namespace soty::sim {

/// One robot's drive. The paper's two teams differed only by gear ratio: a fast and a slow one.
/// A wheel command (m/s of track speed: FIRASim's rad/s times its 0.02 m wheel radius) is first
/// clamped to max_wheel_speed, then passed through the motor's response (met exactly up to
/// wheel_linear_speed, then rising linearly to wheel_peak_speed at wheel_peak_command and
/// flat beyond), then reached within the acceleration limits.
struct RobotDef {
  double max_wheel_speed = 0.6;        ///< m/s, each wheel's top command (velocity level 7)
  double max_wheel_acceleration = 4.0; ///< m/s^2, each wheel's limit while speeding up
  double max_wheel_deceleration = 4.0; ///< m/s^2, each wheel's limit while slowing down
  double wheel_linear_speed = 0.0;     ///< m/s: commands up to this are met exactly; 0 = every
                                       ///< command up to max_wheel_speed is (no saturation)
  double wheel_peak_speed = 0.0;       ///< m/s, the motor's top speed (with wheel_linear_speed)
  double wheel_peak_command = 0.0;     ///< m/s, the command at which wheel_peak_speed is reached
  double mass = 0.5;                   ///< kg
  /// The track speed a (clamped) command of `command` m/s settles at (m/s, signed).
  double Response(double command) const;
  /// Everything but max_wheel_speed (the team's gearing) from the field's league preset:
  /// mirosot96 the paper's robots (these defaults), vss3v3 FIRASim's default robot.
  void ApplyPreset(const FieldGeometry& field);
  /// The preset's robot; for vss3v3 max_wheel_speed is the command of the peak (1.2 m/s).
  static RobotDef Preset(const FieldGeometry& field);
  /// Feeds every field into `h` (the configuration UUID of a log), as its table
  /// (soty::opt::Table, below) says: a field missing from the table fails to compile.
  void Hash(Hasher& h) const;
  bool IsValid(std::string* why) const;
};

struct RobotSpec {
  int team = 0;  ///< 0 or 1
  int id = 0;    ///< id within the team
  RobotDef def;
};

/// The camera noise the simulator takes (WorldDef::position_noise, heading_noise), as every
/// app's --position-noise and --heading-noise: "" when both are in range, else the message
/// (naming the flag and the range, in metres and radians).
inline constexpr double kMaxPositionNoise = 0.05;  ///< metres, std dev
inline constexpr double kMaxHeadingNoise = 0.5;    ///< radians, std dev
std::string CameraNoiseProblem(double position_noise, double heading_noise);

/// What the host's sensing does to the world it sees besides the camera's noise
/// (WorldDef::position_noise, heading_noise) and the radio link's latency
/// (WorldDef::command_delay): a camera slower than the simulation, a vision pipeline that
/// delivers each camera frame late, and camera frames lost on the way (docs/simulator.md,
/// "Sensing"; sim::Camera plays it out). The defaults: the host sees every simulation frame at
/// once, the game as it always was.
inline constexpr double kMaxCameraPeriod = 1.0;   ///< seconds
inline constexpr double kMaxVisionLatency = 1.0;  ///< seconds
inline constexpr double kMaxFrameDrop = 0.9;      ///< probability

struct SensingDef {
  /// Seconds between camera frames; 0 = one camera frame every simulation frame. A camera
  /// frame is taken in the first simulation frame at or after each multiple of it.
  double camera_period = 0.0;
  /// Seconds from a camera frame being taken to the host having it (whole simulation frames,
  /// rounded); the host keeps acting on the last frame it has.
  double vision_latency = 0.0;
  /// Probability in [0, kMaxFrameDrop] that a camera frame is lost (seeded); the host keeps
  /// the last one. The first camera frame of a game is never lost.
  double frame_drop = 0.0;
  /// true: the host's control loop runs at the camera's rate, as a host that computes and
  /// sends a command only when a camera frame reaches it (game::RunGame); between frames the
  /// robots carry on with the last command. false: the host decides and sends every
  /// simulation frame (on the last frame it has). Makes no difference with an ideal camera.
  bool control_on_frames = false;
  /// true, with WorldDef::encoder_pose: each host keeps its robots' dead reckoning from the
  /// camera (link::OdometryTracker, calibrated with the world's turn_efficiency,
  /// encoder_mismatch and wheel_track) and sends destinations in the robot's believed frame,
  /// as game::RunGame does for both teams. false: destinations in the field's frame. Nothing
  /// changes without encoder_pose.
  bool track_odometry = false;
  /// True when the host sees every simulation frame at once (the defaults).
  bool IsIdeal() const { return camera_period == 0 && vision_latency == 0 && frame_drop == 0; }
  /// Feeds every field into `h` (as its table says: a field missing from the table fails to compile).
  void Hash(Hasher& h) const;
  /// The ranges, each message naming its flag (--camera-period, --vision-latency,
  /// --frame-drop) as every app takes them.
  bool IsValid(std::string* why) const;
};

struct WorldDef {
  FieldGeometry field;                ///< preset mirosot96 (default) or vss3v3
  double frame_period = 1.0 / 60.0;   ///< seconds per frame (camera and host rate)
  int substeps = 2;                   ///< physics steps per frame: step = frame_period / substeps
  int velocity_iterations = 6;        ///< Box2D solver iterations per step
  int position_iterations = 2;        ///< Box2D solver iterations per step
  double ball_radius = 0.02135;       ///< metres (golf ball, 42.7 mm diameter)
  double ball_mass = 0.046;           ///< kg
  double ball_rolling_drag = 0.05;    ///< m/s^2, constant rolling deceleration
  double ball_linear_damping = 0.1;   ///< 1/s, speed-proportional loss (Box2D linear damping)
  double ball_restitution = 0.5;      ///< dimensionless, ball against the walls (robots do
                                      ///< not bounce off walls or each other: 0)
  double ball_robot_restitution = 0.5;  ///< dimensionless, ball against robots
  /// m/s^2: a ball set moving without spin (PlaceBall with a velocity, e.g. a FIRASim
  /// replacement) slides at this deceleration until it rolls; 0 = it rolls at once.
  double ball_sliding_deceleration = 0.0;
  double ball_roll_fraction = 5.0 / 7.0;  ///< dimensionless: the slide ends at this fraction of
                                          ///< the speed the ball was set moving at (5/7 for a
                                          ///< solid sphere)
  double ball_friction = 0.2;         ///< dimensionless Coulomb coefficient at contacts
  double robot_size = 0.075;          ///< metres, side of the square robot
  double wheel_track = 0.065;         ///< metres, distance between the two wheels (tracks)
  double turn_efficiency = 1.0;       ///< dimensionless: the turn rate the wheels give over the
                                      ///< ideal (right - left) / wheel_track (wheel slip)
  /// true: each robot's firmware steers by dead reckoning from its wheel encoders (the wheels'
  /// speeds integrated with the nominal wheel_track, so wheel slip, turn_efficiency < 1, and
  /// pushing make it drift), reset to the true pose whenever the referee places the robot;
  /// false: by its true pose (no drift, the default).
  bool encoder_pose = false;
  /// dimensionless, with encoder_pose: the left wheel's encoder reads this fraction more than
  /// the wheel travels (wheels of unequal diameter), so dead reckoning turns off course; every
  /// robot of both teams alike. The symmetry that swaps the teams is the half turn about the
  /// centre spot (each team's own frame), which keeps a robot's handedness: a team 1 robot
  /// with the mirror error would be another robot, and made the paper preset's control lean
  /// -0.04 goals a game against team 0 (docs/edge.md section 17)
  double encoder_mismatch = 0.0;
  /// seconds the radio link takes: a Send or OverrideWheels acts this much later (whole
  /// frames, rounded). 0: a command sent after Observe acts from the next StepFrame's start.
  double command_delay = 0.0;
  double robot_friction = 0.3;        ///< dimensionless Coulomb coefficient at contacts
  double position_noise = 0.0;        ///< metres, std dev of observed x and y (ball, robots)
  double heading_noise = 0.0;         ///< radians, std dev of observed robot headings
  std::uint64_t seed = 0;             ///< seeds the observation noise (and the frame drops)
  SensingDef sensing;                 ///< camera rate, vision latency, dropped frames
  link::FirmwareDef firmware;               ///< the robots' on-board behaviours

  /// Feeds every field into `h` (the configuration UUID of a log), as its table
  /// (soty::opt::Table, below) says: a field missing from the table fails to compile.
  void Hash(Hasher& h) const;
  double PhysicsStep() const { return frame_period / substeps; }  ///< seconds
  static WorldDef Default() { return WorldDef{}; }
  /// Sets `field` and the league's physics (ball, walls, robot size and track, the link's
  /// delay): mirosot96 the paper's (these defaults), vss3v3 calibrated to FIRASim (docs/
  /// simulator.md, "Presets"). Frame period, solver, noise, seed and firmware are kept.
  void ApplyPreset(const FieldGeometry& field);
  static WorldDef Preset(const FieldGeometry& field);
  int CommandDelayFrames() const;  ///< command_delay in whole frames
  bool IsValid(std::string* why) const;
};

/// What the overhead camera sees in one frame (with noise when configured).
struct Snapshot {
  double time = 0.0;          ///< seconds since the world's start
  Vec2 ball;                  ///< metres
  std::vector<Pose> robots;   ///< shape = [K], metres / radians
};

class World {
 public:
  /// Throws UsageError if def or a robot's def is invalid. Robot k is robots[k] whatever
  /// `reverse_body_order`, which only creates the Box2D bodies last robot first: Box2D's
  /// solver visits bodies and contacts in creation order and, with the few iterations used
  /// here, does not converge where robots shove each other and the ball, so the order decides
  /// part of every such contest (the robot created first wins it more often; docs/simulator.md
  /// "Body order"). game::GameConfig::first_body_team uses it to balance tournaments.
  World(const WorldDef& def, std::vector<RobotSpec> robots, bool reverse_body_order = false);
  ~World();
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  const WorldDef& def() const;
  int num_robots() const;
  const RobotSpec& robot_spec(int k) const;
  std::int64_t frame() const;  ///< frames stepped so far
  double time() const;         ///< seconds: frame() * frame_period

  /// The host's radio link: robot k's firmware receives (and decodes) the packet.
  void Send(int k, const link::Packet& packet);
  /// Bypasses robot k's firmware with fixed wheel targets (tests, scripted robots);
  /// nullopt hands control back to the firmware. Throws UsageError for non-finite targets.
  void OverrideWheels(int k, std::optional<link::WheelSpeeds> targets);
  /// Advances one frame: firmware ticks, wheel limits, `substeps` physics steps.
  void StepFrame();
  /// Box2D's own timing of its last physics step (b2Profile's phases summed, milliseconds; the
  /// wall clock's microseconds, so a fast step reads 0 even when timed): 0 while lib sim keeps
  /// Box2D's wall-clock timers off (lib/src/sim/world.cpp), as it should.
  double Box2DProfileMs() const;

  /// A disabled robot is out of play: it touches nothing and no IR sensor sees it (FIRASim's
  /// `turnon` false). Robots start enabled.
  void SetRobotEnabled(int k, bool enabled);
  bool robot_enabled(int k) const;

  // Ground truth.
  Vec2 ball() const;                ///< metres
  Vec2 ball_velocity() const;       ///< m/s
  Pose robot(int k) const;          ///< metres, radians
  Vec2 robot_velocity(int k) const; ///< m/s
  double robot_angular_velocity(int k) const;  ///< rad/s
  link::WheelSpeeds wheels(int k) const;  ///< m/s, the wheel speeds now (after acceleration limits)
  const link::Firmware& firmware(int k) const;
  /// The pose robot k's firmware steers by (metres, radians): its dead reckoning with
  /// WorldDef::encoder_pose, else its true pose.
  Pose odometry(int k) const;
  /// Robot k's IR readings now (other robots are the obstacles).
  link::IrReadings ReadIr(int k) const;
  /// True while robots a and b touch.
  bool RobotsTouching(int a, int b) const;

  /// The camera's view: truth plus Gaussian noise (seeded) when position_noise or
  /// heading_noise are set. Fills *out (reusing its storage).
  void Observe(Snapshot* out);

  // The referee's hands. Throw UsageError for a non-finite position, velocity or heading
  // (Box2D would take it and spread NaN through the world).
  void PlaceBall(Vec2 position, Vec2 velocity = {});  ///< metres, m/s
  void PlaceRobot(int k, const Pose& pose);           ///< stops it and resets its firmware
  /// While held, every robot's wheels are stopped (the referee is placing or waiting).
  void SetHeld(bool held);
  bool held() const;
  /// Times the ball was found outside the walls after a frame and put back (see
  /// docs/simulator.md: the world steps without continuous collision).
  std::int64_t ball_rescues() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace soty::sim

namespace soty {

template <>
struct opt::Table<sim::RobotDef> {
  using S = sim::RobotDef;
  // The motor's response and braking (issue 15) only when they differ from the drive before
  // them (braking at the acceleration limit, every command met), so that the games of that
  // drive keep the UUIDs they had, and scripts/make-datasets.sh regenerates the shipped data.
  static constexpr bool Motor(const S& r) {
    return r.max_wheel_deceleration != r.max_wheel_acceleration || r.wheel_linear_speed != 0.0 ||
           r.wheel_peak_speed != 0.0 || r.wheel_peak_command != 0.0;
  }
  static constexpr std::array kEntries = {
      opt::Real(&S::max_wheel_speed, "max_wheel_speed", "m/s", opt::OpenLo(0, 10),
                "Each wheel's top command (velocity level 7)"),
      opt::Real(&S::max_wheel_acceleration, "max_wheel_acceleration", "m/s^2",
                opt::OpenLo(0, 100),
                "Each wheel's limit while speeding up"),
      opt::Real(&S::mass, "mass", "kg", opt::Above(0), "The robot's mass"),
      opt::Group<S>("motor", &Motor, 4),
      opt::Real(&S::max_wheel_deceleration, "max_wheel_deceleration", "m/s^2",
                opt::OpenLo(0, 100),
                "Each wheel's limit while slowing down"),
      opt::Real(&S::wheel_linear_speed, "wheel_linear_speed", "m/s", opt::AtLeast(0),
                "Commands up to this are met exactly (0: every command)"),
      opt::Real(&S::wheel_peak_speed, "wheel_peak_speed", "m/s", opt::AtLeast(0),
                "The motor's top speed"),
      opt::Real(&S::wheel_peak_command, "wheel_peak_command", "m/s", opt::AtLeast(0),
                "The command at which wheel_peak_speed is reached"),
  };
};
static_assert(opt::Covers<sim::RobotDef>());

template <>
struct opt::Table<sim::SensingDef> {
  using S = sim::SensingDef;
  static constexpr std::array kEntries = {
      opt::Real(&S::camera_period, "camera_period", "s", opt::Closed(0, sim::kMaxCameraPeriod),
                "Seconds between camera frames; the host holds the last one (0: every frame)"),
      opt::Real(&S::vision_latency, "vision_latency", "s",
                opt::Closed(0, sim::kMaxVisionLatency),
                "Seconds from a camera frame being taken to the host having it"),
      opt::Real(&S::frame_drop, "frame_drop", "", opt::Closed(0, sim::kMaxFrameDrop),
                "Probability that a camera frame is lost"),
      opt::Bool(&S::control_on_frames, "control_on_frames",
                "The host decides only when a camera frame arrives")
          .WhenSet("control_on_frames"),
      opt::Bool(&S::track_odometry, "track_odometry", "The host keeps its dead reckoning")
          .WhenSet("track_odometry"),
  };
};
static_assert(opt::Covers<sim::SensingDef>());

template <>
struct opt::Table<sim::WorldDef> {
  using S = sim::WorldDef;
  // Issue 15's contact and link model only when it differs from the world before it (one
  // restitution for walls and robots, a rolling ball, no wheel slip, no link delay): the
  // games of that world keep their UUIDs (see RobotDef).
  static constexpr bool Contacts(const S& w) {
    return w.ball_robot_restitution != w.ball_restitution || w.ball_sliding_deceleration != 0.0 ||
           w.turn_efficiency != 1.0 || w.command_delay != 0.0;
  }
  // Only when set, so that the logs of ideal sensing keep the UUIDs they had before it existed.
  static bool NotIdeal(const S& w) { return !w.sensing.IsIdeal(); }
  static constexpr bool EncoderPose(const S& w) { return w.encoder_pose; }
  // IsValid checks these by hand (ranges that depend on the field and the robot size).
  static constexpr std::array kEntries = {
      opt::Sub<&S::field>("field", "The field preset"),
      opt::Real(&S::frame_period, "frame_period", "s", opt::OpenLo(0, 0.1),
                "Seconds per frame (camera and host rate)")
          .Unchecked(),
      opt::Int(&S::substeps, "substeps", "", opt::Closed(1, 64), "Physics steps per frame")
          .Unchecked(),
      opt::Int(&S::velocity_iterations, "velocity_iterations", "", opt::AtLeast(1),
               "Box2D solver iterations per step")
          .Unchecked(),
      opt::Int(&S::position_iterations, "position_iterations", "", opt::AtLeast(1),
               "Box2D solver iterations per step")
          .Unchecked(),
      opt::Real(&S::ball_radius, "ball_radius", "m", opt::Above(0), "The ball's radius")
          .Unchecked(),
      opt::Real(&S::ball_mass, "ball_mass", "kg", opt::Above(0), "The ball's mass").Unchecked(),
      opt::Real(&S::ball_rolling_drag, "ball_rolling_drag", "m/s^2", opt::AtLeast(0),
                "Constant rolling deceleration")
          .Unchecked(),
      opt::Real(&S::ball_linear_damping, "ball_linear_damping", "1/s", opt::AtLeast(0),
                "Speed-proportional loss")
          .Unchecked(),
      opt::Real(&S::ball_restitution, "ball_restitution", "", opt::Closed(0, 1),
                "Ball against the walls")
          .Unchecked(),
      opt::Real(&S::ball_friction, "ball_friction", "", opt::AtLeast(0),
                "Coulomb coefficient at contacts")
          .Unchecked(),
      opt::Real(&S::robot_size, "robot_size", "m", opt::Above(0), "Side of the square robot")
          .Unchecked(),
      opt::Real(&S::wheel_track, "wheel_track", "m", opt::Above(0),
                "Distance between the wheels (at most 1.5 robot_size)")
          .Unchecked(),
      opt::Real(&S::robot_friction, "robot_friction", "", opt::AtLeast(0),
                "Coulomb coefficient at contacts")
          .Unchecked(),
      opt::Real(&S::position_noise, "position_noise", "m", opt::Closed(0, sim::kMaxPositionNoise),
                "Std dev of observed x and y (ball, robots)")
          .Unchecked(),
      opt::Real(&S::heading_noise, "heading_noise", "rad", opt::Closed(0, sim::kMaxHeadingNoise),
                "Std dev of observed robot headings")
          .Unchecked(),
      opt::Seed(&S::seed, "seed", "Seeds the observation noise (derived from the game's)"),
      opt::Group<S>("contacts", &Contacts, 5),
      opt::Real(&S::ball_robot_restitution, "ball_robot_restitution", "", opt::Closed(0, 1),
                "Ball against robots")
          .Unchecked(),
      opt::Real(&S::ball_sliding_deceleration, "ball_sliding_deceleration", "m/s^2",
                opt::Closed(0, 100), "Deceleration of a sliding ball (0: it rolls at once)")
          .Unchecked(),
      opt::Real(&S::ball_roll_fraction, "ball_roll_fraction", "", opt::OpenLo(0, 1),
                "The slide ends at this fraction of the speed")
          .Unchecked(),
      opt::Real(&S::turn_efficiency, "turn_efficiency", "", opt::OpenLo(0, 1),
                "The turn rate the wheels give over the ideal one")
          .Unchecked(),
      opt::Real(&S::command_delay, "command_delay", "s", opt::Closed(0, 1),
                "Seconds the link takes to deliver a command")
          .Unchecked(),
      opt::Sub<&S::sensing>("sensing", "Camera rate, vision latency, dropped frames", &NotIdeal),
      // "/3": the encoders count the wheels as the body moved them (since 2026-12-23).
      opt::Group<S>("encoder_pose/3", &EncoderPose, 2),
      opt::Bool(&S::encoder_pose, "encoder_pose", "Poses from the wheel encoders").NoHash(),
      opt::Real(&S::encoder_mismatch, "encoder_mismatch", "", opt::Closed(-0.2, 0.2),
                "Relative error of the encoders' wheel count")
          .Unchecked(),
      opt::Sub<&S::firmware>("firmware", "The robots' on-board behaviours"),
  };
};
static_assert(opt::Covers<sim::WorldDef>());

}  // namespace soty
