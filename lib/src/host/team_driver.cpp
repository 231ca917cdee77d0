#include "host/team_driver.hpp"

#include <algorithm>
#include <string>

#include "soty/core/error.hpp"
#include "soty/link/command.hpp"
#include "soty/pipeline/frame_loop.hpp"
#include "soty/team/play_options.hpp"

namespace soty::host {

namespace {

const net::RobotState* Find(const std::vector<net::RobotState>& team, std::uint32_t id) {
  for (const net::RobotState& r : team)
    if (r.id == id) return &r;
  return nullptr;
}

Pose PoseOf(const net::RobotState& q) {
  return {{q.x, q.y}, q.orientation};
}

}  // namespace

TeamDriver::TeamDriver(const HostOptions& o) : o_(o) {
  const int k = o.team_size;
  for (int i = 0; i < k; ++i) ids_.push_back(k == 1 ? o.robot : static_cast<std::uint32_t>(i));
  for (int i = 0; i < k; ++i)
    firmware_.emplace_back(o.firmware, o.field, o.max_speed, o.max_acceleration, o.wheel_track);
  own_v_.assign(static_cast<std::size_t>(k), VelocityTracker());
  commands_.assign(static_cast<std::size_t>(k), link::RobotCommand{});
  truth_.frame = -1;
  if (!o.play) return;
  agent::AgentConfig c;
  c.field = o.field;
  c.side = o.defend;
  c.max_speed = o.max_speed;
  c.robot_size = o.robot_size;
  c.ball_radius = o.ball_radius;
  std::string why;
  if (!c.IsValid(&why)) throw UsageError("agent: " + why);
  // Every robot's agent with R's model or rule (pipeline::Intervention), as soty-play match.
  const pipeline::Intervention intervention{o.model, o.policy};
  if (k == 1) {
    controller_ = pipeline::IndependentTeam(c, 0, 1, intervention);
    return;
  }
  std::vector<agent::Agent> agents;
  for (int i = 0; i < k; ++i) agents.push_back(intervention.MakeAgent(c, 0));
  std::optional<team::Strategy> strategy;
  if (!o.team_play.strategy.empty()) {
    book_ = team::LoadStrategyBook(o.team_play, k);
    strategy = team::FindStrategy(book_, o.team_play, o.team_play.strategy, "`strategy`");
  }
  controller_ = team::MakeTeamController(strategy, o.team_play.zone,
                                         team::LoadSetPlays(o.team_play), std::move(agents));
  zone_ = dynamic_cast<team::ZoneController*>(controller_.get());
}

TeamDriver::~TeamDriver() = default;

const TeamFrame& TeamDriver::Read(const net::Environment& env, double t) {
  TeamFrame* f = &frame_;
  t_ = t;
  const auto& ours = o_.yellow ? env.yellow : env.blue;
  const auto& theirs = o_.yellow ? env.blue : env.yellow;
  const std::size_t k = ids_.size();
  f->ball = {env.ball.x, env.ball.y};
  f->own.resize(k);
  f->found.assign(k, false);
  f->seen.resize(k, false);
  f->found_count = 0;
  for (std::size_t i = 0; i < k; ++i) {
    if (const net::RobotState* q = Find(ours, ids_[i])) {
      f->own[i] = PoseOf(*q);
      f->found[i] = true;
      f->seen[i] = true;
      ++f->found_count;
    } else if (!f->seen[i]) {
      // Never seen yet: the centre of its own goal line.
      f->own[i] = {{Sign(o_.defend) * o_.field.HalfLength(), 0.0}, 0.0};
    }
  }
  // The others: one on one only --opponent; a team every robot of the other colour, by id.
  if (k == 1) {
    if (Find(theirs, o_.opponent) && f->opponent_ids.empty()) {
      f->opponent_ids.push_back(o_.opponent);
      f->opponents.push_back({});
    }
  } else {
    for (const net::RobotState& q : theirs)
      if (std::find(f->opponent_ids.begin(), f->opponent_ids.end(), q.id) ==
          f->opponent_ids.end()) {
        const auto at = std::upper_bound(f->opponent_ids.begin(), f->opponent_ids.end(), q.id);
        const auto j = at - f->opponent_ids.begin();
        f->opponent_ids.insert(at, q.id);
        f->opponents.insert(f->opponents.begin() + j, Pose{});
        for (std::size_t& l : layout_)
          if (l >= static_cast<std::size_t>(j)) ++l;
      }
  }
  f->opponents_found.assign(f->opponent_ids.size(), false);
  for (std::size_t j = 0; j < f->opponent_ids.size(); ++j)
    if (const net::RobotState* q = Find(theirs, f->opponent_ids[j])) {
      f->opponents[j] = PoseOf(*q);
      f->opponents_found[j] = true;
    }
  f->everyone.clear();
  for (const auto* side : {&env.blue, &env.yellow})
    for (const net::RobotState& q : *side) f->everyone.push_back(PoseOf(q));
  ++truth_.frame;
  truth_.ball = f->ball;
  for (std::size_t i = 0; i < truth_.robots.size(); ++i)
    truth_.robots[i] = i < k ? f->own[i] : f->opponents[layout_[i - k]];
  placed_ = false;
  return frame_;
}

void TeamDriver::SetLayout(std::vector<std::size_t> opponents) {
  layout_ = std::move(opponents);
  const std::size_t k = ids_.size();
  const std::size_t n = k + layout_.size();
  truth_.slots.clear();
  for (std::size_t i = 0; i < n; ++i)
    truth_.slots.push_back({i < k ? 0 : 1, static_cast<int>(i < k ? i : i - k)});
  truth_.robots.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    truth_.robots[i] = i < k ? frame_.own[i] : frame_.opponents[layout_[i - k]];
  camera_poses_.resize(n);
  host_poses_.resize(n);
  observed_.resize(n);
  opponent_v_.assign(layout_.size(), VelocityTracker());
}

Pose TeamDriver::Ahead(const Pose& p, const VelocityTracker& v) const {
  return {p.position + v.Velocity() * (o_.latency_ms * 1e-3), p.heading};
}

pipeline::Sensed TeamDriver::Sense() {
  if (placed_) Reset();  // the referee placed the robots: every history restarts
  const TeamFrame& f = frame_;
  const std::size_t k = ids_.size();
  // Latency compensation: where everything will be latency_ms from now (velocities from the
  // frames' times, as the agents estimate them). An opponent not in this frame stands where
  // it was last seen (its velocity decays to 0).
  ball_v_.Push(t_, f.ball);
  for (std::size_t i = 0; i < truth_.robots.size(); ++i) {
    const Pose& p = truth_.robots[i];
    camera_poses_[i] = p;
    if (i < k) {
      if (f.found[i]) own_v_[i].Push(t_, p.position);
      host_poses_[i] = f.seen[i] ? Ahead(p, own_v_[i]) : p;
      observed_[i] = f.found[i] ? 1 : 0;
    } else {
      opponent_v_[i - k].Push(t_, p.position);
      host_poses_[i] = Ahead(p, opponent_v_[i - k]);
      observed_[i] = f.opponents_found[layout_[i - k]] ? 1 : 0;
    }
  }
  camera_ = {t_, f.ball, camera_poses_};
  host_ = {t_, f.ball + ball_v_.Velocity() * (o_.latency_ms * 1e-3), host_poses_};
  return {&camera_, &host_, true, 0.0, true, observed_};
}

void TeamDriver::Send(int k, const link::RobotCommand& command) {
  commands_.at(static_cast<std::size_t>(k)) = command;
}

void TeamDriver::Drive(double dt, HostOutput* out) {
  const TeamFrame& f = frame_;
  const std::size_t k = ids_.size();
  std::vector<net::WheelCommand> wheels;
  std::vector<link::Packet> packets;
  for (std::size_t i = 0; i < k; ++i) {
    link::Firmware& fw = firmware_[i];
    const Pose& ahead = host_poses_[i];
    if (!f.found[i]) {  // not in this frame: stopped
      fw.Reset();
      link::RobotCommand c;
      c.destination = ahead.position;
      c.velocity_level = 0;
      c.exit_action = true;
      packets.push_back(link::Encode(o_.field, c));
      wheels.push_back({ids_[i], o_.yellow, 0.0, 0.0});
      continue;
    }
    const link::Packet packet = link::Encode(o_.field, commands_[i]);
    fw.Receive(packet);
    std::vector<Pose> obstacles;
    for (const Pose& q : f.everyone)
      if (Distance(q.position, f.own[i].position) > 1e-9) obstacles.push_back(q);
    const link::IrReadings ir = link::SenseIr(ahead, o_.robot_size, obstacles, o_.robot_size);
    const link::WheelSpeeds w = fw.Update(ahead, ir, dt);
    packets.push_back(packet);
    wheels.push_back({ids_[i], o_.yellow, w.left / o_.wheel_radius, w.right / o_.wheel_radius});
  }
  out->command = commands_[0];
  out->packet = packets[0];
  out->wheels = wheels[0];
  if (k > 1) {
    out->team_packets = std::move(packets);
    out->team_wheels = std::move(wheels);
  }
}

HostOutput TeamDriver::Stop(Vec2 where) {
  HostOutput s;
  s.stop = true;
  s.command.destination = where;
  s.command.velocity_level = 0;
  s.command.exit_action = true;
  s.packet = link::Encode(o_.field, s.command);
  s.wheels = {ids_[0], o_.yellow, 0.0, 0.0};
  for (link::Firmware& f : firmware_) f.Reset();
  if (ids_.size() > 1)
    for (std::uint32_t id : ids_) {
      s.team_wheels.push_back({id, o_.yellow, 0.0, 0.0});
      s.team_packets.push_back(s.packet);
    }
  return s;
}

void TeamDriver::Reset() {
  for (link::Firmware& f : firmware_) f.Reset();
  for (VelocityTracker& v : own_v_) v.Reset();
  for (VelocityTracker& v : opponent_v_) v.Reset();
  ball_v_.Reset();
}

}  // namespace soty::host
