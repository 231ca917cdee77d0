#pragma once
// The match host (docs/host.md): soty's agent playing live in a FIRASim-protocol simulator or
// with real robots. A real-time loop driven by incoming vision datagrams: decode, time from
// the packets' own step counter, velocities estimated from those times (by the agent), R's
// ASM (with a model, a rule, or neither), the command out (FIRASim wheel speeds through the
// host-side firmware; serial frames; UDP frames), the frame logged. One thread; the loop
// never sleeps on a fixed period, it waits for the next datagram.
//
// The vision may instead be an overhead camera (the paper's vision-based scheme, camera to
// commands on one machine): frames from a camera or a video file standing in for one, through
// vision::ObservationSource, turned into the same frames the datagrams give.
//
// HostCore is the loop's logic without sockets or clocks (deterministic: same datagrams and
// times in, same outputs); RunHost wraps it in sockets, the serial port and the clock.
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "soty/agent/agent.hpp"
#include "soty/core/options.hpp"
#include "soty/geometry/field.hpp"
#include "soty/io/gamelog.hpp"
#include "soty/link/command.hpp"
#include "soty/link/firmware.hpp"
#include "soty/net/firasim.hpp"
#include "soty/net/udp.hpp"
#include "soty/net/vssref.hpp"
#include "soty/nn/model.hpp"
#include "soty/rules/referee.hpp"
#include "soty/team/play_options.hpp"

namespace soty::host {

/// Everything `soty-play host` is told. Defaults are FIRASim's (docs/host.md).
struct HostOptions {
  net::Endpoint vision{"224.0.0.1", 10002};  ///< where Environment datagrams arrive
  /// A video file as a stand-in camera (frames paced at its frame rate), in place of the
  /// datagrams; "" = none.
  std::string video;
  int camera = -1;          ///< a camera's index (cv::VideoCapture) in place of the datagrams
  std::string calibration;  ///< CAL.yaml of `video` or `camera` (docs/vision.md)
  /// With video or camera: R is the robot with --team's patch colour and id `robot` in the
  /// calibration's robot list, O the other colour's robot `opponent`.
  bool UsesCamera() const { return !video.empty() || camera >= 0; }
  /// Where wheel-speed Commands and Replacements go; nullopt sends none (serial only).
  std::optional<net::Endpoint> commands = net::Endpoint{"127.0.0.1", 20011};
  bool yellow = false;         ///< R's team colour: false = blue, true = yellow
  Side defend = Side::kNegX;   ///< the goal R defends
  std::uint32_t robot = 0;     ///< R's robot id in its team (team_size 1)
  std::uint32_t opponent = 0;  ///< O's robot id in the other team (absent: solo play)
  /// Robots the host plays: 1 (R, id `robot`) or 3 (ids 0..2 of --team, one
  /// team::TeamController: the strategy's zone controller, or one ASM per robot without
  /// team_play.strategy; every robot of the other colour is an opponent).
  int team_size = 1;
  /// With team_size 3: the strategy, zone defense, set plays and files, as soty-play match's
  /// --strategy, --zone, --set-plays / --no-set-plays, --strategies (opponent_* unused).
  team::TeamPlayOptions team_play;
  /// Operator commands (`strategy 0-2-1`, `zone plain`: one a datagram) arrive here; nullopt:
  /// none (docs/host-team.md "The operator").
  std::optional<net::Endpoint> operator_port;
  /// Intervention model for R; nullopt (and no policy) = the ASM without intervention.
  std::optional<nn::Model> model;
  std::string model_path;            ///< for the log's notes
  agent::InterventionPolicy policy;  ///< a rule in place of a model (e.g. the teacher's)
  std::string policy_name;
  /// VSSReferee commands arrive here; nullopt: no league referee.
  std::optional<net::Endpoint> referee;
  /// Where placements answering the referee's fouls go (VSSReferee: 224.5.23.2:10004).
  net::Endpoint placement{"224.5.23.2", 10004};
  /// Apply soty's referee to live vision: goals, kick-offs, free balls, the clock; places
  /// ball and robots with Replacement packets. Excludes `referee`.
  bool self_referee = false;
  /// With self_referee: publish the referee's decisions as VSSRef_Command datagrams here, so
  /// the other team's host (run with --referee) knows the play state too.
  std::optional<net::Endpoint> referee_out;
  rules::RefereeDef referee_def;        ///< the self-referee's settings (duration = game length)
  std::string rf_device;                ///< serial device for 3-byte frames; "" = none
  int baud = 115200;                    ///< bits per second on rf_device
  std::optional<net::Endpoint> rf_udp;  ///< the same frames as UDP datagrams; nullopt = none
  std::string record_path;              ///< live game log (source "udp"); "" = none
  bool overwrite = false;               ///< replace an existing record_path or stats_json
  double duration = 0.0;                ///< seconds of wall time to run; 0 = until stopped
  double stale_ms = 100.0;              ///< ms without vision before stop commands go out
  double latency_ms = 0.0;              ///< ms to predict positions forward (loop + link delay)
  double late_ms = 1.0;                 ///< ms receive-to-send above which a frame counts as late
  std::string stats_json;               ///< write the run's statistics here; "" = none
  FieldGeometry field = FieldGeometry::Vss3v3();  ///< the field (FIRASim: 1.50 x 1.30 m)
  double max_speed = 0.6;                         ///< m/s, R's wheel speed at velocity level 7
  double wheel_radius = 0.02;  ///< metres: wheel speed rad/s = track speed m/s / this
  // The robots' and the ball's sizes and the drive: the field's league preset
  // (link::HardwareOf; UsePreset), vss3v3's by default.
  /// m/s^2, the firmware brakes in time for this (the preset robot's wheel deceleration)
  double max_acceleration = link::HardwareOf(FieldGeometry::Vss3v3()).max_wheel_deceleration;
  /// metres between the wheels (vss3v3, FIRASim's: 0.08)
  double wheel_track = link::HardwareOf(FieldGeometry::Vss3v3()).wheel_track;
  /// metres, side of every robot
  double robot_size = link::HardwareOf(FieldGeometry::Vss3v3()).robot_size;
  /// metres
  double ball_radius = link::HardwareOf(FieldGeometry::Vss3v3()).ball_radius;
  /// Sets `field` and the four values above from that field's preset.
  void UsePreset(const FieldGeometry& preset_field);
  link::FirmwareDef firmware;  ///< the host-side firmware for FIRASim's wheel commands
  /// false: record only (soty-record udp): no agent, nothing sent, actions logged as unknown.
  bool play = true;
  bool IsValid(std::string* why) const;
};

}  // namespace soty::host

namespace soty {

/// HostOptions' table: its ranges (IsValid checks them, soty-play host's flags show them);
/// the rules between fields stay by hand in HostOptions::IsValid. Not hashed (the live log's
/// header notes what the host played).
template <>
struct opt::Table<host::HostOptions> {
  using S = host::HostOptions;
  static constexpr std::array kEntries = {
      opt::Custom<S>("vision", "Where Environment datagrams arrive", nullptr),
      opt::Text(&S::video, "video", "A video file as a stand-in camera"),
      opt::Int(&S::camera, "camera", "", opt::Closed(-1, 255),
               "A camera's index in place of the datagrams (-1: none)"),
      opt::Text(&S::calibration, "calibration", "CAL.yaml of the video or camera"),
      opt::Custom<S>("commands", "Where wheel-speed Commands and Replacements go", nullptr),
      opt::Bool(&S::yellow, "yellow", "R's team colour: yellow (else blue)"),
      opt::Custom<S>("defend", "The goal R defends", nullptr),
      opt::Custom<S>("robot", "R's robot id in its team", nullptr),
      opt::Custom<S>("opponent", "O's robot id in the other team", nullptr),
      opt::Int(&S::team_size, "team_size", "", opt::Closed(1, 3), "Robots the host plays: 1 or 3")
          .Unchecked(),
      opt::Custom<S>("team_play", "With team_size 3: strategy, zone, set plays", nullptr),
      opt::Custom<S>("operator_port", "Where operator commands arrive", nullptr),
      opt::Custom<S>("model", "R's intervention model", nullptr),
      opt::Text(&S::model_path, "model_path", "The model's file, for the log's notes"),
      opt::Custom<S>("policy", "A rule in place of a model", nullptr),
      opt::Text(&S::policy_name, "policy_name", "Names the policy"),
      opt::Custom<S>("referee", "Where VSSReferee commands arrive", nullptr),
      opt::Custom<S>("placement", "Where placements answering the referee's fouls go", nullptr),
      opt::Bool(&S::self_referee, "self_referee", "Apply soty's referee to live vision"),
      opt::Custom<S>("referee_out", "Where the self-referee's decisions go", nullptr),
      opt::Custom<S>("referee_def", "The self-referee's settings", nullptr,
                     [](const S& s, std::string* why) {
                       std::string sub;
                       if (s.referee_def.IsValid(&sub)) return true;
                       if (why) *why = "referee: " + sub;
                       return false;
                     }),
      opt::Text(&S::rf_device, "rf_device", "Serial device for the 3-byte command frames"),
      opt::Int(&S::baud, "baud", "bit/s", opt::Closed(50, 4000000), "Serial speed (8N1)"),
      opt::Custom<S>("rf_udp", "The same frames as UDP datagrams", nullptr),
      opt::Text(&S::record_path, "record_path", "Live game log"),
      opt::Bool(&S::overwrite, "overwrite", "Replace an existing record_path or stats_json"),
      opt::Real(&S::duration, "duration", "s", opt::Closed(0, 86400),
                "Seconds of wall time to run (0: until SIGINT / SIGTERM, or the "
                "self-referee's game ends)"),
      opt::Real(&S::stale_ms, "stale_ms", "ms", opt::OpenLo(0, 10000),
                "Time without vision before R is stopped"),
      opt::Real(&S::latency_ms, "latency_ms", "ms", opt::Closed(0, 500),
                "Predict positions this far forward (loop and link delay)"),
      opt::Real(&S::late_ms, "late_ms", "ms", opt::OpenLo(0, 1000),
                "A frame slower than this receive-to-send is late"),
      opt::Text(&S::stats_json, "stats_json", "The run's statistics"),
      opt::Sub<&S::field>("field", "The field (FIRASim: 1.50 x 1.30 m)"),
      opt::Real(&S::max_speed, "max_speed", "m/s", opt::OpenLo(0, 5),
                "R's wheel speed at velocity level 7"),
      opt::Real(&S::wheel_radius, "wheel_radius", "m", opt::Open(0, 0.5),
                "Wheel rad/s = track m/s / this"),
      opt::Real(&S::max_acceleration, "max_acceleration", "m/s^2", opt::OpenLo(0, 100),
                "The firmware brakes in time for this"),
      opt::Real(&S::wheel_track, "wheel_track", "m", opt::Open(0, 1),
                "Between the wheels (default: the field preset's)"),
      opt::Real(&S::robot_size, "robot_size", "m", opt::Open(0, 0.5), "Side of every robot"),
      opt::Real(&S::ball_radius, "ball_radius", "m", opt::Open(0, 0.2), "The ball's radius"),
      opt::Sub<&S::firmware>("firmware", "The host-side firmware for FIRASim's wheel commands"),
      opt::Bool(&S::play, "play", "false: record only (no agent, nothing sent)"),
  };
};
static_assert(opt::Covers<host::HostOptions>());

}  // namespace soty

namespace soty::host {

/// What one vision datagram did.
enum class Verdict {
  kFrame,      ///< a frame: R's command decided
  kOversized,  ///< longer than net::kMaxDatagram: dropped
  kMalformed,  ///< did not decode (garbage, truncated, invalid values): dropped
  kOld,        ///< its step is not after the last frame's (a duplicate or reordered): dropped
  kNoRobot,    ///< R is not in the frame: stop
  kNoBall,     ///< the ball is not in the frame: stop
};

/// Counters of a run (all since the start).
struct HostCounters {
  long long datagrams = 0;  ///< vision datagrams (or camera frames) received
  long long frames = 0;     ///< frames decided (Verdict::kFrame)
  long long oversized = 0;
  long long malformed = 0;
  long long old = 0;
  long long no_robot = 0;
  long long no_ball = 0;
  long long held = 0;               ///< frames R was stopped by the referee (foul, placement)
  long long stops = 0;              ///< stop commands sent (stale vision, missing R/ball, exit)
  long long stale_periods = 0;      ///< times vision went stale
  long long referee_commands = 0;   ///< VSSRef_Command datagrams decoded
  long long referee_malformed = 0;  ///< referee datagrams that did not decode
  long long placements = 0;         ///< placements sent (VSSRef_Placement or Replacement)
  long long send_failures = 0;      ///< datagrams or serial frames the kernel refused
  long long operator_commands = 0;  ///< operator commands applied
  long long operator_refused = 0;   ///< operator commands refused (unknown, not applicable)
};

/// The outputs of one frame (or of a stop).
struct HostOutput {
  bool stop = false;           ///< R must stop (the command is a stop)
  link::RobotCommand command;  ///< the 3-byte command, decoded
  link::Packet packet{};       ///< the 3-byte command as sent
  net::WheelCommand wheels;    ///< FIRASim wheel speeds (rad/s) from the host-side firmware
  agent::Decision decision;    ///< the agent's (with kFrame)
  /// Replacement for the simulator (self-referee placements), or nullopt.
  std::optional<net::TeamPacket> replacement;
  /// A referee decision to publish (self-referee with referee_out), or nullopt.
  std::optional<net::RefereeCommand> referee_out;
  /// A placement answering a VSSReferee foul, or nullopt.
  std::optional<net::Placement> placement;
  /// With team_size 3: every robot's wheel speeds and 3-byte command, shape = [K] in id order
  /// (robot 0's are also `wheels` and `packet`); empty with one robot.
  std::vector<net::WheelCommand> team_wheels;
  std::vector<link::Packet> team_packets;
};

/// The output rule of every soty command (io::CheckOutputFile), before any socket opens:
/// --record and --stats-json must not be the --model file (by identity, links followed),
/// nor each other, nor an existing file without `overwrite`, nor a folder, and their folders
/// must exist and be writable. Throws UsageError naming the flag.
void CheckHostOutputs(const HostOptions& options);

/// The loop's logic, deterministic. Not thread-safe.
class HostCore {
 public:
  /// Throws UsageError for invalid options or outputs (CheckHostOutputs); opens
  /// options.record_path lazily (at the first frame with R and the ball; the header needs to
  /// know whether O is present).
  explicit HostCore(const HostOptions& options);
  ~HostCore();
  HostCore(const HostCore&) = delete;
  HostCore& operator=(const HostCore&) = delete;

  /// One vision datagram of wire_size bytes (bytes holds at most net::kMaxDatagram of them),
  /// received at `now` (seconds, any monotonic clock). Fills *out unless the datagram is
  /// dropped. With kNoRobot / kNoBall *out is a stop.
  Verdict OnVision(std::span<const std::uint8_t> bytes, std::size_t wire_size, double now,
                   HostOutput* out);
  /// One frame from a source that times its own frames (a camera: `time` in seconds, on its
  /// own clock), received at `now`: from here on the same as OnVision (frame.step is ignored).
  /// A frame whose time is not after the last one's is kOld.
  Verdict OnFrame(const net::Environment& frame, double time, double now, HostOutput* out);
  /// One referee datagram. Returns true when it decoded; *out may then hold a placement.
  bool OnReferee(std::span<const std::uint8_t> bytes, HostOutput* out);
  /// One operator command (docs/host-team.md "The operator"): `strategy NAME` (a strategy of the
  /// strategies file, through team::ZoneController::SetStrategy) or `zone plain|modified`,
  /// from the next frame on. Returns "" when applied, else why it was refused (counted in
  /// operator_commands / operator_refused).
  std::string OnOperator(std::string_view line);
  /// The current strategy's name ("" without a zone controller).
  std::string strategy_name() const;
  /// The stop command for R (for every robot with team_size 3; counted in counters().stops);
  /// resets the firmware.
  HostOutput Stop();
  /// Appends the last kFrame frame (and pending events) to the live log, if recording.
  /// Called after the command went out, so logging never delays it.
  void RecordFrame();
  /// Closes the live log (idempotent). Throws DataError if it cannot be written.
  void CloseLog();

  /// Seconds (on OnVision's clock) of the last accepted frame; nullopt before the first.
  std::optional<double> last_vision() const;
  /// True when the self-referee's game is over.
  bool finished() const;
  const HostCounters& counters() const;
  HostCounters& counters();
  std::array<int, 2> score() const;  ///< the self-referee's goals: R, O
  const HostOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Receive-to-send latency of the run's frames.
struct LatencyStats {
  long long frames = 0;
  double p50_us = 0, p99_us = 0, max_us = 0, mean_us = 0;  ///< microseconds
  long long late = 0;                                      ///< frames above HostOptions::late_ms
};
/// Statistics of samples (microseconds); late = samples above late_us.
LatencyStats ComputeLatency(std::vector<double> samples_us, double late_us);

struct HostResult {
  HostCounters counters;
  LatencyStats latency;
  std::array<int, 2> score{};  ///< self-referee goals: R, O
  double wall_seconds = 0;
  int team_size = 1;     ///< robots the host played
  std::string strategy;  ///< the team's strategy at the end ("" without one)
};

/// The statistics as one JSON object (docs/host.md lists the keys).
std::string HostStatsJson(const HostResult& result);

/// Runs the host until *stop becomes true (e.g. from a signal handler), options.duration
/// passes, the self-referee's game ends, or the video (options.video) ends. Sends stops before
/// returning and closes the log. Logs a summary through soty/core/log.hpp; writes
/// options.stats_json if set. Throws UsageError for bad options, Error for sockets that cannot
/// be opened, DataError for files (a video or camera that cannot be opened, a calibration
/// that cannot be read, is for another resolution or another field, or names a team colour
/// other than blue and yellow: the message names the file and the field).
HostResult RunHost(const HostOptions& options, const std::atomic<bool>* stop);

/// `soty-record udp`: records a vision feed without playing.
struct RecordUdpOptions {
  net::Endpoint vision{"224.0.0.1", 10002};
  std::string out;  ///< GAME.h5
  bool overwrite = false;
  double duration = 0.0;       ///< seconds of wall time; 0 = until stopped
  bool yellow = false;         ///< R's colour (team 0 of the log)
  Side defend = Side::kNegX;   ///< the goal R defends
  std::uint32_t robot = 0;     ///< R's id
  std::uint32_t opponent = 0;  ///< O's id in the other team
  FieldGeometry field = FieldGeometry::Vss3v3();
  bool IsValid(std::string* why) const;
};
struct RecordUdpResult {
  long long datagrams = 0, frames = 0, dropped = 0;  ///< received, logged, not loggable
};
RecordUdpResult RecordUdp(const RecordUdpOptions& options, const std::atomic<bool>* stop);

}  // namespace soty::host
