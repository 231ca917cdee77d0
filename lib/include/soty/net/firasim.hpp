#pragma once
// FIRASim's protocol (the IEEE Very Small Size league's simulator) as plain structs, with
// codecs over the project's own .proto files (lib/src/net/proto/firasim.proto, written from
// the field numbers in docs/host.md). No protobuf type crosses this header. Decoders take any
// bytes and never crash: a datagram that does not parse, is longer than kMaxDatagram or holds
// values no field can have (not finite, beyond kMaxCoordinate) decodes to nullopt with a reason.
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace soty::net {

/// Longest datagram any decoder accepts (bytes); FIRASim's 3v3 vision datagram is about 500.
inline constexpr std::size_t kMaxDatagram = 4096;
/// Coordinates beyond this (metres, or m/s, or rad/s) make a message invalid: no field is
/// that large, so such a value is garbage that happened to parse.
inline constexpr double kMaxCoordinate = 100.0;

struct BallState {
  double x = 0, y = 0, z = 0;     ///< metres, field frame (origin at the centre)
  double vx = 0, vy = 0, vz = 0;  ///< m/s
  bool operator==(const BallState&) const = default;
};

struct RobotState {
  std::uint32_t id = 0;
  double x = 0, y = 0;      ///< metres
  double orientation = 0;   ///< radians in (-pi, pi], counter-clockwise from +x (vision);
                            ///< degrees inside a RobotPlacement
  double vx = 0, vy = 0;    ///< m/s
  double vorientation = 0;  ///< rad/s
  bool operator==(const RobotState&) const = default;
};

struct FieldSize {
  double width = 0, length = 0, goal_width = 0, goal_depth = 0;                       ///< metres
  double center_radius = 0, penalty_width = 0, penalty_depth = 0, penalty_point = 0;  ///< m
  bool operator==(const FieldSize&) const = default;
};

/// Simulator to teams: one vision frame.
struct Environment {
  std::uint32_t step = 0;  ///< simulated milliseconds (FIRASim: 16 per frame)
  bool has_frame = false;
  bool has_ball = false;  ///< the frame carries a ball
  BallState ball;
  std::vector<RobotState> yellow;  ///< shape = [robots of the yellow team]
  std::vector<RobotState> blue;    ///< shape = [robots of the blue team]
  bool has_field = false;
  FieldSize field;
  std::uint32_t goals_blue = 0, goals_yellow = 0;  ///< FIRASim always sends 0
  bool operator==(const Environment&) const = default;
};

/// One robot's wheel speeds.
struct WheelCommand {
  std::uint32_t id = 0;
  bool yellow = false;     ///< team: true = yellow, false = blue
  double wheel_left = 0;   ///< rad/s, positive drives forwards (wheel radius 0.02 m)
  double wheel_right = 0;  ///< rad/s
  bool operator==(const WheelCommand&) const = default;
};

struct BallPlacement {
  double x = 0, y = 0;    ///< metres
  double vx = 0, vy = 0;  ///< m/s
  bool operator==(const BallPlacement&) const = default;
};

struct RobotPlacement {
  RobotState position;  ///< orientation in DEGREES here (FIRASim's replacement convention)
  bool yellow = false;
  bool turn_on = true;  ///< false takes the robot out of play
  bool operator==(const RobotPlacement&) const = default;
};

/// Teams to simulator: wheel commands and/or a replacement.
struct TeamPacket {
  std::vector<WheelCommand> commands;
  bool has_replacement = false;
  std::optional<BallPlacement> ball;
  std::vector<RobotPlacement> robots;
  bool operator==(const TeamPacket&) const = default;
};

/// Replacements (and VSSReferee placements) carry orientation in degrees, vision in radians.
inline double DegreesFromRadians(double radians) {
  return radians * (180.0 / std::numbers::pi);
}
inline double RadiansFromDegrees(double degrees) {
  return degrees * (std::numbers::pi / 180.0);
}

/// Decodes one vision datagram. nullopt (with *why) when it does not parse, is longer than
/// kMaxDatagram, has no frame, or has a coordinate that is not finite or beyond kMaxCoordinate.
std::optional<Environment> DecodeEnvironment(std::span<const std::uint8_t> bytes,
                                             std::string* why = nullptr);
std::vector<std::uint8_t> EncodeEnvironment(const Environment& env);

/// Decodes one team-to-simulator datagram; the same rules as DecodeEnvironment (no frame
/// needed; wheel speeds beyond kMaxCoordinate rad/s are invalid).
std::optional<TeamPacket> DecodeTeamPacket(std::span<const std::uint8_t> bytes,
                                           std::string* why = nullptr);
std::vector<std::uint8_t> EncodeTeamPacket(const TeamPacket& packet);

}  // namespace soty::net
