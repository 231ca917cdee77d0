#pragma once
// The game runner: one simulated one-on-one (or solo) MiroSot game. Each frame it lets the
// referee act, shows both ASM agents what the camera sees, sends their 3-byte commands over
// the link to the robots' firmware, steps the physics, and logs the frame (time, ball, poses,
// each robot's selected action) and the referee's events. See docs/simulator.md.
//
// Team 0 is R (home), team 1 is O. Sides stay fixed for the whole game: team 0 defends -x,
// team 1 defends +x (no half time). Thread-safe: games share no state, so a caller may run
// several RunGame calls on different threads at once.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "soty/agent/action.hpp"
#include "soty/agent/agent.hpp"
#include "soty/core/hash.hpp"
#include "soty/core/options.hpp"
#include "soty/geometry/field.hpp"
#include "soty/io/gamelog.hpp"
#include "soty/nn/model.hpp"
#include "soty/pipeline/frame_loop.hpp"
#include "soty/rules/referee.hpp"
#include "soty/sim/world.hpp"
#include "soty/team/controller.hpp"

namespace soty::game {

struct GameConfig;
/// Makes team `team`'s controller (K = config.team_size robots) for a game of `config`.
using TeamControllerFactory =
    std::function<std::unique_ptr<team::TeamController>(int team, const GameConfig& config)>;

struct TeamConfig {
  std::string name;  ///< team name in the log header
  /// The team's robot: top wheel speed (fast ~0.8 m/s, slow ~0.4), acceleration, mass.
  sim::RobotDef robot;
  /// The team's ASM: its style (aggression in [0, 1]), actions, supervisor, intervention.
  /// The world it plays in is not set here: RunGame gives the agent the game's field, the
  /// team's side, the robot's top speed (robot.max_wheel_speed) and the world's robot size and
  /// ball radius (GameConfig::IsValid refuses a team whose agent says otherwise).
  agent::AgentConfig agent;
  /// Sets the robot's top wheel speed and the agent's knowledge of it (m/s).
  void SetTopSpeed(double metres_per_second);
  /// Feeds every field into `h` (as its table says: a field missing from the table fails to compile).
  void Hash(Hasher& h) const;
};

/// R and O with the default speed and style.
/// R defends -x and O +x (their agents' sides).
inline std::array<TeamConfig, 2> DefaultTeams() {
  std::array<TeamConfig, 2> t;
  t[0].name = "R";
  t[1].name = "O";
  t[0].agent.side = Side::kNegX;
  t[1].agent.side = Side::kPosX;
  return t;
}

struct GameConfig {
  /// Seeds the referee's placement jitter and the observation noise (two streams derived
  /// from it: world.seed and referee.seed stay 0); names the log. Different seeds give
  /// different games.
  std::uint64_t seed = 1;
  bool solo = false;              ///< true: team 0 plays alone (no robot for team 1)
  /// The team whose robot's physics body is created first (0 or 1); tournaments alternate it
  /// (TournamentGame; why: research/README.md "From the headers"). Hashed only when 1, so
  /// games with the default keep their UUIDs.
  int first_body_team = 0;
  /// [0] = R, [1] = O. The goal each defends is its agent's side (R -x, O +x by default;
  /// SwapSides() exchanges them).
  std::array<TeamConfig, 2> teams = DefaultTeams();
  /// Intervention module for team 0 (R); nullopt: the ASM without intervention.
  std::optional<nn::Model> model;
  /// A rule in place of the model for team 0 (e.g. the teacher's, played live); used only when
  /// `model` is nullopt. `policy_name` names it in the log header and UUID.
  agent::InterventionPolicy policy;
  std::string policy_name;
  /// Physics, firmware and the camera: the field preset (world.field: mirosot96 by default, or
  /// vss3v3), frame period, ball, robot size, observation noise (world.position_noise in
  /// metres, world.heading_noise in radians).
  sim::WorldDef world;
  /// Referee settings: the game's length (referee.duration, seconds; the paper's 5-minute
  /// game by default), restarts, free balls.
  rules::RefereeDef referee;
  std::string record_path;        ///< game log to write; "" writes none
  bool overwrite = false;         ///< allow replacing an existing record_path
  /// Alternative to record_path: frames and events are appended to this writer (not owned,
  /// must outlive the call; open it with MakeLogHeader(config)). RunGame does not close it.
  io::GameLogWriter* writer = nullptr;
  bool keep_log = false;          ///< true: GameResult::log holds the whole log in memory
  /// Called after every frame RunGame steps (one on one), with the world: for diagnostics
  /// and tests that look at what the log does not hold (e.g. sim::World::odometry). Not
  /// hashed: it watches the game, it does not change it.
  std::function<void(const sim::World&)> on_frame;
  std::string notes;              ///< appended to the log header's notes
  /// Robots a team, K: 1 (one on one, the default: exactly the original game, its agents
  /// and hashes) or 2-3 (three a side: each team plays a team::TeamController, the referee
  /// calls the goal-area fouls; set it with SetTeamSize). Robot k of team t is the world's
  /// robot t * K + k, id k within its team.
  int team_size = 1;
  /// Makes each team's controller (one on one too: a team of one, e.g. game::Branch's);
  /// empty = the baseline team::IndependentController (one ASM per robot from the team's
  /// agent config; team 0's robots each with `model` or `policy`). `controller_name` names it
  /// in the header and UUID.
  TeamControllerFactory controllers;
  std::string controller_name;
  /// team_size = k, and the referee's goal-area fouls on for k > 1 (off for k = 1).
  void SetTeamSize(int k);
  /// The field preset for the world and both agents, with its league's physics
  /// (sim::WorldDef::ApplyPreset, sim::RobotDef::ApplyPreset: each team keeps its top speed;
  /// the robots' acceleration and the ball, walls and link are the preset's).
  void SetField(const FieldGeometry& field);
  /// Both agents predict forward (AgentConfig::predict) over the frame's age and the world's
  /// link delay (call after the world's sensing and link are set), or stop predicting.
  void SetPrediction(bool on);
  /// Team 0 defends the goal team 1 defended and the other way round.
  void SwapSides();
  /// Everything valid, the two teams defending different goals, and each team's agent
  /// agreeing with the world it plays in: agent.field == world.field, agent.max_speed ==
  /// robot.max_wheel_speed, agent.robot_size == world.robot_size, agent.ball_radius ==
  /// world.ball_radius; world.seed and referee.seed 0 (they derive from `seed`).
  bool IsValid(std::string* why) const;
  /// Feeds every setting that changes the game into `h`: the seed, solo, sides, both teams,
  /// the model's UUID or the policy's name, the world, the referee and the notes (not where
  /// the log goes). A field missing from its table fails to compile.
  void Hash(Hasher& h) const;
};

}  // namespace soty::game

namespace soty {

template <>
struct opt::Table<game::TeamConfig> {
  using S = game::TeamConfig;
  static constexpr std::array kEntries = {
      opt::Text(&S::name, "name", "Team name in the log header"),
      opt::Sub<&S::robot>("robot", "The team's robot"),
      opt::Sub<&S::agent>("agent", "The team's ASM"),
  };
};
static_assert(opt::Covers<game::TeamConfig>());

/// GameConfig's hash: the version tag, then its fields in this order (IsValid stays by hand:
/// its rules relate the teams, the world and the referee).
template <>
struct opt::Table<game::GameConfig> {
  using S = game::GameConfig;
  static constexpr bool Always(const S&) { return true; }
  // Since the hold of the final selection follows the host's loop rate (RunGame,
  // rules::DecisionsFor), a host deciding per camera frame plays other games than before.
  static constexpr bool HoldInSeconds(const S& c) { return c.world.sensing.control_on_frames; }
  static constexpr std::array kEntries = {
      opt::Group<S>("soty-sim/2", &Always, 0),
      opt::Seed(&S::seed, "seed", "Seeds the referee's jitter and the observation noise"),
      opt::Bool(&S::solo, "solo", "Team 0 plays alone"),
      opt::Int(&S::first_body_team, "first_body_team", "", opt::Closed(0, 1),
               "The team whose robot's body is created first")
          .WhenSet("first_body_team"),
      // Three a side only: a one-on-one configuration keeps the UUID it had before teams.
      opt::Custom<S>("team_size", "Robots a team (1 to 3)",
                     [](const S& c, Hasher& h) {
                       if (c.team_size != 1)
                         h.Str("team_size").I64(c.team_size).Str(c.controllers ? c.controller_name
                                                                               : "");
                       else if (c.controllers)  // one on one with a factory (game::Branch's)
                         h.Str("controllers").Str(c.controller_name);
                     }),
      opt::Custom<S>("controllers", "Makes each team's controller (hashed with team_size)",
                     nullptr),
      opt::Text(&S::controller_name, "controller_name", "Names the controllers").NoHash(),
      opt::Custom<S>("teams", "R and O",
                     [](const S& c, Hasher& h) {
                       for (std::size_t t = 0; t < (c.solo ? 1u : 2u); ++t) c.teams[t].Hash(h);
                     }),
      opt::Custom<S>("model", "Intervention module for team 0 (its UUID is hashed)",
                     [](const S& c, Hasher& h) {
                       h.Str(c.model ? c.model->uuid : std::string("none"));
                     }),
      opt::Custom<S>("policy", "A rule in place of the model (named by policy_name)", nullptr),
      opt::Custom<S>("policy_name", "Names the policy",
                     [](const S& c, Hasher& h) {
                       h.Str(!c.model && c.policy ? c.policy_name : std::string());
                     }),
      opt::Sub<&S::world>("world", "Physics, firmware and the camera"),
      opt::Group<S>("hold-in-seconds", &HoldInSeconds, 0),
      opt::Sub<&S::referee>("referee", "Referee settings"),
      opt::Text(&S::notes, "notes", "Appended to the log header's notes"),
      opt::Text(&S::record_path, "record_path", "Game log to write").NoHash(),
      opt::Bool(&S::overwrite, "overwrite", "Allow replacing record_path").NoHash(),
      opt::Custom<S>("writer", "Appends frames and events to this writer", nullptr),
      opt::Bool(&S::keep_log, "keep_log", "Keep the whole log in memory").NoHash(),
      opt::Custom<S>("on_frame", "Called after every frame (watches, does not change)", nullptr),
  };
};
static_assert(opt::Covers<game::GameConfig>());

}  // namespace soty

namespace soty::game {

/// The conditions a game is played in beyond its field (docs/simulator.md, "Sensing" and "The
/// paper preset"), as `soty-record sim` and `soty-play match` take them.
struct Conditions {
  /// "" (none) or "paper1997": the paper's field, vision and gearing (ApplyPaperPreset);
  /// it sets the sensing, so `sensing` and `rf_latency` must then stay unset.
  std::string preset;
  sim::SensingDef sensing;  ///< camera period, vision latency, dropped frames
  /// Seconds the radio link takes (sim::WorldDef::command_delay, whole frames); nullopt =
  /// the field preset's (mirosot96 0, vss3v3 about 34 ms).
  std::optional<double> rf_latency;
  bool predict = false;     ///< both agents predict forward (GameConfig::SetPrediction)
  /// Ranges, each message naming its flag (--preset, --camera-period, --vision-latency,
  /// --frame-drop, --rf-latency).
  bool IsValid(std::string* why) const;
  /// Applies them to `c` after its field and teams are set (the paper preset gears each
  /// team's robot for the top speed it has).
  void Apply(GameConfig* c) const;
};

/// The robot of the paper's teams (section 6.1: equal hardware, different gear ratios) geared
/// for `top_speed` m/s: the wheels' acceleration is kPaperWheelPower / top_speed (a gear that
/// doubles the top speed halves the force at the wheel). Everything else is mirosot96's.
inline constexpr double kPaperWheelPower = 0.9;  ///< m^2/s^3: top speed times acceleration
sim::RobotDef PaperRobot(double top_speed);
/// The paper preset's wheel slip (sim::WorldDef::turn_efficiency): its robots steer by their
/// encoders (sim::WorldDef::encoder_pose), so the slip is what makes them drift.
inline constexpr double kPaperTurnEfficiency = 0.94;
/// The paper preset's encoder error (sim::WorldDef::encoder_mismatch): wheels 1% apart.
inline constexpr double kPaperEncoderMismatch = 0.01;
/// The paper preset's restarts (rules::RefereeDef::restart_pause, seconds): placed by hand with
/// the clock running, every kick-off and free ball holds play this long; the preset's one
/// fitted value (how it was fitted: research/README.md "From the headers").
inline constexpr double kPaperHandRestart = 35.0;
/// The paper preset's Box2D solver iterations per step (sim::WorldDef): with the default 6
/// and 2 the order in which the bodies were created decided about 1.3 goals a game between
/// the two halves of a tournament (docs/paper-preset.md, "The paper preset").
inline constexpr int kPaperVelocityIterations = 24;
inline constexpr int kPaperPositionIterations = 8;
/// `--preset paper1997`: the field mirosot96, the paper's vision (a camera frame every
/// 150 ms, each 150 ms old when the host has it) with the host deciding only when a frame
/// arrives (sim::SensingDef::control_on_frames), each team's robot PaperRobot(its top speed),
/// the robots steering by their encoders (kPaperTurnEfficiency, kPaperEncoderMismatch) with
/// hosts that keep their dead reckoning (sim::SensingDef::track_odometry) and
/// running each move to its end unless told to exit (link::FirmwareDef::finish_moves),
/// restarts by hand (kPaperHandRestart). docs/paper-preset.md, "The paper preset", says why
/// each value and what each does to the goal rates.
void ApplyPaperPreset(GameConfig* c);

/// The log header RunGame writes for `config`: UUID from GameConfig::Hash (same config, same
/// UUID; any setting changed, another UUID), created_at empty, source "sim", seed, team names
/// and sides.
io::GameLogHeader MakeLogHeader(const GameConfig& config);

// A game's statistics: the frame pipeline's (pipeline/frame_loop.hpp), which every runner fills.
using TeamStats = pipeline::TeamStats;
using RobotStats = pipeline::RobotStats;
using GameResult = pipeline::GameResult;

/// Plays one game. Throws UsageError for an invalid config, DataError if the log cannot be
/// written (e.g. record_path exists and overwrite is false).
GameResult RunGame(const GameConfig& config);

/// 64-bit FNV-1a over a log's content (frames: time, ball, poses; actions; events; not the
/// header), each double hashed through its IEEE-754 bits. Same seed and config, same hash.
std::uint64_t ContentHash(const io::GameLog& log);

/// The paper's training-data games (soty-record sim): both teams play the ASM without
/// intervention; R keeps the default speed and style while O's vary from game to game,
/// alternating a fast and a slow team with a seeded aggression. Game `index`'s seed is
/// derived from `seed` and `index`. docs/simulator.md lists the ranges.
GameConfig TrainingGame(const FieldGeometry& field, std::uint64_t seed, int index,
                        double duration);
/// The seed of training game `index` of a run with base seed `seed`.
std::uint64_t TrainingGameSeed(std::uint64_t seed, int index);

/// `soty-record sim`: the paper's training-data games, one log per game.
struct RecordOptions {
  int games = 10;           ///< number of games, >= 1
  double minutes = 5.0;     ///< minutes of game time per game (the paper: 5)
  std::uint64_t seed = 1;   ///< base seed; game i plays TrainingGame(field, seed, i, ...)
  std::string out_dir;      ///< folder for game-000.h5, game-001.h5, ... (created if missing)
  FieldGeometry field;      ///< mirosot96 (default) or vss3v3
  bool overwrite = false;   ///< replace existing logs; without it, any existing log refuses
                            ///< the whole run before a single game is played
  /// The camera's noise in the recorded games (what the log holds is what the camera saw, as
  /// with a real camera): metres and radians, std dev; 0 = the exact poses (the default, as
  /// the shipped datasets were made). sim::CameraNoiseProblem gives the ranges.
  double position_noise = 0.0;
  double heading_noise = 0.0;
  Conditions conditions;    ///< sensing, link latency, prediction, the paper preset
  /// Robots a team (GameConfig::SetTeamSize): 1 (the paper's one-on-one games) or 3.
  int team_size = 1;
  bool IsValid(std::string* why) const;
};

/// What one recorded game gave.
struct RecordedGame {
  std::string path;
  std::uint64_t seed = 0;
  std::array<int, 2> goals{};  ///< R, O
  double opponent_speed = 0;   ///< m/s
  double opponent_aggression = 0;
};

struct RecordSummary {
  std::vector<RecordedGame> games;
  std::array<int, 2> goals{};  ///< totals, R and O
  double wall_seconds = 0;     ///< seconds of wall time for the whole run
};

/// The log path of game `index` of `games` in `out_dir`: game-000.h5 ... (at least three
/// digits, more when there are over 1000 games).
std::string RecordPath(const std::string& out_dir, int index, int games);

/// Plays and records the games, a progress report and an info line per game. Throws
/// UsageError for bad options or when a log exists without overwrite (naming it), DataError
/// when a file cannot be written.
RecordSummary RecordTrainingGames(const RecordOptions& options);

}  // namespace soty::game
