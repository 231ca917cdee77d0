#pragma once
// The robot side of the paper's vision-based scheme (Shim, Kim et al. 1997, section 4.1):
// each robot decodes the host's 3-byte command (lib link) and runs the move behaviour and
// obstacle avoidance with eight side IR sensors. The host only sends destinations; the
// robot knows its own pose from its wheel encoders (in the simulator: the true pose of its
// body, without encoder drift). See docs/rules-and-robots.md, "Robot firmware".
#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <string>

#include "soty/core/hash.hpp"
#include "soty/core/options.hpp"
#include "soty/geometry/field.hpp"
#include "soty/link/command.hpp"

namespace soty::link {

inline constexpr int kNumIrSensors = 8;
/// What an IR sensor reports: the nearest obstacle lies within 5, 10 or 20 cm, or nothing.
inline constexpr std::array<double, 3> kIrBins = {0.05, 0.10, 0.20};  ///< metres
inline constexpr double kIrNothing = std::numeric_limits<double>::infinity();

/// Where sensor i sits: on the face of the square robot, facing outwards. Robot frame:
/// x forward, y to the left. Sensors 0, 1: left side (front, rear); 2, 3: right side (front,
/// rear); 4, 5: front face (left, right); 6, 7: back face (left, right).
struct IrSensor {
  Vec2 offset;       ///< position on the robot, robot frame, in units of half the robot side
                     ///< (dimensionless: (1, 0.5) is on the front face, left of centre)
  double direction;  ///< radians, robot frame
};
extern const std::array<IrSensor, kNumIrSensors> kIrLayout;

/// One reading per sensor: 0.05, 0.10, 0.20 (metres) or kIrNothing.
using IrReadings = std::array<double, kNumIrSensors>;

/// Reads the eight sensors of a robot at `self` (side `robot_size`) against square obstacles
/// (other robots) of side `obstacle_size` at `obstacles`. Walls and the ball are not seen:
/// the sensors sit above the ball and the host keeps destinations inside the field.
IrReadings SenseIr(const Pose& self, double robot_size, std::span<const Pose> obstacles,
                   double obstacle_size);

struct WheelSpeeds {
  double left = 0.0;   ///< m/s, left wheel (track) speed, positive forwards
  double right = 0.0;  ///< m/s
};

/// The league's robots and ball as the simulator builds them and a host's firmware drives
/// them (mirosot96: the paper's; vss3v3: FIRASim's default robot, measured through its vision,
/// docs/simulator.md "Presets"). sim::WorldDef::ApplyPreset and sim::RobotDef::Preset take
/// these; the live host takes them without the physics.
struct LeagueHardware {
  double robot_size = 0.075;            ///< metres, side of the square robot
  double ball_radius = 0.02135;         ///< metres
  double wheel_track = 0.065;           ///< metres, distance between the two wheels
  double max_wheel_deceleration = 4.0;  ///< m/s^2, each wheel's braking limit
};
/// The hardware of `field`'s league (by the field's preset name).
LeagueHardware HardwareOf(const FieldGeometry& field);

struct FirmwareDef {
  double align_tolerance = 0.017453292519943295;  ///< rad (1 degree): rotate until this aligned
  double realign_angle = 0.5235987755982988;  ///< rad (30 degrees): while running, a larger
                                              ///< heading error stops and rotates again
  double arrive_distance = 0.01;  ///< metres: inside this the robot stops
  double near_distance = 0.04;    ///< metres: inside this a heading error beyond realign_angle
                                  ///< means the robot has passed the destination (it stops)
  double turn_gain = 4.0;   ///< 1/s: turning wheel speed per rad of error, times the track
  double steer_gain = 3.0;  ///< 1/s: steering correction while running, per rad of error
  double min_speed = 0.05;  ///< m/s: slowest run and turn wheel speed near the target
  double avoid_trigger = 0.10;  ///< metres: a travel-face reading at or below this starts
                                ///< avoidance (with the avoidance flag on)
  double avoid_turn_min = 0.5235987755982988;  ///< rad (30 degrees): least turn away
  double avoid_run = 0.12;  ///< metres driven forwards after turning away, before re-aiming
  double avoid_timeout = 1.5;  ///< seconds: longest avoidance manoeuvre
  /// true: a move runs to its end (arrived, passed, stopped) before the robot takes a new
  /// destination; only the exit bit ends it early (the paper's Fig. 4 command: "exit from the
  /// current action"). The newest command received meanwhile is taken when the move ends.
  /// false: a new destination with the same flags updates the move on the fly.
  bool finish_moves = false;
  /// Feeds every field into `h` (the configuration UUID of a log), as its table
  /// (soty::opt::Table, below) says: a field missing from the table fails to compile.
  void Hash(Hasher& h) const;
  bool IsValid(std::string* why) const;
};

/// The move behaviour's state.
enum class MoveMode : std::uint8_t {
  kIdle,         ///< stopped: arrived, passed the destination, or velocity level 0
  kRotate,       ///< turning on the spot towards the destination
  kRun,          ///< driving towards the destination with steering correction
  kAvoidTurn,    ///< Fig. 9: turning away from the side that reads close
  kAvoidRun,     ///< Fig. 9: driving past the obstacle
};

class Firmware {
 public:
  /// max_wheel_speed in m/s (velocity level 7); max_wheel_acceleration in m/s^2 (the
  /// firmware brakes in time for it); wheel_track in metres.
  Firmware(const FirmwareDef& def, const FieldGeometry& field, double max_wheel_speed,
           double max_wheel_acceleration, double wheel_track);

  /// A packet from the host (decoded here, on the robot side). A new destination, a changed
  /// flag set or the exit bit starts a new move; the same command again continues the move.
  void Receive(const link::Packet& packet);
  /// One control tick: wheel speed targets for this pose (metres, radians), IR readings and
  /// tick length dt (seconds).
  WheelSpeeds Update(const Pose& pose, const IrReadings& ir, double dt);
  /// Stops and forgets the current command (e.g. when the referee places the robot).
  void Reset();

  MoveMode mode() const { return mode_; }
  const link::RobotCommand& command() const { return command_; }
  bool has_command() const { return has_command_; }
  /// Wheel speed of velocity level `level` (0..7), m/s.
  double LevelSpeed(int level) const;

 private:
  void StartMove(bool restart);
  WheelSpeeds Turn(double error, double speed) const;
  WheelSpeeds Drive(double direction, double speed, double error) const;
  FirmwareDef def_;
  FieldGeometry field_;
  double max_wheel_speed_;
  double max_accel_;
  double track_;
  link::Packet packet_{};
  link::Packet pending_{};    // with finish_moves: the newest packet waiting for the move's end
  bool has_pending_ = false;
  link::RobotCommand command_;
  bool has_command_ = false;
  MoveMode mode_ = MoveMode::kIdle;
  Vec2 run_start_;          // where the current run began, metres
  double avoid_sign_ = 0;   // +1 turn left, -1 turn right
  double avoid_turned_ = 0;  // radians turned so far in kAvoidTurn
  double avoid_start_heading_ = 0;
  Vec2 avoid_run_start_;
  double avoid_time_ = 0;   // seconds in the current manoeuvre
};

}  // namespace soty::link

namespace soty {

template <>
struct opt::Table<link::FirmwareDef> {
  using S = link::FirmwareDef;
  static constexpr double kPi = 3.14159265358979323846;
  // IsValid adds: align_tolerance < realign_angle, arrive_distance <= near_distance.
  static constexpr std::array kEntries = {
      opt::Real(&S::align_tolerance, "align_tolerance", "rad", opt::Open(0, kPi),
                "Rotate until aligned to within this"),
      opt::Real(&S::realign_angle, "realign_angle", "rad", opt::Open(0, kPi),
                "While running, a larger heading error stops and rotates"),
      opt::Real(&S::arrive_distance, "arrive_distance", "m", opt::Above(0),
                "Inside this the robot stops"),
      opt::Real(&S::near_distance, "near_distance", "m", opt::Above(0),
                "Inside this a large heading error stops the robot"),
      opt::Real(&S::turn_gain, "turn_gain", "1/s", opt::Above(0),
                "Turning wheel speed per rad of error"),
      opt::Real(&S::steer_gain, "steer_gain", "1/s", opt::AtLeast(0),
                "Steering correction while running, per rad of error"),
      opt::Real(&S::min_speed, "min_speed", "m/s", opt::Above(0),
                "Slowest run and turn wheel speed near the target"),
      opt::Real(&S::avoid_trigger, "avoid_trigger", "m", opt::Above(0),
                "A travel-face IR reading at or below this starts avoidance"),
      opt::Real(&S::avoid_turn_min, "avoid_turn_min", "rad", opt::Open(0, 2 * kPi / 3),
                "Least turn away from an obstacle"),
      opt::Real(&S::avoid_run, "avoid_run", "m", opt::Above(0),
                "Driven forwards after turning away"),
      opt::Real(&S::avoid_timeout, "avoid_timeout", "s", opt::Above(0),
                "Longest avoidance manoeuvre"),
      // Only when on, so that every log before it keeps its UUID.
      opt::Bool(&S::finish_moves, "finish_moves", "Finish a move before taking the next")
          .WhenSet("finish_moves"),
  };
};
static_assert(opt::Covers<link::FirmwareDef>());

}  // namespace soty
