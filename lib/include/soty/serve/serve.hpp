#pragma once
// `soty-play serve`: soty's simulator (sim::World, Box2D) behind FIRASim's protocol in real
// time, the match host's test peer: Environment datagrams out at 60 Hz, wheel-speed Commands
// and Replacements in. On vss3v3 its physics is the preset calibrated to FIRASim's
// (sim::WorldDef::Preset; docs/simulator.md, "Presets"); mirosot96 keeps the paper's.
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "soty/core/options.hpp"
#include "soty/geometry/field.hpp"
#include "soty/net/udp.hpp"
#include "soty/serve/clock.hpp"
#include "soty/serve/referee.hpp"

namespace soty::serve {

struct ServeOptions {
  /// Vision goes to each of these (multicast or unicast; tests use 127.0.0.1 ports).
  std::vector<net::Endpoint> vision{net::Endpoint{"224.0.0.1", 10002}};
  net::Endpoint commands{"127.0.0.1", 20011};  ///< where Commands / Replacements arrive
  FieldGeometry field = FieldGeometry::Vss3v3();
  int blue_robots = 1;           ///< robots of the blue team (ids 0..n-1), 0..3
  int yellow_robots = 1;         ///< robots of the yellow team, 0..3
  double frame_rate = 60.0;      ///< frames per second of game time (of wall time at speed 1)
  double duration = 0.0;         ///< seconds of wall time; 0 = until stopped
  double max_wheel_speed = 0.0;  ///< m/s, each wheel's command limit; 0 = the field preset's
                                 ///< robot (sim::RobotDef::Preset; vss3v3: FIRASim's, 1.2)
  double wheel_radius = 0.02;    ///< metres: wheel rad/s * this = track m/s
  double position_noise = 0.0;   ///< metres, std dev of reported positions
  std::uint64_t seed = 1;        ///< seeds the noise
  /// How fast frames advance against the wall clock (--speed), lockstep (serve_clock.hpp).
  PaceOptions pace;
  /// The built-in referee and the series of games (serve_referee.hpp).
  ServeRefereeOptions referee;
  bool IsValid(std::string* why) const;
};

/// One game of a series served with the built-in referee.
struct ServedGame {
  int blue = 0, yellow = 0;  ///< goals, count
  std::uint64_t seed = 0;    ///< the game's seed (ServeRefereeOptions::seed + index)
  long long frames = 0;      ///< frames of the game
  std::string log;           ///< its game log, "" when not recorded
};

struct ServeResult {
  long long frames = 0;             ///< Environment datagrams sent (per destination)
  long long packets = 0;            ///< team packets received
  long long malformed = 0;          ///< team packets that did not decode
  long long unknown_robot = 0;      ///< commands for a robot that is not in the simulation
  long long replacements = 0;       ///< replacement messages applied
  long long lockstep_timeouts = 0;  ///< frames advanced without every expected client
  long long repeats = 0;            ///< copies of the first frame sent while lockstep waited
  std::vector<ServedGame> games;    ///< games finished by the built-in referee, in order
  ServeRefereeCounters referee;     ///< the built-in referee's counters
  double game_seconds = 0;          ///< simulated seconds served (frames * frame period)
  /// Wall seconds lockstep waited for its clients at the start: from the first frame to the
  /// end of the start's settling (LockstepGate); 0 without lockstep.
  double startup_seconds = 0;
  double wall_seconds =
      0;  ///< wall seconds of play: from the first frame to the end, less startup_seconds
};

/// Runs until *stop, options.duration, or the end of the series (with the built-in referee:
/// options.referee.games games). Throws UsageError / Error as RunHost does.
ServeResult RunServe(const ServeOptions& options, const std::atomic<bool>* stop);

}  // namespace soty::serve

namespace soty {

/// ServeOptions' table: its ranges (IsValid checks them, soty-play serve's flags show them);
/// the rules between fields stay by hand in ServeOptions::IsValid. Not hashed.
template <>
struct opt::Table<serve::ServeOptions> {
  using S = serve::ServeOptions;
  static constexpr std::array kEntries = {
      opt::Custom<S>("vision", "Environment datagrams go to each of these", nullptr,
                     [](const S& s, std::string* why) {
                       if (!s.vision.empty()) return true;
                       if (why) *why = "`vision`: at least one destination";
                       return false;
                     }),
      opt::Custom<S>("commands", "Where Commands and Replacements arrive", nullptr),
      opt::Sub<&S::field>("field", "The field and its league's physics"),
      opt::Int(&S::blue_robots, "blue_robots", "", opt::Closed(0, 3),
               "Robots of the blue team (ids 0..N-1)"),
      opt::Int(&S::yellow_robots, "yellow_robots", "", opt::Closed(0, 3),
               "Robots of the yellow team"),
      opt::Real(&S::frame_rate, "frame_rate", "Hz", opt::Closed(1, 1000),
                "Environment datagrams per second"),
      opt::Real(&S::duration, "duration", "s", opt::Closed(0, 86400),
                "Seconds of wall time (0: until SIGINT / SIGTERM)"),
      opt::Real(&S::max_wheel_speed, "max_wheel_speed", "m/s", opt::Closed(0, 5),
                "Each wheel's command limit (0: the field preset's robot)"),
      opt::Real(&S::wheel_radius, "wheel_radius", "m", opt::Open(0, 0.5),
                "Wheel rad/s = track m/s / this"),
      opt::Real(&S::position_noise, "position_noise", "m", opt::Closed(0, 0.05),
                "Std dev of reported positions"),
      opt::Seed(&S::seed, "seed",
                "Seeds the noise and the games of the built-in referee (game i: seed + i)"),
      opt::Custom<S>("pace", "How fast frames advance, lockstep", nullptr,
                     [](const S& s, std::string* why) { return s.pace.IsValid(why); }),
      opt::Custom<S>("referee", "The built-in referee and the series of games", nullptr,
                     [](const S& s, std::string* why) { return s.referee.IsValid(why); }),
  };
};
static_assert(opt::Covers<serve::ServeOptions>());

}  // namespace soty
