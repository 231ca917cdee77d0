#include "soty/link/command.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "soty/core/check.hpp"

namespace soty::link {
namespace {

std::uint8_t QuantiseCoord(const Quantisation& q, double v) {
  assert(std::isfinite(v));
  const double t = (v - q.lo) / (q.hi - q.lo) * (kQuantLevels - 1);
  const double r = std::clamp(std::round(t), 0.0, static_cast<double>(kQuantLevels - 1));
  return static_cast<std::uint8_t>(r);
}

double DequantiseCoord(const Quantisation& q, std::uint8_t code) {
  return q.lo + static_cast<double>(code) * q.Quantum();
}

}  // namespace

Quantisation QuantisationX(const FieldGeometry& field) {
  const double h = field.HalfLength() + field.goal_depth;
  return {-h, h};
}

Quantisation QuantisationY(const FieldGeometry& field) {
  return {-field.HalfWidth(), field.HalfWidth()};
}

Packet Encode(const FieldGeometry& field, const RobotCommand& command) {
  SOTY_CHECK(command.velocity_level >= 0 && command.velocity_level <= kMaxVelocityLevel,
             "velocity_level outside [0, kMaxVelocityLevel]");
  Packet p{};
  p[0] = QuantiseCoord(QuantisationX(field), command.destination.x);
  p[1] = QuantiseCoord(QuantisationY(field), command.destination.y);
  std::uint8_t flags = static_cast<std::uint8_t>(
      (static_cast<unsigned>(command.velocity_level) << kVelocityShift) & kVelocityMask);
  if (command.backwards) flags |= kFlagBackwards;
  if (command.turn) flags |= kFlagTurn;
  if (command.avoid_obstacles) flags |= kFlagAvoid;
  if (command.exit_action) flags |= kFlagExit;
  p[2] = flags;
  return p;
}

RobotCommand Decode(const FieldGeometry& field, const Packet& packet) {
  RobotCommand c;
  c.destination = {DequantiseCoord(QuantisationX(field), packet[0]),
                   DequantiseCoord(QuantisationY(field), packet[1])};
  const std::uint8_t f = packet[2];
  c.velocity_level = (f & kVelocityMask) >> kVelocityShift;
  c.backwards = (f & kFlagBackwards) != 0;
  c.turn = (f & kFlagTurn) != 0;
  c.avoid_obstacles = (f & kFlagAvoid) != 0;
  c.exit_action = (f & kFlagExit) != 0;
  return c;
}

}  // namespace soty::link
