#pragma once
// The league's referee built into `soty-play serve` (docs/serve.md): soty's own rules
// (rules::Referee: kick-offs, goals, the stuck ball's free ball, the clock; one rule, one place)
// run on serve's world, and their decisions go out as VSSReferee does it: a VSSRef_Command
// for the foul (KICKOFF with the kicker's colour, FREE_BALL with the quadrant), the teams'
// VSSRef_Placement replies taken for `placement_time` (twice that after a goal), the robots
// placed where the teams asked, STOP, `stop_time` later GAME_ON (repeated each second of play,
// for a client that missed it); HALT at the end of the game.
// Every robot is held still from the foul to GAME_ON. A series of games (--games N) runs one
// after the other on the same world, each with its own seed; ServeRecorder writes each game
// as a game log.
//
// No sockets here: RunServe feeds placement datagrams in and sends the commands out.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "soty/geometry/field.hpp"
#include "soty/io/gamelog.hpp"
#include "soty/net/udp.hpp"
#include "soty/net/vssref.hpp"
#include "soty/rules/referee.hpp"
#include "soty/sim/world.hpp"

namespace soty::serve {

struct ServeRefereeOptions {
  bool enabled = false;  ///< run the built-in referee (--referee); a series needs it
  /// VSSRef_Command datagrams go to each of these (VSSReferee: multicast 224.5.23.2:10003).
  std::vector<net::Endpoint> commands_to{net::Endpoint{"224.5.23.2", 10003}};
  /// VSSRef_Placement replies arrive here (VSSReferee: 224.5.23.2:10004).
  net::Endpoint placement{"224.5.23.2", 10004};
  /// soty's rules: duration (seconds of game time per game), stuck ball, placement spots.
  /// Its seed is ignored: game g (0-based) plays with seed + g.
  rules::RefereeDef rules;
  Side blue_defends = Side::kNegX;  ///< blue (team 0) defends this goal, yellow the other
  double placement_time = 4.0;  ///< seconds of game time the teams have to answer a foul
  double goal_placement_time = 8.0;  ///< seconds of game time after a goal (VSSReferee: 8)
  double stop_time = 4.0;  ///< seconds of game time from STOP to GAME_ON (VSSReferee: 4)
  int games = 1;           ///< games in the series, one after the other
  std::uint64_t seed = 1;  ///< game g: rules seed and first kick-off from seed + g
  std::string record_dir;  ///< write game g as game::RecordPath(DIR, g, games); "" = none
  bool overwrite = false;  ///< replace logs already in record_dir
  bool IsValid(std::string* why) const;
};

/// Counters of the built-in referee over the whole series.
struct ServeRefereeCounters {
  long long commands = 0;            ///< VSSRef_Command decisions made (each sent once)
  long long placements = 0;          ///< VSSRef_Placement datagrams taken in a window
  long long placements_late = 0;     ///< placements outside a window (ignored)
  long long placements_malformed = 0;  ///< placement datagrams that did not decode
  long long robots_placed = 0;       ///< robots moved where a team's placement asked
  long long robots_refused = 0;      ///< placed robots unknown or outside the field (ignored)
};

/// The built-in referee over one world. Team 0 is blue, team 1 yellow (the world's
/// RobotSpec::team). Deterministic: the same frames and placements give the same commands.
class ServeReferee {
 public:
  /// Throws UsageError for invalid options. Starts game 0.
  ServeReferee(const ServeRefereeOptions& options, const sim::WorldDef& world_def);
  ~ServeReferee();
  ServeReferee(const ServeReferee&) = delete;
  ServeReferee& operator=(const ServeReferee&) = delete;

  /// Once per frame, after the world stepped and before it is observed: the rules, the
  /// placement window, STOP and GAME_ON. Appends the commands to send now to *out.
  void Update(sim::World& world, std::vector<net::RefereeCommand>* out);
  /// One datagram from the placement port (decoded here; kept when a window is open).
  void OnPlacement(std::span<const std::uint8_t> bytes);
  /// Starts the next game of the series (after game_over()): a fresh rules::Referee seeded
  /// seed + game, its first kick-off by a team drawn from that seed.
  void NextGame();

  int game() const { return game_; }                   ///< 0-based index of the game
  std::uint64_t game_seed() const;                     ///< seed + game
  bool game_over() const;                              ///< the game's HALT is out
  std::int64_t game_frame() const { return frames_; }  ///< frames of this game so far
  std::array<int, 2> score() const;                    ///< this game's goals: blue, yellow
  /// This game's events (frames of the game, from 0; team 0 blue, 1 yellow).
  const std::vector<Event>& events() const;
  const ServeRefereeCounters& counters() const { return counters_; }
  std::array<Side, 2> sides() const;  ///< the goal each team defends

 private:
  enum class Phase { kRules, kPlacement, kStop };
  void Apply(sim::World& world);
  net::RefereeCommand Command(net::Foul foul, net::TeamColor team, int quadrant) const;

  ServeRefereeOptions o_;
  sim::WorldDef world_def_;
  std::unique_ptr<rules::Referee> rules_;
  rules::PitchState pitch_;  // the world as the referee reads it each frame
  int game_ = 0;
  std::int64_t frames_ = 0;      // frames of this game
  std::size_t events_seen_ = 0;  // of rules_->events()
  Phase phase_ = Phase::kRules;
  std::int64_t phase_end_ = 0;  // game frame the placement window or the stop ends at
  bool after_goal_ = false;
  std::int64_t last_sent_ = 0;  // game frame of the last command sent
  std::array<std::optional<net::Placement>, 2> asked_;  // this window's last placement per team
  ServeRefereeCounters counters_;
};

/// Writes the games of a series as standard game logs (source "sim": soty's simulator; the
/// clients' actions are unknown, -1) with /wheels: the wheel speeds each robot's team last
/// sent. K = every robot of serve's world.
class ServeRecorder {
 public:
  /// Nothing is written when options.record_dir is empty.
  ServeRecorder(const ServeRefereeOptions& options, const FieldGeometry& field,
                double frame_period, const std::vector<sim::RobotSpec>& robots);
  ~ServeRecorder();
  /// Before the series: UsageError naming the first log that exists (without overwrite).
  void CheckPaths() const;
  /// Opens game g's log.
  void Open(int game, std::uint64_t seed, const std::string& notes);
  /// One frame of the open game: time in seconds of the game, the snapshot's ball and poses,
  /// each robot's commanded wheel speeds (shape = [K], (left, right) rad/s).
  void Append(double time, const sim::Snapshot& snapshot,
              const std::vector<std::array<double, 2>>& wheels);
  /// Closes the open game's log with its events. Returns its path ("" if not recording).
  std::string Close(const std::vector<Event>& events);

 private:
  ServeRefereeOptions o_;
  io::GameLogHeader header_;
  std::unique_ptr<io::GameLogWriter> writer_;
  std::string path_;
};

}  // namespace soty::serve
