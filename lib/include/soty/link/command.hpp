#pragma once
// The paper's 3-byte host-to-robot command (Fig. 4). OWNER: sim module (lib/src/link).
//  byte 0: destination x, byte 1: destination y (quantised over the field, see docs/formats.md)
//  byte 2: flags — bits 6-4 velocity level (0..7), bit 3 direction (1 = backwards),
//          bit 2 straight (0) or turn (1), bit 1 obstacle avoidance on, bit 0 exit current action.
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

Packet Encode(const FieldGeometry& field, const RobotCommand& command);
RobotCommand Decode(const FieldGeometry& field, const Packet& packet);

}  // namespace soty::link
