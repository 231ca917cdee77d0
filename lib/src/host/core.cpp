// HostCore: the match host's per-frame logic (see soty/host/host.hpp).
#include <algorithm>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <numbers>
#include <sstream>

#include "host/live_log.hpp"
#include "host/referee_adapter.hpp"
#include "host/team_driver.hpp"
#include "host/vision_clock.hpp"
#include "soty/core/error.hpp"
#include "soty/core/log.hpp"
#include "soty/features/situation.hpp"
#include "soty/host/host.hpp"
#include "soty/io/files.hpp"
#include "soty/pipeline/frame_loop.hpp"
#include "soty/team/zone_controller.hpp"

namespace soty::host {

bool HostOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  // The ranges, the field, the firmware and the self-referee's settings: from the table
  // (host.hpp); the rules between fields below.
  if (!opt::CheckAll(*this, why)) return false;
  std::string sub;
  if (self_referee && referee) return fail("give `referee` or `self_referee`, not both");
  if (referee_out && !self_referee) return fail("`referee_out` needs `self_referee`");
  if (model && policy) return fail("give a model or a policy, not both");
  if (!play && (self_referee || referee)) return fail("recording only: no referee");
  if (!video.empty() && camera >= 0) return fail("give `camera` or `video`, not both");
  if (UsesCamera() && calibration.empty())
    return fail(std::string(video.empty() ? "`camera`" : "`video`") + " needs `calibration`");
  if (!UsesCamera() && !calibration.empty()) return fail("`calibration` needs `camera` or `video`");
  if (team_size != 1 && team_size != 3)
    return fail("`team_size` must be 1 or 3 (got " + std::to_string(team_size) + ")");
  if (!team_play.IsValid(team_size, false, &sub)) return fail(sub);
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

// The host in parts: the vision clock, the referee (soty's or the league's), the team driver
// (one on one is a team of one) and the live log; Decide runs them on each frame.
struct HostCore::Impl {
  HostOptions o;
  HostCounters counters;
  VisionClock clock;  // time from the packets' step (simulated milliseconds)
  std::optional<double> last_vision;
  bool field_checked = false;  // the simulator's field compared with --field once
  RefereeAdapter ref{o, counters};
  TeamDriver team{o};
  LiveLog log{o};
  // The frame loop (pipeline::FrameLoop: referee, sensing, the team's controller, link),
  // made at the first frame with the team and the ball, when the log's robots are known.
  std::unique_ptr<pipeline::FrameLoop> loop;
  std::size_t events_seen = 0;  // the loop's events handed to the log
  Vec2 last_ball;               // metres, the ball in the last frame

  explicit Impl(const HostOptions& options) : o(options) {}

  // After a placement: the robots were moved, so every history restarts.
  void ResetTeam() { team.Reset(); }

  HostOutput StopOutput(Vec2 where) {
    ++counters.stops;
    return team.Stop(where);
  }

  // The loop's (and the log's) robots, at the first frame with the team and the ball: the
  // team's, then the others seen then (one on one: O if it is there).
  void StartLoop(const TeamFrame& f) {
    const int kk = o.team_size;
    std::vector<std::int32_t> teams, ids;
    std::vector<std::uint32_t> vision_ids;
    std::vector<std::size_t> layout;
    for (int k = 0; k < kk; ++k) {
      teams.push_back(0);
      ids.push_back(static_cast<std::int32_t>(team.ids()[static_cast<std::size_t>(k)]));
      vision_ids.push_back(team.ids()[static_cast<std::size_t>(k)]);
    }
    for (std::size_t j = 0; j < f.opponent_ids.size(); ++j) {
      if (!f.opponents_found[j]) continue;
      teams.push_back(1);
      ids.push_back(static_cast<std::int32_t>(f.opponent_ids[j]));
      vision_ids.push_back(f.opponent_ids[j]);
      layout.push_back(j);
    }
    team.SetLayout(layout);
    ref.SetRobots(vision_ids, kk);
    const std::string colour = o.yellow ? "yellow" : "blue";
    const std::string other = o.yellow ? "blue" : "yellow";
    team::ZoneController* zone = team.zone();
    log.Open(teams, ids,
             kk == 1
                 ? "match host: R is " + colour + " " + std::to_string(o.robot) + ", O is " +
                       other + " " + std::to_string(o.opponent)
                 : "match host, " + std::to_string(kk) + " a side: R's team is " + colour +
                       " ids 0-" + std::to_string(kk - 1) + " (" +
                       (zone ? zone->strategy().name + " " +
                                   std::string(team::ZoneName(zone->config().zone)) + " zone" +
                                   (zone->config().set_plays ? " with set plays" : "")
                             : std::string("independent ASMs")) +
                       "), O's team " + other + " (" + std::to_string(layout.size()) + " robots)");
    pipeline::LoopConfig lc;
    lc.referee_stage = &ref;
    lc.pitch.field = o.field;
    lc.pitch.frame_period = 1.0 / 60.0;
    lc.pitch.robot_size = o.robot_size;
    lc.pitch.ball_radius = o.ball_radius;
    lc.sides = {o.defend, Opposite(o.defend)};
    for (int k = 0; k < kk; ++k) lc.slots.push_back({0, k});
    for (std::size_t j = 0; j < layout.size(); ++j) lc.slots.push_back({1, static_cast<int>(j)});
    lc.driven = {o.play, false};
    lc.controllers[0] = team.TakeController();
    lc.log_observed = true;
    loop = std::make_unique<pipeline::FrameLoop>(std::move(lc));
  }

  Verdict Decide(const net::Environment& frame, double t, bool first, double previous, double now,
                 HostOutput* out);
};

void CheckHostOutputs(const HostOptions& o) {
  std::vector<std::string> inputs;
  if (!o.model_path.empty()) inputs.push_back(o.model_path);
  if (!o.record_path.empty()) io::CheckOutputFile(o.record_path, "`record`", inputs, o.overwrite);
  if (!o.stats_json.empty()) {
    io::CheckOutputFile(o.stats_json, "`stats_json`", inputs, o.overwrite);
    if (!o.record_path.empty() && std::filesystem::weakly_canonical(o.record_path) ==
                                      std::filesystem::weakly_canonical(o.stats_json))
      throw UsageError("`stats_json` " + o.stats_json +
                       ": is the `record` file too; choose "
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
  m.log.DropPending();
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

Verdict HostCore::OnFrame(const net::Environment& frame, double time, double now, HostOutput* out) {
  Impl& m = *impl_;
  ++m.counters.datagrams;
  m.log.DropPending();
  const double previous = m.clock.last();
  const bool first = !m.clock.started();
  if (!m.clock.FromTime(time, now)) {
    ++m.counters.old;
    return Verdict::kOld;
  }
  return m.Decide(frame, time, first, previous, now, out);
}

// The frame's decision, whichever source it came from: `t` is its time (seconds), `previous`
// the last frame's, `first` true for the first frame. One on one and three a side alike: the
// frame loop's stages on vision's frame (referee, what the team sees, its controller, the
// commands), then each robot's firmware here and the frame to the live log.
Verdict HostCore::Impl::Decide(const net::Environment& env, double t, bool first, double previous,
                               double now, HostOutput* out) {
  last_vision = now;
  if (env.has_field && !field_checked) {
    field_checked = true;
    const FieldGeometry& f = o.field;
    const net::FieldSize& g = env.field;
    if (std::abs(g.length - f.length) > 1e-3 || std::abs(g.width - f.width) > 1e-3 ||
        std::abs(g.goal_width - f.goal_width) > 1e-3 ||
        std::abs(g.goal_depth - f.goal_depth) > 1e-3)
      LogWarn("match host: the simulator's field is " + std::to_string(g.length) + " x " +
              std::to_string(g.width) + " m (goal " + std::to_string(g.goal_width) + " x " +
              std::to_string(g.goal_depth) + "), `field` " + f.name + " is " +
              std::to_string(f.length) + " x " + std::to_string(f.width) +
              " m: R plays on `field`'s geometry");
  }
  if (first) log.t0 = t;
  const TeamFrame& f = team.Read(env, t - log.t0);
  const int kk = o.team_size;
  *out = HostOutput{};
  if (!env.has_ball) {
    ++counters.no_ball;
    *out = StopOutput(f.found[0] ? f.own[0].position : Vec2{});
    return Verdict::kNoBall;
  }
  if (f.found_count == 0) {
    ++counters.no_robot;
    *out = StopOutput({});
    return Verdict::kNoRobot;
  }
  // A robot missing from this frame is stopped (the others play); the controller sees it
  // where it was last (a robot never seen yet: the centre of its own goal line).
  if (f.found_count < kk) ++counters.no_robot;
  last_ball = f.ball;
  if (!loop) StartLoop(f);
  if (loop->finished()) {  // soty's referee ended the game: the robots stand
    *out = StopOutput(f.own[0].position);
    return Verdict::kFrame;
  }
  loop->Step(team);
  ++counters.frames;
  ref.TakeOutputs(out);
  const auto& events = loop->result().events;
  for (; events_seen < events.size(); ++events_seen) log.events()->push_back(events[events_seen]);
  log.SetPending(loop->record());
  if (!team.plays()) return Verdict::kFrame;
  const agent::Decision& d0 = loop->decision(0);
  if (ref.held()) {
    ++counters.held;
    HostOutput s = team.Stop(f.own[0].position);  // a hold is counted in `held`, not as a stop
    s.decision = d0;
    s.replacement = std::move(out->replacement);
    s.referee_out = out->referee_out;
    *out = std::move(s);
    return Verdict::kFrame;
  }
  out->decision = d0;
  const double dt = first ? 1.0 / 60.0 : std::clamp(t - previous, 1e-3, 0.1);
  team.Drive(dt, out);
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
  if (m.ref.Answer(*c, m.last_ball, out)) m.ResetTeam();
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
  team::ZoneController* zone = m.team.zone();
  if (!zone)
    return refuse(m.o.team_size > 1
                      ? "the team plays without a strategy (start it with `strategy` S)"
                      : "one robot plays no strategy (`team_size` 3 `strategy` S)");
  if (verb == "strategy") {
    const team::Strategy* s = m.team.book().Find(arg);
    if (!s) return refuse("'" + arg + "' is not a strategy (" + m.team.book().Names() + ")");
    zone->SetStrategy(*s);
  } else {
    const std::optional<team::Zone> z = team::ZoneFromName(arg);
    if (!z) return refuse("the zone is plain or modified");
    zone->SetZone(*z);
  }
  ++m.counters.operator_commands;
  LogInfo("match host: operator: " + verb + " " + arg + " from the next frame on");
  return "";
}

std::string HostCore::strategy_name() const {
  return impl_->team.zone() ? impl_->team.zone()->strategy().name : std::string();
}

HostOutput HostCore::Stop() {
  Impl& m = *impl_;
  return m.StopOutput({});
}

void HostCore::RecordFrame() {
  impl_->log.Record();
}

void HostCore::CloseLog() {
  if (impl_) impl_->log.Close();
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
