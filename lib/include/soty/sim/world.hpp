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
#include "soty/geometry/field.hpp"
#include "soty/link/command.hpp"
#include "soty/sim/firmware.hpp"

namespace soty::sim {

/// One robot's drive. The paper's two teams differed only by gear ratio: a fast and a slow one.
struct RobotDef {
  double max_wheel_speed = 0.6;        ///< m/s, each wheel's top speed (velocity level 7)
  double max_wheel_acceleration = 4.0; ///< m/s^2, each wheel's acceleration limit
  double mass = 0.5;                   ///< kg
  /// Feeds every field into `h` (the configuration UUID of a log); a new field that is not
  /// hashed fails to compile (a size check).
  void Hash(Hasher& h) const;
  bool IsValid(std::string* why) const;
};

struct RobotSpec {
  int team = 0;  ///< 0 or 1
  int id = 0;    ///< id within the team
  RobotDef def;
};

struct WorldDef {
  FieldGeometry field;                ///< preset mirosot96 (default) or vss3v3
  double frame_period = 1.0 / 60.0;   ///< seconds per frame (camera and host rate)
  int substeps = 2;                   ///< physics steps per frame: step = frame_period / substeps
  int velocity_iterations = 6;        ///< Box2D solver iterations per step
  int position_iterations = 2;        ///< Box2D solver iterations per step
  double ball_radius = 0.02135;       ///< metres (golf ball, 42.7 mm diameter)
  double ball_mass = 0.046;           ///< kg
  double ball_rolling_drag = 0.05;    ///< m/s^2, constant rolling deceleration (FIRASim ~0.05)
  double ball_linear_damping = 0.1;   ///< 1/s, speed-proportional loss (Box2D linear damping)
  double ball_restitution = 0.5;      ///< dimensionless, ball against walls and robots (walls
                                      ///< and robots have 0: robots do not bounce)
  double ball_friction = 0.2;         ///< dimensionless Coulomb coefficient at contacts
  double robot_size = 0.075;          ///< metres, side of the square robot
  double wheel_track = 0.065;         ///< metres, distance between the two wheels (tracks)
  double robot_friction = 0.3;        ///< dimensionless Coulomb coefficient at contacts
  double position_noise = 0.0;        ///< metres, std dev of observed x and y (ball, robots)
  double heading_noise = 0.0;         ///< radians, std dev of observed robot headings
  std::uint64_t seed = 0;             ///< seeds the observation noise
  FirmwareDef firmware;               ///< the robots' on-board behaviours

  /// Feeds every field into `h` (the configuration UUID of a log); a new field that is not
  /// hashed fails to compile (a size check).
  void Hash(Hasher& h) const;
  double PhysicsStep() const { return frame_period / substeps; }  ///< seconds
  static WorldDef Default() { return WorldDef{}; }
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
  /// Throws UsageError if def or a robot's def is invalid.
  World(const WorldDef& def, std::vector<RobotSpec> robots);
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
  void OverrideWheels(int k, std::optional<WheelSpeeds> targets);
  /// Advances one frame: firmware ticks, wheel limits, `substeps` physics steps.
  void StepFrame();

  // Ground truth.
  Vec2 ball() const;                ///< metres
  Vec2 ball_velocity() const;       ///< m/s
  Pose robot(int k) const;          ///< metres, radians
  Vec2 robot_velocity(int k) const; ///< m/s
  double robot_angular_velocity(int k) const;  ///< rad/s
  WheelSpeeds wheels(int k) const;  ///< m/s, the wheel speeds now (after acceleration limits)
  const Firmware& firmware(int k) const;
  /// Robot k's IR readings now (other robots are the obstacles).
  IrReadings ReadIr(int k) const;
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
