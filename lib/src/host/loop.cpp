// RunHost: HostCore behind sockets (or a camera), the serial port and the clock; RecordUdp.
#include <poll.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "soty/core/error.hpp"
#include "soty/core/log.hpp"
#include "soty/host/host.hpp"
#include "soty/host/serial.hpp"
#include "soty/io/files.hpp"
#include "soty/vision/source.hpp"

namespace soty::host {

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point t) {
  return std::chrono::duration<double>(t.time_since_epoch()).count();
}

// Stops go out this many times at exit (a datagram may be lost; commands are latched).
constexpr int kExitStops = 3;

class Outputs {
 public:
  explicit Outputs(const HostOptions& o) : o_(o) {
    if (!o.rf_device.empty()) serial_.emplace(o.rf_device, o.baud);
  }
  // R's command on every configured output.
  void Command(const HostOutput& out, HostCounters* c) {
    if (!o_.play) return;
    if (o_.commands) {
      net::TeamPacket p;  // a team's robots in one packet
      if (out.team_wheels.empty())
        p.commands.push_back(out.wheels);
      else
        p.commands = out.team_wheels;
      if (!socket_.SendTo(*o_.commands, net::EncodeTeamPacket(p))) ++c->send_failures;
    }
    if (serial_ || o_.rf_udp) {
      auto send = [&](std::uint8_t id, const link::Packet& packet) {
        const SerialFrame f = EncodeSerialFrame(id, packet);
        if (serial_ && !serial_->Write(f)) ++c->send_failures;
        if (o_.rf_udp && !socket_.SendTo(*o_.rf_udp, f)) ++c->send_failures;
      };
      if (out.team_packets.empty())
        send(static_cast<std::uint8_t>(o_.robot), out.packet);
      else
        for (std::size_t k = 0; k < out.team_packets.size(); ++k)
          send(static_cast<std::uint8_t>(k), out.team_packets[k]);
    }
  }
  // Placements and referee decisions.
  void Extras(const HostOutput& out, HostCounters* c) {
    if (out.replacement && o_.commands &&
        !socket_.SendTo(*o_.commands, net::EncodeTeamPacket(*out.replacement)))
      ++c->send_failures;
    if (out.referee_out && o_.referee_out &&
        !socket_.SendTo(*o_.referee_out, net::EncodeRefereeCommand(*out.referee_out)))
      ++c->send_failures;
    if (out.placement && !socket_.SendTo(o_.placement, net::EncodePlacement(*out.placement)))
      ++c->send_failures;
  }

 private:
  const HostOptions& o_;
  net::UdpSocket socket_;
  std::optional<SerialPort> serial_;
};

// An overhead camera (or a video file standing in for one) as the host's vision: frames through
// the detector, turned into the frames FIRASim's datagrams give (R and O found by patch colour
// and id, objects not found left out, as a simulator leaves out what is not on the field).
class CameraVision {
 public:
  explicit CameraVision(const HostOptions& o) : source_(Options(o)) {
    const vision::Calibration& cal = source_.calibration();
    const FieldGeometry& f = o.field;
    if (cal.field.name != f.name || std::abs(cal.field.length - f.length) > 1e-6 ||
        std::abs(cal.field.width - f.width) > 1e-6)
      throw DataError(o.calibration, "field.name",
                      "is " + cal.field.name + " but the host plays on " + f.name + " (`field`)");
    for (std::size_t k = 0; k < cal.robot_team.size(); ++k) {
      const std::string& colour = cal.layout.team_colours[cal.robot_team[k] == 0 ? 0 : 1];
      if (colour != "blue" && colour != "yellow")
        throw DataError(o.calibration, "layout.team_colours",
                        "'" + colour + "' is neither blue nor yellow: the host finds R and O by "
                        "their team patch's colour (`team`)");
      yellow_.push_back(colour == "yellow");
    }
    auto has = [&](bool yellow, std::uint32_t id) {
      for (std::size_t k = 0; k < yellow_.size(); ++k)
        if (yellow_[k] == yellow && cal.robot_id[k] == static_cast<std::int32_t>(id)) return true;
      return false;
    };
    if (!has(o.yellow, o.robot))
      throw DataError(o.calibration, "robots",
                      std::string("no ") + (o.yellow ? "yellow" : "blue") + " robot with id " +
                          std::to_string(o.robot) + " (`team`, `robot`) to look for");
    if (!has(!o.yellow, o.opponent))
      LogWarn(o.calibration + ": robots: no " + (o.yellow ? "blue" : "yellow") + " robot with id " +
              std::to_string(o.opponent) + " (`opponent`): R plays solo");
  }

  // The next frame into *env and *time (seconds: the video's timestamps or the camera's
  // clock); false at the end of the video.
  bool Next(net::Environment* env, double* time) {
    if (!source_.Next(&obs_)) return false;
    const vision::Calibration& cal = source_.calibration();
    *env = net::Environment{};
    env->has_frame = true;
    env->has_ball = obs_.ball_observed;
    env->ball.x = obs_.ball.x;
    env->ball.y = obs_.ball.y;
    for (std::size_t k = 0; k < obs_.robots.size(); ++k) {
      if (!obs_.robots_observed[k]) continue;
      net::RobotState r;
      r.id = static_cast<std::uint32_t>(cal.robot_id[k]);
      r.x = obs_.robots[k].position.x;
      r.y = obs_.robots[k].position.y;
      r.orientation = WrapAngle(obs_.robots[k].heading);
      (yellow_[k] ? env->yellow : env->blue).push_back(r);
    }
    *time = obs_.time;
    return true;
  }
  // How long until the next frame may be read (zero or less: now). A camera's read waits for
  // its frame; a video file's frame i is due at `first` (frame 0's grab) + i frame periods.
  Clock::duration Wait(Clock::time_point first, Clock::time_point now) const {
    if (source_.live() || source_.frames() == 0) return Clock::duration::zero();
    return first +
           std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
               static_cast<double>(source_.frames()) * source_.frame_period())) -
           now;
  }
  Clock::time_point grabbed() const { return source_.grabbed(); }
  const vision::ObservationSource& source() const { return source_; }

 private:
  static vision::SourceOptions Options(const HostOptions& o) {
    vision::SourceOptions s;
    s.video = o.video;
    s.camera = o.camera;
    s.calibration = o.calibration;
    s.video_flag = "`video`";
    return s;
  }
  vision::ObservationSource source_;
  vision::FrameObservation obs_;
  std::vector<bool> yellow_;  // shape = [K]: the calibration's robot k is yellow
};

std::string Fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

}  // namespace

LatencyStats ComputeLatency(std::vector<double> s, double late_us) {
  LatencyStats l;
  l.frames = static_cast<long long>(s.size());
  if (s.empty()) return l;
  std::sort(s.begin(), s.end());
  auto at = [&](double q) {
    const std::size_t i =
        static_cast<std::size_t>(std::ceil(q * static_cast<double>(s.size()))) - 1;
    return s[std::min(i, s.size() - 1)];
  };
  l.p50_us = at(0.50);
  l.p99_us = at(0.99);
  l.max_us = s.back();
  double sum = 0;
  for (double v : s) {
    sum += v;
    if (v > late_us) ++l.late;
  }
  l.mean_us = sum / static_cast<double>(s.size());
  return l;
}

std::string HostStatsJson(const HostResult& r) {
  const HostCounters& c = r.counters;
  const LatencyStats& l = r.latency;
  auto i = [](long long v) { return std::to_string(v); };
  std::string j = "{";
  j += "\"latency_us\": {\"frames\": " + i(l.frames) + ", \"p50\": " + Fmt("%.1f", l.p50_us) +
       ", \"p99\": " + Fmt("%.1f", l.p99_us) + ", \"max\": " + Fmt("%.1f", l.max_us) +
       ", \"mean\": " + Fmt("%.1f", l.mean_us) + ", \"late\": " + i(l.late) + "}";
  j += ", \"datagrams\": " + i(c.datagrams) + ", \"frames\": " + i(c.frames) +
       ", \"oversized\": " + i(c.oversized) + ", \"malformed\": " + i(c.malformed) +
       ", \"old\": " + i(c.old) + ", \"no_robot\": " + i(c.no_robot) +
       ", \"no_ball\": " + i(c.no_ball) + ", \"held\": " + i(c.held) +
       ", \"stops\": " + i(c.stops) + ", \"stale_periods\": " + i(c.stale_periods) +
       ", \"referee_commands\": " + i(c.referee_commands) +
       ", \"referee_malformed\": " + i(c.referee_malformed) +
       ", \"placements\": " + i(c.placements) + ", \"send_failures\": " + i(c.send_failures) +
       ", \"operator_commands\": " + i(c.operator_commands) +
       ", \"operator_refused\": " + i(c.operator_refused);
  j += ", \"team_size\": " + std::to_string(r.team_size) + ", \"strategy\": \"" + r.strategy + "\"";
  j += ", \"score\": [" + std::to_string(r.score[0]) + ", " + std::to_string(r.score[1]) + "]";
  j += ", \"wall_seconds\": " + Fmt("%.3f", r.wall_seconds) + "}";
  return j;
}

HostResult RunHost(const HostOptions& options, const std::atomic<bool>* stop) {
  HostCore core(options);  // validates the options
  const HostOptions& o = core.options();
  std::optional<net::UdpSocket> vision;
  std::optional<CameraVision> camera;
  if (o.UsesCamera())
    camera.emplace(o);
  else
    vision = net::ListenFor("`vision`", o.vision);
  std::optional<net::UdpSocket> referee;
  if (o.referee) referee = net::ListenFor("`referee`", *o.referee);
  std::optional<net::UdpSocket> operator_commands;
  if (o.operator_port) operator_commands = net::ListenFor("`operator`", *o.operator_port);
  Outputs outputs(o);
  HostCounters& counters = core.counters();

  std::vector<double> latency_us;
  latency_us.reserve(1 << 16);
  std::vector<std::uint8_t> buffer(net::kMaxDatagram + 1);  // one more: oversized is seen
  const Clock::time_point start = Clock::now();
  const auto stale = std::chrono::duration<double, std::milli>(o.stale_ms);
  Clock::time_point last_stop = start - std::chrono::hours(1);
  bool was_stale = false;
  HostOutput out;
  Clock::time_point first_frame = start;  // the camera's first frame, for a video's pacing
  // A frame's outputs, whichever source it came from: received at `received`.
  const auto Handle = [&](Verdict v, Clock::time_point received) {
    if (v != Verdict::kFrame && v != Verdict::kNoRobot && v != Verdict::kNoBall) return;
    outputs.Command(out, &counters);
    if (v == Verdict::kFrame)
      latency_us.push_back(
          std::chrono::duration<double, std::micro>(Clock::now() - received).count());
    outputs.Extras(out, &counters);
    core.RecordFrame();
  };
  LogInfo("match host: vision " +
          (camera ? "from " + camera->source().name() + " (calibration " + o.calibration + ")"
                  : "on " + o.vision.ToString()) +
          (o.commands ? ", commands to " + o.commands->ToString() : std::string()) +
          (o.play ? "" : " (recording only)"));

  while (!(stop && stop->load())) {
    const Clock::time_point now = Clock::now();
    if (o.duration > 0 && now - start >= std::chrono::duration<double>(o.duration)) break;
    if (core.finished()) break;
    // Fail-safe: no vision for stale_ms (or none yet) means stop, again every stale_ms.
    const std::optional<double> lv = core.last_vision();
    const double since =
        lv ? Seconds(now) - *lv : std::chrono::duration<double>(now - start).count();
    if (since * 1e3 > o.stale_ms) {
      if (!was_stale) ++counters.stale_periods;
      was_stale = true;
      if (o.play && now - last_stop >= stale) {
        outputs.Command(core.Stop(), &counters);
        last_stop = now;
      }
    } else {
      was_stale = false;
    }

    // Wait at most 10 ms (the stop flag and stale checks) for vision: a datagram, or the
    // camera's next frame (a video file's when it is due), listening to the referee.
    int timeout_ms = 10;
    if (camera)
      timeout_ms = static_cast<int>(std::clamp<long long>(
          std::chrono::ceil<std::chrono::milliseconds>(camera->Wait(first_frame, Clock::now()))
              .count(),
          0, 10));
    pollfd fds[3] = {{vision ? vision->fd() : -1, POLLIN, 0},
                     {referee ? referee->fd() : -1, POLLIN, 0},
                     {operator_commands ? operator_commands->fd() : -1, POLLIN, 0}};
    const int r = ::poll(fds, 3, timeout_ms);
    if (camera && camera->Wait(first_frame, Clock::now()) <= Clock::duration::zero()) {
      net::Environment frame;
      double time = 0;
      if (!camera->Next(&frame, &time)) {
        LogInfo("match host: " + camera->source().name() + " ended after " +
                std::to_string(camera->source().frames()) + " frames");
        break;
      }
      const Clock::time_point grabbed = camera->grabbed();
      if (camera->source().frames() == 1) first_frame = grabbed;
      Handle(core.OnFrame(frame, time, Seconds(grabbed), &out), grabbed);
    }
    if (r <= 0) continue;
    if (vision && (fds[0].revents & POLLIN)) {
      while (const std::optional<net::Datagram> d =
                 vision->Receive(buffer, std::chrono::microseconds(0))) {
        Handle(core.OnVision(std::span(buffer.data(), d->size), d->wire_size,
                             Seconds(d->received), &out),
               d->received);
      }
    }
    if (referee && (fds[1].revents & POLLIN)) {
      while (const std::optional<net::Datagram> d =
                 referee->Receive(buffer, std::chrono::microseconds(0))) {
        if (d->oversized()) {
          ++counters.referee_malformed;
          continue;
        }
        if (core.OnReferee(std::span(buffer.data(), d->size), &out)) outputs.Extras(out, &counters);
      }
    }
    if (operator_commands && (fds[2].revents & POLLIN)) {
      while (const std::optional<net::Datagram> d =
                 operator_commands->Receive(buffer, std::chrono::microseconds(0))) {
        if (d->oversized()) {
          ++counters.operator_refused;
          continue;
        }
        core.OnOperator(std::string_view(reinterpret_cast<const char*>(buffer.data()), d->size));
      }
    }
  }
  if (o.play)
    for (int i = 0; i < kExitStops; ++i) outputs.Command(core.Stop(), &counters);
  core.CloseLog();

  HostResult result;
  result.counters = counters;
  result.latency = ComputeLatency(std::move(latency_us), o.late_ms * 1e3);
  result.score = core.score();
  result.team_size = o.team_size;
  result.strategy = core.strategy_name();
  result.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  const LatencyStats& l = result.latency;
  char line[320];
  std::snprintf(line, sizeof line,
                "match host: %lld frames in %.1f s; latency receive->send p50 %.1f us, p99 %.1f "
                "us, max %.1f us, %lld late (> %g ms); dropped %lld malformed, %lld oversized, "
                "%lld old; %lld stops",
                counters.frames, result.wall_seconds, l.p50_us, l.p99_us, l.max_us, l.late,
                o.late_ms, counters.malformed, counters.oversized, counters.old, counters.stops);
  LogInfo(line);
  if (o.self_referee)
    LogInfo("match host: self-referee score R " + std::to_string(result.score[0]) + " : O " +
            std::to_string(result.score[1]));
  if (!o.stats_json.empty()) {
    // Checked before the run (CheckHostOutputs); written whole or not at all.
    io::WriteTextFileAtomically(o.stats_json, HostStatsJson(result) + "\n");
  }
  return result;
}

bool RecordUdpOptions::IsValid(std::string* why) const {
  if (out.empty()) {
    if (why) *why = "`out` is required";
    return false;
  }
  if (!(duration >= 0 && duration <= 86400)) {
    if (why) *why = "`duration` must be in [0, 86400] s";
    return false;
  }
  return field.IsValid(why);
}

RecordUdpResult RecordUdp(const RecordUdpOptions& options, const std::atomic<bool>* stop) {
  std::string why;
  if (!options.IsValid(&why)) throw UsageError(why);
  io::CheckOutputFile(options.out, "`out`", {}, options.overwrite);  // before the socket
  HostOptions h;
  h.vision = options.vision;
  h.commands.reset();
  h.play = false;
  h.yellow = options.yellow;
  h.defend = options.defend;
  h.robot = options.robot;
  h.opponent = options.opponent;
  h.field = options.field;
  h.record_path = options.out;
  h.overwrite = options.overwrite;
  h.duration = options.duration;
  const HostResult r = RunHost(h, stop);
  RecordUdpResult out;
  out.datagrams = r.counters.datagrams;
  out.frames = r.counters.frames;
  out.dropped = r.counters.datagrams - r.counters.frames;
  return out;
}

}  // namespace soty::host
