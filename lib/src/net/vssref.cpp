#include "soty/net/vssref.hpp"

#include <cmath>

#include "net/codec.hpp"

#include "soty/net/firasim.hpp"
#include "vssref.pb.h"

namespace soty::net {

namespace {

namespace pb = soty::wire::vssref;

using detail::Parse;
using detail::Serialize;

bool KnownColor(int c) {
  return c >= 0 && c <= 2;
}

}  // namespace

std::optional<RefereeCommand> DecodeRefereeCommand(std::span<const std::uint8_t> bytes,
                                                   std::string* why) {
  pb::VSSRef_Command m;
  if (!Parse(bytes, &m, why)) return std::nullopt;
  const int foul = static_cast<int>(m.foul());
  const int color = static_cast<int>(m.teamcolor());
  const int quadrant = static_cast<int>(m.foulquadrant());
  std::string bad;
  if (foul < 0 || foul > 7)
    bad = "unknown foul " + std::to_string(foul);
  else if (!KnownColor(color))
    bad = "unknown team colour " + std::to_string(color);
  else if (quadrant < 0 || quadrant > 4)
    bad = "unknown quadrant " + std::to_string(quadrant);
  else if (!std::isfinite(m.timestamp()))
    bad = "timestamp not finite";
  if (!bad.empty()) {
    if (why) *why = "VSSRef_Command: " + bad;
    return std::nullopt;
  }
  return RefereeCommand{static_cast<Foul>(foul), static_cast<TeamColor>(color), quadrant,
                        m.timestamp(), m.gamehalf()};
}

std::vector<std::uint8_t> EncodeRefereeCommand(const RefereeCommand& c) {
  pb::VSSRef_Command m;
  m.set_foul(static_cast<pb::Foul>(c.foul));
  m.set_teamcolor(static_cast<pb::Color>(c.team));
  m.set_foulquadrant(static_cast<pb::Quadrant>(c.quadrant));
  m.set_timestamp(c.timestamp);
  m.set_gamehalf(c.half);
  return Serialize(m);
}

std::optional<Placement> DecodePlacement(std::span<const std::uint8_t> bytes, std::string* why) {
  pb::VSSRef_Placement m;
  if (!Parse(bytes, &m, why)) return std::nullopt;
  const int color = static_cast<int>(m.world().teamcolor());
  if (!KnownColor(color)) {
    if (why) *why = "VSSRef_Placement: unknown team colour " + std::to_string(color);
    return std::nullopt;
  }
  Placement p;
  p.team = static_cast<TeamColor>(color);
  for (const pb::Robot& r : m.world().robots()) {
    if (!(std::isfinite(r.x()) && std::isfinite(r.y()) && std::isfinite(r.orientation()) &&
          std::abs(r.x()) <= kMaxCoordinate && std::abs(r.y()) <= kMaxCoordinate)) {
      if (why) *why = "VSSRef_Placement: robot coordinate not finite or too large";
      return std::nullopt;
    }
    p.robots.push_back({r.robot_id(), r.x(), r.y(), r.orientation()});
  }
  return p;
}

std::vector<std::uint8_t> EncodePlacement(const Placement& p) {
  pb::VSSRef_Placement m;
  pb::Frame* f = m.mutable_world();
  f->set_teamcolor(static_cast<pb::Color>(p.team));
  for (const PlacedRobot& r : p.robots) {
    pb::Robot* pr = f->add_robots();
    pr->set_robot_id(r.id);
    pr->set_x(r.x);
    pr->set_y(r.y);
    pr->set_orientation(r.orientation);
  }
  return Serialize(m);
}

}  // namespace soty::net
