// RunServe: soty's simulator behind FIRASim's protocol in real time.
#include "soty/serve/serve.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numbers>
#include <thread>

#include "serve/games.hpp"
#include "soty/core/error.hpp"
#include "soty/core/log.hpp"
#include "soty/game/world_rules.hpp"
#include "soty/net/firasim.hpp"
#include "soty/sim/world.hpp"

namespace soty::serve {

namespace {

using Clock = std::chrono::steady_clock;

}  // namespace

bool ServeOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  // The ranges, the field, the pace and the referee: from the table (serve.hpp).
  if (!opt::CheckAll(*this, why)) return false;
  if (blue_robots + yellow_robots < 1)
    return fail("`blue_robots` and `yellow_robots`: at least one robot in all");
  if (const std::string p = sim::CameraNoiseProblem(position_noise, 0.0); !p.empty())
    return fail(p);
  if (pace.lockstep &&
      ((pace.clients[0] && blue_robots == 0) || (pace.clients[1] && yellow_robots == 0)))
    return fail(
        "`clients`: lockstep waits for a team that has no robot (`blue_robots`, "
        "`yellow_robots`)");
  return true;
}

ServeResult RunServe(const ServeOptions& o, const std::atomic<bool>* stop) {
  std::string why;
  if (!o.IsValid(&why)) throw UsageError(why);
  // The field's league physics: on vss3v3 FIRASim's robots, ball, walls and link delay.
  sim::WorldDef def = sim::WorldDef::Preset(o.field);
  def.frame_period = 1.0 / o.frame_rate;
  def.position_noise = o.position_noise;
  def.seed = o.seed;
  struct Member {
    bool yellow;
    std::uint32_t id;
    bool on = true;
  };
  std::vector<sim::RobotSpec> specs;
  std::vector<Member> members;
  for (int t = 0; t < 2; ++t) {
    const int n = t == 0 ? o.blue_robots : o.yellow_robots;
    for (int i = 0; i < n; ++i) {
      sim::RobotSpec s;
      s.team = t;
      s.id = i;
      s.def = sim::RobotDef::Preset(o.field);
      if (o.max_wheel_speed > 0) s.def.max_wheel_speed = o.max_wheel_speed;
      specs.push_back(s);
      members.push_back({t == 1, static_cast<std::uint32_t>(i), true});
    }
  }
  sim::World world(def, specs);
  std::map<std::pair<bool, std::uint32_t>, int> index;
  for (int k = 0; k < static_cast<int>(members.size()); ++k) {
    index[{members[k].yellow, members[k].id}] = k;
    // Blue starts in the -x half, yellow in the +x half, facing the ball at the centre.
    const double side = members[k].yellow ? 1.0 : -1.0;
    world.PlaceRobot(k, {{side * (0.25 + 0.15 * members[k].id), 0.1 * members[k].id},
                         members[k].yellow ? std::numbers::pi : 0.0});
    world.OverrideWheels(k, link::WheelSpeeds{});  // FIRASim's robots wait for wheel speeds
  }
  world.PlaceBall({0, 0});
  // The world moves as every game's does, through the simulator's frame source; the teams'
  // commands are wheel speeds that reach the world directly (OverrideWheels).
  game::SimSource source(world, def);

  net::UdpSocket in = net::ListenFor("`commands`", o.commands);
  ServeGames games(o, def, specs);
  net::UdpSocket out;
  std::vector<std::uint8_t> buffer(net::kMaxDatagram + 1);
  ServeResult r;
  sim::Snapshot snap;
  const Clock::time_point start = Clock::now();
  ServePacer pacer(def.frame_period, o.pace.speed);
  LockstepGate gate(o.pace);
  LogInfo("serve: " + std::to_string(members.size()) + " robot(s) on " + o.field.name +
          ", commands on " + o.commands.ToString() + ", vision to " + o.vision[0].ToString() +
          (o.vision.size() > 1 ? " and " + std::to_string(o.vision.size() - 1) + " more" : ""));
  if (o.pace.lockstep)
    LogInfo(std::string("serve: lockstep: the first frame goes out every ") +
            std::to_string(static_cast<int>(std::lround(o.pace.repeat * 1000))) + " ms until " +
            (o.pace.clients[0] && o.pace.clients[1] ? "blue and yellow answer it"
             : o.pace.clients[0]                    ? "blue answers it"
                                                    : "yellow answers it"));
  std::vector<std::uint8_t> bytes;  // the frame last sent
  const auto send = [&] {
    for (const net::Endpoint& e : o.vision) out.SendTo(e, bytes);
  };
  bool announced = false;
  const Clock::time_point end = o.duration > 0
                                    ? start + std::chrono::duration_cast<Clock::duration>(
                                                  std::chrono::duration<double>(o.duration))
                                    : Clock::time_point::max();
  while (!(stop && stop->load())) {
    if (Clock::now() >= end) break;
    // Everything the teams sent since the last frame; commands are latched.
    while (const std::optional<net::Datagram> d =
               ReceiveTeamPacket(in, buffer, gate, stop, end, send)) {
      ++r.packets;
      const std::optional<net::TeamPacket> p =
          d->oversized() ? std::nullopt : net::DecodeTeamPacket(std::span(buffer.data(), d->size));
      if (!p) {
        ++r.malformed;
        continue;
      }
      for (const net::WheelCommand& c : p->commands) gate.Answered(c.yellow ? 1 : 0, Clock::now());
      for (const net::WheelCommand& c : p->commands) {
        const auto it = index.find({c.yellow, c.id});
        if (it == index.end()) {
          ++r.unknown_robot;
          continue;
        }
        const int k = it->second;
        games.Commanded(k, c);
        world.OverrideWheels(k, members[k].on ? link::WheelSpeeds{c.wheel_left * o.wheel_radius,
                                                                  c.wheel_right * o.wheel_radius}
                                              : link::WheelSpeeds{});
      }
      if (p->has_replacement) {
        ++r.replacements;
        if (p->ball) world.PlaceBall({p->ball->x, p->ball->y}, {p->ball->vx, p->ball->vy});
        for (const net::RobotPlacement& rp : p->robots) {
          const auto it = index.find({rp.yellow, rp.position.id});
          if (it == index.end()) {
            ++r.unknown_robot;
            continue;
          }
          const int k = it->second;
          members[k].on = rp.turn_on;
          world.SetRobotEnabled(k, rp.turn_on);  // off: out of play, no longer an obstacle
          world.PlaceRobot(k, {{rp.position.x, rp.position.y},
                               net::RadiansFromDegrees(rp.position.orientation)});
          world.OverrideWheels(k, link::WheelSpeeds{});
        }
      }
    }
    if (o.pace.lockstep && gate.started() && !announced) {
      announced = true;
      LogInfo("serve: lockstep: every client answered the first frame after " +
              std::to_string(gate.repeats()) + " repeat(s); play starts");
    }
    source.Advance();
    games.Referee(world);
    world.Observe(&snap);
    net::Environment env;
    env.step = static_cast<std::uint32_t>(std::llround(world.time() * 1000.0));
    env.has_frame = true;
    env.has_ball = true;
    const Vec2 bv = world.ball_velocity();
    env.ball = {snap.ball.x, snap.ball.y, def.ball_radius, bv.x, bv.y, 0.0};
    for (int k = 0; k < static_cast<int>(members.size()); ++k) {
      if (!members[k].on) continue;  // switched off: out of play, not seen
      const Pose& p = snap.robots[k];
      const Vec2 v = world.robot_velocity(k);
      const net::RobotState s{members[k].id,
                              p.position.x,
                              p.position.y,
                              std::remainder(p.heading, 2 * std::numbers::pi),
                              v.x,
                              v.y,
                              world.robot_angular_velocity(k)};
      (members[k].yellow ? env.yellow : env.blue).push_back(s);
    }
    env.has_field = true;
    env.field = {o.field.width,
                 o.field.length,
                 o.field.goal_width,
                 o.field.goal_depth,
                 o.field.centre_circle_radius,
                 0,
                 0,
                 0};
    bytes = net::EncodeEnvironment(env);
    send();
    gate.FrameSent(Clock::now());
    ++r.frames;
    if (!games.Record(snap)) break;  // the series is over
    pacer.WaitForNextFrame();
  }
  games.Finish(&r);
  r.lockstep_timeouts = gate.timeouts();
  r.repeats = gate.repeats();
  r.game_seconds = static_cast<double>(r.frames) * def.frame_period;
  r.startup_seconds = gate.startup_seconds();
  r.wall_seconds = std::max(0.0, pacer.seconds() - r.startup_seconds);
  LogInfo("serve: " + std::to_string(r.frames) + " frames sent, " + std::to_string(r.packets) +
          " team packets (" + std::to_string(r.malformed) + " malformed, " +
          std::to_string(r.replacements) + " replacements)");
  return r;
}

}  // namespace soty::serve
