#pragma once
// The paper's 3-byte host-to-robot command (Fig. 4).
//  byte 0: destination x, byte 1: destination y (quantised over the field, see
//          docs/rules-and-robots.md, "Link protocol")
//  byte 2: flags — bits 6-4 velocity level (0..7), bit 3 direction (1 = backwards),
//          bit 2 straight (0) or turn (1), bit 1 obstacle avoidance on, bit 0 exit current action.
//          Bit 7 is reserved: Encode writes 0, Decode ignores it.
// x is quantised over [-(length/2 + goal_depth), +(length/2 + goal_depth)] (the field plus
// both goals), y over [-width/2, +width/2], each in 256 levels: code q stands for
// lo + q * (hi - lo) / 255. Destinations outside the range are clamped to its edge.
#include <algorithm>
#include <array>
#include <cstdint>

#include "soty/geometry/field.hpp"

namespace soty::link {

struct RobotCommand {
  Vec2 destination;        ///< metres, field frame (quantised on encoding)
  int velocity_level = 0;  ///< 0..7; 0 = stop
  bool backwards = false;
  bool turn = false;       ///< true: turn on the spot towards the destination
  bool avoid_obstacles = true;
  bool exit_action = false;
  bool operator==(const RobotCommand&) const = default;
};

using Packet = std::array<std::uint8_t, 3>;

inline constexpr int kMaxVelocityLevel = 7;
inline constexpr int kQuantLevels = 256;  ///< codes per coordinate byte

// Flag bits of byte 2.
inline constexpr std::uint8_t kFlagExit = 1u << 0;
inline constexpr std::uint8_t kFlagAvoid = 1u << 1;
inline constexpr std::uint8_t kFlagTurn = 1u << 2;
inline constexpr std::uint8_t kFlagBackwards = 1u << 3;
inline constexpr int kVelocityShift = 4;
inline constexpr std::uint8_t kVelocityMask = 0x70;

/// The speed (m/s) that velocity level `level` (clamped to 0..7) stands for on a robot whose top
/// speed is `max_speed` (m/s): level / 7 of it. The host's actions, its supervisor and the
/// robot's firmware all read levels through this one function.
inline double LevelSpeed(int level, double max_speed) {
  return max_speed * static_cast<double>(std::clamp(level, 0, kMaxVelocityLevel)) /
         kMaxVelocityLevel;
}

/// The quantisation range of one coordinate byte.
struct Quantisation {
  double lo = 0.0;  ///< metres, the coordinate that code 0 stands for
  double hi = 0.0;  ///< metres, the coordinate that code 255 stands for
  double Quantum() const { return (hi - lo) / (kQuantLevels - 1); }  ///< metres per code
};
Quantisation QuantisationX(const FieldGeometry& field);
Quantisation QuantisationY(const FieldGeometry& field);

/// Host side. velocity_level must be in 0..7 (asserted); the destination must be finite
/// (asserted) and is clamped into the quantisation range.
Packet Encode(const FieldGeometry& field, const RobotCommand& command);
/// Robot side. Every packet decodes (bit 7 is ignored).
RobotCommand Decode(const FieldGeometry& field, const Packet& packet);

}  // namespace soty::link
