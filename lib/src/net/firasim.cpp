#include "soty/net/firasim.hpp"

#include <cmath>

#include "net/codec.hpp"

#include "firasim.pb.h"

namespace soty::net {

namespace {

namespace pb = soty::wire::firasim;

bool Fail(std::string* why, const std::string& m) {
  if (why) *why = m;
  return false;
}

bool Sane(double v) {
  return std::isfinite(v) && std::abs(v) <= kMaxCoordinate;
}

using detail::Parse;
using detail::Serialize;

RobotState FromPb(const pb::Robot& r) {
  return {r.robot_id(), r.x(), r.y(), r.orientation(), r.vx(), r.vy(), r.vorientation()};
}

void ToPb(const RobotState& r, pb::Robot* p) {
  p->set_robot_id(r.id);
  p->set_x(r.x);
  p->set_y(r.y);
  p->set_orientation(r.orientation);
  p->set_vx(r.vx);
  p->set_vy(r.vy);
  p->set_vorientation(r.vorientation);
}

bool SaneRobot(const RobotState& r) {
  return Sane(r.x) && Sane(r.y) && Sane(r.vx) && Sane(r.vy) && Sane(r.vorientation) &&
         std::isfinite(r.orientation) && std::abs(r.orientation) <= 1000.0;
}

}  // namespace

std::optional<Environment> DecodeEnvironment(std::span<const std::uint8_t> bytes,
                                             std::string* why) {
  pb::Environment m;
  if (!Parse(bytes, &m, why)) return std::nullopt;
  if (!m.has_frame()) {
    Fail(why, "Environment without a frame");
    return std::nullopt;
  }
  Environment e;
  e.step = m.step();
  e.has_frame = true;
  const pb::Frame& f = m.frame();
  e.has_ball = f.has_ball();
  if (e.has_ball) {
    const pb::Ball& b = f.ball();
    e.ball = {b.x(), b.y(), b.z(), b.vx(), b.vy(), b.vz()};
    if (!(Sane(b.x()) && Sane(b.y()) && Sane(b.z()) && Sane(b.vx()) && Sane(b.vy()) &&
          Sane(b.vz()))) {
      Fail(why, "ball coordinate not finite or beyond " + std::to_string(kMaxCoordinate));
      return std::nullopt;
    }
  }
  for (const pb::Robot& r : f.robots_yellow()) e.yellow.push_back(FromPb(r));
  for (const pb::Robot& r : f.robots_blue()) e.blue.push_back(FromPb(r));
  for (const auto* team : {&e.yellow, &e.blue})
    for (const RobotState& r : *team)
      if (!SaneRobot(r)) {
        Fail(why, "robot " + std::to_string(r.id) + ": coordinate not finite or too large");
        return std::nullopt;
      }
  e.has_field = m.has_field();
  if (e.has_field) {
    const pb::Field& g = m.field();
    e.field = {g.width(),         g.length(),        g.goal_width(),    g.goal_depth(),
               g.center_radius(), g.penalty_width(), g.penalty_depth(), g.penalty_point()};
    for (double v : {g.width(), g.length(), g.goal_width(), g.goal_depth(), g.center_radius(),
                     g.penalty_width(), g.penalty_depth(), g.penalty_point()})
      if (!Sane(v)) {
        Fail(why, "field size not finite or too large");
        return std::nullopt;
      }
  }
  e.goals_blue = m.goals_blue();
  e.goals_yellow = m.goals_yellow();
  return e;
}

std::vector<std::uint8_t> EncodeEnvironment(const Environment& e) {
  pb::Environment m;
  m.set_step(e.step);
  if (e.has_frame) {
    pb::Frame* f = m.mutable_frame();
    if (e.has_ball) {
      pb::Ball* b = f->mutable_ball();
      b->set_x(e.ball.x);
      b->set_y(e.ball.y);
      b->set_z(e.ball.z);
      b->set_vx(e.ball.vx);
      b->set_vy(e.ball.vy);
      b->set_vz(e.ball.vz);
    }
    for (const RobotState& r : e.yellow) ToPb(r, f->add_robots_yellow());
    for (const RobotState& r : e.blue) ToPb(r, f->add_robots_blue());
  }
  if (e.has_field) {
    pb::Field* g = m.mutable_field();
    g->set_width(e.field.width);
    g->set_length(e.field.length);
    g->set_goal_width(e.field.goal_width);
    g->set_goal_depth(e.field.goal_depth);
    g->set_center_radius(e.field.center_radius);
    g->set_penalty_width(e.field.penalty_width);
    g->set_penalty_depth(e.field.penalty_depth);
    g->set_penalty_point(e.field.penalty_point);
  }
  m.set_goals_blue(e.goals_blue);
  m.set_goals_yellow(e.goals_yellow);
  return Serialize(m);
}

std::optional<TeamPacket> DecodeTeamPacket(std::span<const std::uint8_t> bytes, std::string* why) {
  pb::Packet m;
  if (!Parse(bytes, &m, why)) return std::nullopt;
  TeamPacket p;
  for (const pb::Command& c : m.cmd().robot_commands()) {
    if (!Sane(c.wheel_left()) || !Sane(c.wheel_right())) {
      Fail(why, "wheel speed not finite or beyond " + std::to_string(kMaxCoordinate) + " rad/s");
      return std::nullopt;
    }
    p.commands.push_back({c.id(), c.yellowteam(), c.wheel_left(), c.wheel_right()});
  }
  p.has_replacement = m.has_replace();
  if (p.has_replacement) {
    const pb::Replacement& r = m.replace();
    if (r.has_ball()) {
      const pb::BallReplacement& b = r.ball();
      if (!(Sane(b.x()) && Sane(b.y()) && Sane(b.vx()) && Sane(b.vy()))) {
        Fail(why, "ball replacement not finite or too large");
        return std::nullopt;
      }
      p.ball = BallPlacement{b.x(), b.y(), b.vx(), b.vy()};
    }
    for (const pb::RobotReplacement& rr : r.robots()) {
      RobotPlacement rp{FromPb(rr.position()), rr.yellowteam(), rr.turnon()};
      if (!SaneRobot(rp.position)) {
        Fail(why, "robot replacement not finite or too large");
        return std::nullopt;
      }
      p.robots.push_back(rp);
    }
  }
  return p;
}

std::vector<std::uint8_t> EncodeTeamPacket(const TeamPacket& p) {
  pb::Packet m;
  if (!p.commands.empty()) {
    pb::Commands* cs = m.mutable_cmd();
    for (const WheelCommand& c : p.commands) {
      pb::Command* pc = cs->add_robot_commands();
      pc->set_id(c.id);
      pc->set_yellowteam(c.yellow);
      pc->set_wheel_left(c.wheel_left);
      pc->set_wheel_right(c.wheel_right);
    }
  }
  if (p.has_replacement || p.ball || !p.robots.empty()) {
    pb::Replacement* r = m.mutable_replace();
    if (p.ball) {
      pb::BallReplacement* b = r->mutable_ball();
      b->set_x(p.ball->x);
      b->set_y(p.ball->y);
      b->set_vx(p.ball->vx);
      b->set_vy(p.ball->vy);
    }
    for (const RobotPlacement& rp : p.robots) {
      pb::RobotReplacement* pr = r->add_robots();
      ToPb(rp.position, pr->mutable_position());
      pr->set_yellowteam(rp.yellow);
      pr->set_turnon(rp.turn_on);
    }
  }
  return Serialize(m);
}

}  // namespace soty::net
