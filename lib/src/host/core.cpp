// HostCore: the match host's per-frame logic (see soty/host/host.hpp).
#include <algorithm>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <numbers>
#include <sstream>

#include "host/referee_adapter.hpp"
#include "host/vision_clock.hpp"
#include "soty/core/error.hpp"
#include "soty/core/log.hpp"
#include "soty/features/situation.hpp"
#include "soty/host/host.hpp"
#include "soty/io/files.hpp"
#include "soty/pipeline/frame_loop.hpp"
#include "soty/team/zone_controller.hpp"

namespace soty::host {

namespace {

std::string NowIso() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

const net::RobotState* Find(const std::vector<net::RobotState>& team, std::uint32_t id) {
  for (const net::RobotState& r : team)
    if (r.id == id) return &r;
  return nullptr;
}

}  // namespace

bool HostOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  std::string sub;
  if (!field.IsValid(&sub)) return fail("field: " + sub);
  if (self_referee && referee) return fail("give `referee` or `self_referee`, not both");
  if (referee_out && !self_referee) return fail("`referee_out` needs `self_referee`");
  if (model && policy) return fail("give a model or a policy, not both");
  if (!(stale_ms > 0 && stale_ms <= 10000)) return fail("`stale_ms` must be in (0, 10000]");
  if (!(latency_ms >= 0 && latency_ms <= 500)) return fail("`latency_ms` must be in [0, 500]");
  if (!(late_ms > 0 && late_ms <= 1000)) return fail("`late_ms` must be in (0, 1000]");
  if (!(duration >= 0 && duration <= 86400)) return fail("`duration` must be in [0, 86400] s");
  if (!(max_speed > 0 && max_speed <= 5)) return fail("`max_speed` must be in (0, 5] m/s");
  if (!(max_acceleration > 0 && max_acceleration <= 100))
    return fail("max_acceleration must be in (0, 100] m/s^2");
  if (!(wheel_radius > 0 && wheel_radius < 0.5))
    return fail("`wheel_radius` must be in (0, 0.5) m");
  if (!(wheel_track > 0 && wheel_track < 1)) return fail("`wheel_track` must be in (0, 1) m");
  if (!(robot_size > 0 && robot_size < 0.5)) return fail("robot_size must be in (0, 0.5) m");
  if (!(ball_radius > 0 && ball_radius < 0.2)) return fail("ball_radius must be in (0, 0.2) m");
  if (!rf_device.empty() && baud <= 0) return fail("`baud` must be positive");
  if (!firmware.IsValid(&sub)) return fail("firmware: " + sub);
  if (!referee_def.IsValid(&sub)) return fail("referee: " + sub);
  if (!play && (self_referee || referee)) return fail("recording only: no referee");
  if (!video.empty() && camera >= 0) return fail("give `camera` or `video`, not both");
  if (UsesCamera() && calibration.empty())
    return fail(std::string(video.empty() ? "`camera`" : "`video`") + " needs `calibration`");
  if (!UsesCamera() && !calibration.empty())
    return fail("`calibration` needs `camera` or `video`");
  if (team_size != 1 && team_size != 3)
    return fail("`team_size` must be 1 or 3 (got " + std::to_string(team_size) + ")");
  if (!team_play.IsValid(team_size, false, &sub)) return fail(sub);
  if (team_size > 1 && self_referee)
    return fail("`self_referee` plays one robot a side; a team of 3 plays under the league's "
                "referee (`referee`)");
  if (team_size > 1 && robot != 0)
    return fail("`robot` picks the robot of `team_size` 1; a team of 3 plays ids 0, 1, 2");
  if (team_size > 1 && !play) return fail("recording only: one robot (team_size 1)");
  return true;
}

void HostOptions::UsePreset(const FieldGeometry& preset_field) {
  field = preset_field;
  const link::LeagueHardware hw = link::HardwareOf(preset_field);
  wheel_track = hw.wheel_track;
  robot_size = hw.robot_size;
  ball_radius = hw.ball_radius;
  max_acceleration = hw.max_wheel_deceleration;
}

struct HostCore::Impl {
  HostOptions o;
  std::optional<agent::Agent> agent;
  link::Firmware firmware;
  HostCounters counters;

  VisionClock clock;  // time from the packets' step (simulated milliseconds)
  std::optional<double> last_vision;
  bool field_checked = false;  // the simulator's field compared with --field once

  // Latency compensation: velocities from the same times.
  VelocityTracker ball_v, self_v, opp_v;

  // soty's referee (--self-referee) on each frame's plain state from vision; its hands keep
  // what it placed, which goes out as a Replacement.

  // The referee: soty's (--self-referee) or the league's, and the play state it gives.
  RefereeAdapter ref{o, counters};

  // Live log.
  std::unique_ptr<io::GameLogWriter> writer;
  bool log_failed = false;
  bool log_ended = false;  // an `end` event is in the log
  long long off_field_frames = 0;  // frames not logged: a position far off the field
  int num_robots = 0;  // K of the log: 1 (solo) or 2, fixed at the first frame
  double log_t0 = 0;
  std::optional<io::FrameRecord> pending;
  std::vector<io::Event> pending_events;
  Pose last_o;
  bool have_o = false;

  // Three a side (team_size > 1): the team's controller, one firmware per robot.
  std::unique_ptr<team::TeamController> controller;
  team::ZoneController* zone = nullptr;  // `controller` when it is a zone controller
  team::StrategyBook book;               // for the operator's `strategy NAME`
  std::vector<link::Firmware> team_firmware;  // shape = [K]
  std::vector<Pose> own_last;                // shape = [K], each robot's last pose in vision
  std::vector<bool> own_seen;                // shape = [K]
  std::vector<VelocityTracker> own_v;        // shape = [K], for latency compensation
  Vec2 last_ball;                            // metres, the ball in the last frame
  std::vector<std::uint32_t> log_opponents;  // the other team's ids in the log (first frame)
  std::vector<Pose> opp_last;                // their last poses (placeholders when absent)

  explicit Impl(const HostOptions& options)
      : o(options),
        firmware(options.firmware, options.field, options.max_speed, options.max_acceleration,
                 options.wheel_track) {
    if (o.play) {
      agent::AgentConfig c;
      c.field = o.field;
      c.side = o.defend;
      c.max_speed = o.max_speed;
      c.robot_size = o.robot_size;
      c.ball_radius = o.ball_radius;
      std::string why;
      if (!c.IsValid(&why)) throw UsageError("agent: " + why);
      if (o.team_size == 1) {
        agent.emplace(pipeline::Intervention{o.model, o.policy}.MakeAgent(c, 0));
      } else {
        MakeTeam(c);
      }
    }
  }

  // The team's controller, as soty-play match makes it (team::MakeTeamController): every
  // robot's agent with R's model or rule.
  void MakeTeam(const agent::AgentConfig& c) {
    const int k = o.team_size;
    const pipeline::Intervention intervention{o.model, o.policy};
    std::vector<agent::Agent> agents;
    for (int i = 0; i < k; ++i) agents.push_back(intervention.MakeAgent(c, 0));
    std::optional<team::Strategy> strategy;
    if (!o.team_play.strategy.empty()) {
      book = team::LoadStrategyBook(o.team_play, k);
      strategy = team::FindStrategy(book, o.team_play, o.team_play.strategy, "`strategy`");
    }
    controller = team::MakeTeamController(strategy, o.team_play.zone, team::LoadSetPlays(o.team_play),
                                    std::move(agents));
    zone = dynamic_cast<team::ZoneController*>(controller.get());
    for (int i = 0; i < k; ++i)
      team_firmware.emplace_back(o.firmware, o.field, o.max_speed, o.max_acceleration,
                                 o.wheel_track);
    own_last.assign(static_cast<std::size_t>(k), Pose{});
    own_seen.assign(static_cast<std::size_t>(k), false);
    own_v.assign(static_cast<std::size_t>(k), VelocityTracker());
  }

  // After a placement: the robots were moved, so every history restarts.
  void ResetTeam() {
    if (agent) agent->Reset();
    if (controller) controller->Reset();
    self_v.Reset();
    for (link::Firmware& f : team_firmware) f.Reset();
    for (VelocityTracker& v : own_v) v.Reset();
    ball_v.Reset();
    opp_v.Reset();
  }

  Verdict DecideTeam(const net::Environment& env, double t, bool first, double previous,
                     HostOutput* out);

  std::string VisionName() const {
    return o.video.empty() ? "camera " + std::to_string(o.camera) : o.video;
  }


  void OpenLog(bool with_opponent) {
    num_robots = with_opponent ? 2 : 1;
    if (o.record_path.empty() || writer || log_failed) return;
    std::vector<std::int32_t> teams, ids;
    for (int k = 0; k < num_robots; ++k) {
      teams.push_back(k);
      ids.push_back(static_cast<std::int32_t>(k == 0 ? o.robot : o.opponent));
    }
    const std::string colour = o.yellow ? "yellow" : "blue";
    WriteHeader(teams, ids,
                "match host: R is " + colour + " " + std::to_string(o.robot) + ", O is " +
                    (o.yellow ? "blue " : "yellow ") + std::to_string(o.opponent));
  }

  // Three a side: the team's K robots (team 0, ids 0..K-1), then the other team's robots in
  // the first frame (team 1, by id).
  void OpenTeamLog(const std::vector<net::RobotState>& theirs) {
    num_robots = o.team_size + static_cast<int>(theirs.size());
    for (const net::RobotState& q : theirs) {
      log_opponents.push_back(q.id);
      opp_last.push_back({{q.x, q.y}, q.orientation});
    }
    if (o.record_path.empty() || writer || log_failed) return;
    std::vector<std::int32_t> teams, ids;
    for (int k = 0; k < o.team_size; ++k) {
      teams.push_back(0);
      ids.push_back(k);
    }
    for (std::uint32_t id : log_opponents) {
      teams.push_back(1);
      ids.push_back(static_cast<std::int32_t>(id));
    }
    const std::string colour = o.yellow ? "yellow" : "blue";
    WriteHeader(teams, ids,
                "match host, " + std::to_string(o.team_size) + " a side: R's team is " + colour +
                    " ids 0-" + std::to_string(o.team_size - 1) + " (" +
                    (zone ? zone->strategy().name + " " +
                                std::string(team::ZoneName(zone->config().zone)) + " zone" +
                                (zone->config().set_plays ? " with set plays" : "")
                          : std::string("independent ASMs")) +
                    "), O's team " + (o.yellow ? "blue" : "yellow") + " (" +
                    std::to_string(log_opponents.size()) + " robots)");
  }

  void WriteHeader(const std::vector<std::int32_t>& teams, const std::vector<std::int32_t>& ids,
                   const std::string& who) {
    io::GameLogHeader h;
    h.field = o.field;
    h.frame_period = 1.0 / 60.0;
    h.source = o.UsesCamera() ? "video" : "udp";
    h.team_names = {"R", "O"};
    h.team_sides = {o.defend, Opposite(o.defend)};
    h.created_at = NowIso();
    h.robot_team = teams;
    h.robot_id = ids;
    h.notes = who + "; vision " + o.vision.ToString() +
              (!o.play    ? "; recorded only"
               : o.model  ? "; R's intervention model " + o.model->uuid
               : o.policy ? "; R's intervention rule " + o.policy_name
                          : "; R without intervention");
    io::GameLogWriterOptions wo;
    wo.overwrite = o.overwrite;
    writer = std::make_unique<io::GameLogWriter>(o.record_path, h, wo);
  }

  Verdict Decide(const net::Environment& frame, double t, bool first, double previous,
                 double now, HostOutput* out);

  HostOutput StopOutput(Vec2 where) {
    HostOutput s;
    s.stop = true;
    s.command.destination = where;
    s.command.velocity_level = 0;
    s.command.exit_action = true;
    s.packet = link::Encode(o.field, s.command);
    s.wheels = {o.robot, o.yellow, 0.0, 0.0};
    firmware.Reset();
    for (int k = 0; k < static_cast<int>(team_firmware.size()); ++k) {
      team_firmware[static_cast<std::size_t>(k)].Reset();
      s.team_wheels.push_back({static_cast<std::uint32_t>(k), o.yellow, 0.0, 0.0});
      s.team_packets.push_back(s.packet);
    }
    ++counters.stops;
    return s;
  }
};

void CheckHostOutputs(const HostOptions& o) {
  std::vector<std::string> inputs;
  if (!o.model_path.empty()) inputs.push_back(o.model_path);
  if (!o.record_path.empty()) io::CheckOutputFile(o.record_path, "`record`", inputs, o.overwrite);
  if (!o.stats_json.empty()) {
    io::CheckOutputFile(o.stats_json, "`stats_json`", inputs, o.overwrite);
    if (!o.record_path.empty() &&
        std::filesystem::weakly_canonical(o.record_path) ==
            std::filesystem::weakly_canonical(o.stats_json))
      throw UsageError("`stats_json` " + o.stats_json + ": is the `record` file too; choose "
                       "another name");
  }
}

HostCore::HostCore(const HostOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw UsageError(why);
  CheckHostOutputs(options);
  impl_ = std::make_unique<Impl>(options);
}

HostCore::~HostCore() {
  try {
    CloseLog();
  } catch (const std::exception& e) {
    LogWarn(std::string("match host: closing the live log: ") + e.what());
  }
}

Verdict HostCore::OnVision(std::span<const std::uint8_t> bytes, std::size_t wire_size, double now,
                           HostOutput* out) {
  Impl& m = *impl_;
  ++m.counters.datagrams;
  m.pending.reset();
  if (wire_size > net::kMaxDatagram || bytes.size() > net::kMaxDatagram) {
    ++m.counters.oversized;
    return Verdict::kOversized;
  }
  const std::optional<net::Environment> env = net::DecodeEnvironment(bytes);
  if (!env) {
    ++m.counters.malformed;
    return Verdict::kMalformed;
  }
  const double previous = m.clock.last();
  const bool first = !m.clock.started();
  const std::optional<double> t = m.clock.FromStep(env->step, now);
  if (!t) {
    ++m.counters.old;
    return Verdict::kOld;
  }
  return m.Decide(*env, *t, first, previous, now, out);
}

Verdict HostCore::OnFrame(const net::Environment& frame, double time, double now,
                          HostOutput* out) {
  Impl& m = *impl_;
  ++m.counters.datagrams;
  m.pending.reset();
  const double previous = m.clock.last();
  const bool first = !m.clock.started();
  if (!m.clock.FromTime(time, now)) {
    ++m.counters.old;
    return Verdict::kOld;
  }
  return m.Decide(frame, time, first, previous, now, out);
}

// The frame's decision, whichever source it came from: `t` is its time (seconds), `previous`
// the last frame's, `first` true for the first frame.
Verdict HostCore::Impl::Decide(const net::Environment& frame, double t, bool first,
                               double previous, double now, HostOutput* out) {
  Impl& m = *this;
  const net::Environment* env = &frame;
  m.last_vision = now;
  if (env->has_field && !m.field_checked) {
    m.field_checked = true;
    const FieldGeometry& f = m.o.field;
    const net::FieldSize& g = env->field;
    if (std::abs(g.length - f.length) > 1e-3 || std::abs(g.width - f.width) > 1e-3 ||
        std::abs(g.goal_width - f.goal_width) > 1e-3 ||
        std::abs(g.goal_depth - f.goal_depth) > 1e-3)
      LogWarn("match host: the simulator's field is " + std::to_string(g.length) + " x " +
              std::to_string(g.width) + " m (goal " + std::to_string(g.goal_width) + " x " +
              std::to_string(g.goal_depth) + "), `field` " + f.name + " is " +
              std::to_string(f.length) + " x " + std::to_string(f.width) +
              " m: R plays on `field`'s geometry");
  }
  if (m.controller) return m.DecideTeam(*env, t, first, previous, out);
  const auto& ours = m.o.yellow ? env->yellow : env->blue;
  const auto& theirs = m.o.yellow ? env->blue : env->yellow;
  const net::RobotState* r = Find(ours, m.o.robot);
  const net::RobotState* opp = Find(theirs, m.o.opponent);
  *out = HostOutput{};
  if (!env->has_ball) {
    ++m.counters.no_ball;
    *out = m.StopOutput(r ? Vec2{r->x, r->y} : Vec2{});
    return Verdict::kNoBall;
  }
  if (!r) {
    ++m.counters.no_robot;
    *out = m.StopOutput({});
    return Verdict::kNoRobot;
  }
  if (m.num_robots == 0) m.OpenLog(opp != nullptr);
  const Pose self{{r->x, r->y}, r->orientation};
  const Vec2 ball{env->ball.x, env->ball.y};
  m.last_ball = ball;
  Pose other = m.last_o;
  if (opp) {
    other = {{opp->x, opp->y}, opp->orientation};
    m.last_o = other;
    m.have_o = true;
  }
  const bool has_opponent = opp != nullptr || (m.num_robots > 1 && m.have_o);
  if (first) m.log_t0 = t;

  if (m.o.self_referee &&
      m.ref.SelfReferee(ball, self, m.have_o ? &other : nullptr, m.last_o, m.num_robots, out,
                        &m.pending_events))
    m.ResetTeam();

  // Latency compensation: where everything will be `latency_ms` from now (velocities from the
  // packets' times, as the agent estimates them).
  m.ball_v.Push(t, ball);
  m.self_v.Push(t, self.position);
  if (has_opponent) m.opp_v.Push(t, other.position);
  const double ahead = m.o.latency_ms * 1e-3;
  agent::Observation ob;
  ob.time = t;
  ob.state = m.ref.state();
  ob.ball = ball + m.ball_v.Velocity() * ahead;
  ob.self = {self.position + m.self_v.Velocity() * ahead, self.heading};
  ob.opponent = {other.position + m.opp_v.Velocity() * ahead, other.heading};
  ob.has_opponent = has_opponent;

  io::FrameRecord rec;
  rec.time = t - m.log_t0;
  rec.ball = ball;
  rec.robots.push_back(self);
  rec.robots_observed.push_back(1);
  rec.action.push_back(-1);
  if (m.num_robots > 1) {
    rec.robots.push_back(other);  // O's last pose when it is not in this frame: a placeholder
    rec.robots_observed.push_back(opp != nullptr ? 1 : 0);
    rec.action.push_back(-1);
  }
  ++m.counters.frames;
  if (!m.o.play) {
    m.pending = std::move(rec);
    return Verdict::kFrame;
  }

  out->decision = m.agent->Step(ob);
  rec.action[0] = static_cast<std::int8_t>(out->decision.action);
  m.pending = std::move(rec);
  if (m.ref.held()) {
    ++m.counters.held;
    HostOutput s = m.StopOutput(self.position);
    s.decision = out->decision;
    s.replacement = out->replacement;
    s.referee_out = out->referee_out;
    --m.counters.stops;  // a hold is counted in `held`, not as a fail-safe stop
    *out = s;
    return Verdict::kFrame;
  }
  out->command = out->decision.command;
  out->packet = link::Encode(m.o.field, out->command);
  // The remote-brainless scheme: the robot's firmware runs here, on what vision shows.
  m.firmware.Receive(out->packet);
  std::vector<Pose> obstacles;
  for (const auto* team : {&env->blue, &env->yellow})
    for (const net::RobotState& q : *team)
      if (&q != r) obstacles.push_back({{q.x, q.y}, q.orientation});
  const link::IrReadings ir = link::SenseIr(ob.self, m.o.robot_size, obstacles, m.o.robot_size);
  const double dt = first ? 1.0 / 60.0 : std::clamp(t - previous, 1e-3, 0.1);
  const link::WheelSpeeds w = m.firmware.Update(ob.self, ir, dt);
  out->wheels = {m.o.robot, m.o.yellow, w.left / m.o.wheel_radius, w.right / m.o.wheel_radius};
  return Verdict::kFrame;
}

// Three a side: the team's controller decides every robot; each robot's firmware runs here.
Verdict HostCore::Impl::DecideTeam(const net::Environment& env, double t, bool first,
                                   double previous, HostOutput* out) {
  const int kk = o.team_size;
  const auto& ours = o.yellow ? env.yellow : env.blue;
  std::vector<net::RobotState> theirs = o.yellow ? env.blue : env.yellow;
  std::sort(theirs.begin(), theirs.end(),
            [](const net::RobotState& a, const net::RobotState& b) { return a.id < b.id; });
  *out = HostOutput{};
  std::vector<bool> found(static_cast<std::size_t>(kk), false);
  bool any = false, all = true;
  for (int k = 0; k < kk; ++k) {
    const auto ki = static_cast<std::size_t>(k);
    if (const net::RobotState* q = Find(ours, static_cast<std::uint32_t>(k))) {
      own_last[ki] = {{q->x, q->y}, q->orientation};
      own_seen[ki] = true;
      found[ki] = true;
      any = true;
    } else {
      all = false;
    }
  }
  if (!env.has_ball) {
    ++counters.no_ball;
    *out = StopOutput(found[0] ? own_last[0].position : Vec2{});
    return Verdict::kNoBall;
  }
  if (!any) {
    ++counters.no_robot;
    *out = StopOutput({});
    return Verdict::kNoRobot;
  }
  // A robot missing from this frame is stopped (the others play); the controller sees it
  // where it was last (a robot never seen yet: the centre of its own goal line).
  if (!all) ++counters.no_robot;
  if (num_robots == 0) OpenTeamLog(theirs);
  if (first) log_t0 = t;
  const Vec2 ball{env.ball.x, env.ball.y};
  last_ball = ball;

  // Latency compensation of the ball and the team's robots (velocities from the same times).
  const double ahead = o.latency_ms * 1e-3;
  ball_v.Push(t, ball);
  team::TeamObservation ob;
  ob.time = t;
  ob.state = ref.state();
  if (ref.state() != PlayState::kPlay) ob.restart = ref.restart();
  ob.ball = ball + ball_v.Velocity() * ahead;
  for (int k = 0; k < kk; ++k) {
    const auto ki = static_cast<std::size_t>(k);
    if (!own_seen[ki]) {
      ob.own.push_back({{Sign(o.defend) * o.field.HalfLength(), 0.0}, 0.0});
      continue;
    }
    if (found[ki]) own_v[ki].Push(t, own_last[ki].position);
    ob.own.push_back({own_last[ki].position + own_v[ki].Velocity() * ahead, own_last[ki].heading});
  }
  for (const net::RobotState& q : theirs) ob.opponents.push_back({{q.x, q.y}, q.orientation});
  ob.team = 0;
  ob.side = o.defend;
  ob.field = o.field;

  io::FrameRecord rec;
  rec.time = t - log_t0;
  rec.ball = ball;
  for (int k = 0; k < kk; ++k) {
    const auto ki = static_cast<std::size_t>(k);
    rec.robots.push_back(own_seen[ki] ? own_last[ki] : ob.own[ki]);  // as seen, not predicted
    rec.robots_observed.push_back(found[ki] ? 1 : 0);
    rec.action.push_back(-1);
  }
  for (std::size_t j = 0; j < log_opponents.size(); ++j) {
    const net::RobotState* q = Find(theirs, log_opponents[j]);
    if (q) opp_last[j] = {{q->x, q->y}, q->orientation};
    rec.robots.push_back(opp_last[j]);  // its last pose when it is not in this frame
    rec.robots_observed.push_back(q ? 1 : 0);
    rec.action.push_back(-1);
  }
  ++counters.frames;

  const std::vector<agent::Decision> d = controller->Step(ob);
  if (static_cast<int>(d.size()) != kk)
    throw UsageError("match host: the team's controller gave " + std::to_string(d.size()) +
                     " decisions for " + std::to_string(kk) + " robots");
  for (int k = 0; k < kk; ++k)
    rec.action[static_cast<std::size_t>(k)] =
        static_cast<std::int8_t>(d[static_cast<std::size_t>(k)].action);
  pending = std::move(rec);
  if (ref.held()) {
    ++counters.held;
    *out = StopOutput(ob.own[0].position);
    out->decision = d[0];
    --counters.stops;  // a hold is counted in `held`, not as a fail-safe stop
    return Verdict::kFrame;
  }
  out->decision = d[0];
  std::vector<Pose> everyone;  // for the IR sensors: every robot in the frame
  for (const auto* side : {&env.blue, &env.yellow})
    for (const net::RobotState& q : *side) everyone.push_back({{q.x, q.y}, q.orientation});
  const double dt = first ? 1.0 / 60.0 : std::clamp(t - previous, 1e-3, 0.1);
  const HostOutput stop_cmd = [&] {
    HostOutput s;
    s.command.velocity_level = 0;
    s.command.exit_action = true;
    return s;
  }();
  for (int k = 0; k < kk; ++k) {
    const auto ki = static_cast<std::size_t>(k);
    link::Firmware& fw = team_firmware[ki];
    if (!found[ki]) {  // not in this frame: stopped
      fw.Reset();
      link::RobotCommand c = stop_cmd.command;
      c.destination = ob.own[ki].position;
      out->team_packets.push_back(link::Encode(o.field, c));
      out->team_wheels.push_back({static_cast<std::uint32_t>(k), o.yellow, 0.0, 0.0});
      continue;
    }
    const link::Packet packet = link::Encode(o.field, d[ki].command);
    fw.Receive(packet);
    std::vector<Pose> obstacles;
    for (const Pose& q : everyone)
      if (Distance(q.position, own_last[ki].position) > 1e-9) obstacles.push_back(q);
    const link::IrReadings ir = link::SenseIr(ob.own[ki], o.robot_size, obstacles, o.robot_size);
    const link::WheelSpeeds w = fw.Update(ob.own[ki], ir, dt);
    out->team_packets.push_back(packet);
    out->team_wheels.push_back({static_cast<std::uint32_t>(k), o.yellow, w.left / o.wheel_radius,
                                w.right / o.wheel_radius});
  }
  out->command = d[0].command;
  out->packet = out->team_packets[0];
  out->wheels = out->team_wheels[0];
  return Verdict::kFrame;
}

bool HostCore::OnReferee(std::span<const std::uint8_t> bytes, HostOutput* out) {
  Impl& m = *impl_;
  *out = HostOutput{};
  const std::optional<net::RefereeCommand> c = net::DecodeRefereeCommand(bytes);
  if (!c) {
    ++m.counters.referee_malformed;
    return false;
  }
  ++m.counters.referee_commands;
  if (m.ref.Answer(*c, m.last_ball, out, &m.pending_events)) m.ResetTeam();
  return true;
}

std::string HostCore::OnOperator(std::string_view line) {
  Impl& m = *impl_;
  std::istringstream in{std::string(line)};
  std::string verb, arg, extra;
  in >> verb >> arg >> extra;
  std::string text(line);
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  auto refuse = [&](const std::string& why) {
    ++m.counters.operator_refused;
    LogWarn("match host: operator command '" + text + "' refused: " + why);
    return why;
  };
  if (verb != "strategy" && verb != "zone")
    return refuse("not a command (strategy NAME, zone plain|modified)");
  if (arg.empty() || !extra.empty()) return refuse(verb + " takes one argument");
  if (!m.zone)
    return refuse(m.controller ? "the team plays without a strategy (start it with `strategy` S)"
                         : "one robot plays no strategy (`team_size` 3 `strategy` S)");
  if (verb == "strategy") {
    const team::Strategy* s = m.book.Find(arg);
    if (!s) return refuse("'" + arg + "' is not a strategy (" + m.book.Names() + ")");
    m.zone->SetStrategy(*s);
  } else {
    const std::optional<team::Zone> z = team::ZoneFromName(arg);
    if (!z) return refuse("the zone is plain or modified");
    m.zone->SetZone(*z);
  }
  ++m.counters.operator_commands;
  LogInfo("match host: operator: " + verb + " " + arg + " from the next frame on");
  return "";
}

std::string HostCore::strategy_name() const {
  return impl_->zone ? impl_->zone->strategy().name : std::string();
}

HostOutput HostCore::Stop() {
  Impl& m = *impl_;
  return m.StopOutput({});
}

void HostCore::RecordFrame() {
  Impl& m = *impl_;
  if (!m.writer || !m.pending) return;
  // A frame with a position no log may hold (io::NearField) is left out of the log, not
  // allowed to stop it.
  bool near = io::NearField(m.o.field, m.pending->ball);
  for (const Pose& p : m.pending->robots) near = near && io::NearField(m.o.field, p.position);
  if (!near) {
    if (m.off_field_frames++ == 0)
      LogWarn("match host: a frame with a position more than " +
              std::to_string(static_cast<int>(io::kMaxOffField * 100)) +
              " cm outside the field is not logged (nor any later one like it)");
    m.pending.reset();
    return;
  }
  try {
    const std::int64_t frame = m.writer->frames_written();
    for (io::Event e : m.pending_events) {
      e.frame = frame;
      m.writer->AddEvent(e);
      if (e.kind == EventKind::kEnd) m.log_ended = true;
    }
    m.pending_events.clear();
    m.writer->Append(*m.pending);
  } catch (const DataError& e) {
    // Never lose control of the robot over a log: stop logging, keep playing.
    LogWarn(std::string("match host: live log stopped: ") + e.what());
    m.writer.reset();
    m.log_failed = true;
  }
  m.pending.reset();
}

void HostCore::CloseLog() {
  if (impl_ && impl_->writer) {
    std::unique_ptr<io::GameLogWriter> w = std::move(impl_->writer);
    // A log closed by the host (duration over, SIGINT / SIGTERM, the game's end) ends with an
    // `end` event at its last frame; only a killed host leaves a log without one (cut).
    if (!impl_->log_ended && w->frames_written() > 0) {
      try {
        w->AddEvent({w->frames_written() - 1, EventKind::kEnd, -1});
      } catch (const DataError& e) {
        LogWarn(std::string("match host: ") + e.what());
      }
    }
    w->Close();
  }
}

std::optional<double> HostCore::last_vision() const {
  return impl_->last_vision;
}
bool HostCore::finished() const {
  return impl_->ref.finished();
}
const HostCounters& HostCore::counters() const {
  return impl_->counters;
}
HostCounters& HostCore::counters() {
  return impl_->counters;
}
std::array<int, 2> HostCore::score() const {
  return impl_->ref.score();
}
const HostOptions& HostCore::options() const {
  return impl_->o;
}

}  // namespace soty::host
