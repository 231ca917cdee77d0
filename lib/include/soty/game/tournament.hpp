#pragma once
// Tournaments of one-on-one games (the paper's Table 1): run N seeded games on T threads
// (soty::ParallelFor), then the statistics over them (soty/stats/scores.hpp: wins, draws,
// losses, goals, mean goal difference with a Student-t 95% confidence interval), the score
// table and a JSON summary. See docs/play.md.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "soty/game/match.hpp"
#include "soty/nn/model.hpp"
#include "soty/stats/scores.hpp"
#include "soty/team/controller.hpp"
#include "soty/team/play_options.hpp"
#include "soty/team/roles.hpp"
#include "soty/team/set_plays.hpp"
#include "soty/team/zone.hpp"

namespace soty::game {

/// Restarts by kind, summed over games.
struct RestartCounts {
  long long kickoffs = 0;
  long long free_balls = 0;
  long long penalty_kicks = 0;
  long long free_kicks = 0;
  long long goal_kicks = 0;
  void Add(const GameResult& r);
};

// The score types are the stats module's; named here too for the game API's users.
using stats::GameScore;
using stats::TournamentStats;

/// What three-a-side games count besides the score (per game, R = team 0, O = team 1).
struct TeamGameStats {
  std::array<int, 2> stalls{};               ///< count (game::TeamStats::stalls)
  std::array<double, 2> stalled_seconds{};   ///< seconds
  std::array<int, 2> teammate_collisions{};  ///< count
  std::array<int, 2> fouls_for{};            ///< penalty, free and goal kicks awarded, count
  int free_balls = 0;                        ///< count
  /// Goals each team conceded within `kConcededWindow` seconds after a foul's restart
  /// (penalty kick, free kick, goal kick or free ball, whoever took it), count.
  std::array<int, 2> conceded_after_foul{};
};
inline constexpr double kConcededWindow = 5.0;  ///< seconds
/// The statistics of one game's result (events and team stats; frame_period in seconds).
TeamGameStats ComputeTeamGameStats(const GameResult& result, double frame_period);

/// Means over the games with Student-t 95% CIs (stats::EstimateMean), [0] = R, [1] = O.
struct TeamSummary {
  std::array<stats::MeanEstimate, 2> stalls;               ///< per game, count
  std::array<stats::MeanEstimate, 2> teammate_collisions;  ///< per game, count
  std::array<stats::MeanEstimate, 2> conceded_after_foul;  ///< per game, count
  std::array<stats::MeanEstimate, 2> fouls_for;            ///< per game, count
};
/// shape of `games` = [n >= 1].
TeamSummary SummariseTeamGames(std::span<const TeamGameStats> games);
/// Text lines for soty-play match: each statistic's mean and 95% CI for R and O.
std::string FormatTeamSummary(const TeamSummary& summary);

/// What the JSON summary states besides the games themselves.
struct TournamentInfo {
  std::string model_path;        ///< "" when R plays without intervention (JSON null)
  std::string policy_name;       ///< R's rule in place of a model; "" for none (JSON null)
  std::uint64_t seed = 0;        ///< the tournament seed (--seed)
  double minutes = 5.0;          ///< minutes, length of each game
  bool solo = false;             ///< R played alone
  std::string field = "mirosot96";  ///< field preset name
  std::vector<std::string> logs;    ///< shape = [n] or empty: log path of each game
  int team_size = 1;                ///< robots a team
  /// With team_size != 1: the restarts over all games, by kind (kick-offs, free balls,
  /// penalty kicks, free kicks, goal kicks); JSON "restarts".
  RestartCounts restarts;
};

/// One JSON object: "games": [{"home":..,"away":..}, ...], "wins", "draws", "losses",
/// "goals_for", "goals_against", "mean_goal_difference", "sd_goal_difference",
/// "ci95": [low, high] (null when undefined), "ci95_defined", "model" (null without one),
/// "policy" (R's rule in place of a model, null without one),
/// "seed", "minutes", "solo", "field", "logs" (when recorded). No trailing newline.
/// With `team_games` (three a side) also "team": {"stalls": {"R": {"mean", "ci95"}, "O": ...},
/// "teammate_collisions", "conceded_after_foul", "fouls_for"} and per game "team_games".
std::string TournamentJson(std::span<const GameScore> games, const TournamentStats& stats,
                           const TournamentInfo& info,
                           std::span<const TeamGameStats> team_games = {});

// ---------------------------------------------------------------------------------------------
// Running games

/// Seed of game `index` (0-based) of a tournament with seed `seed`: a splitmix64 mix of both,
/// so game i is the same game whatever the number of threads or games.
std::uint64_t GameSeed(std::uint64_t tournament_seed, int index);

/// Plays game `index` with seed `seed`; must be safe to call from several threads at once for
/// different indices.
using GameFunction = std::function<GameScore(int index, std::uint64_t seed)>;

struct RunGamesOptions {
  int num_games = 1;          ///< count, >= 1
  int threads = 1;            ///< worker threads, >= 1 (capped at num_games)
  std::uint64_t seed = 1;     ///< tournament seed; game i gets GameSeed(seed, i)
  std::string task = "games";  ///< progress task name
  bool IsValid(std::string* why) const;
};

/// Runs games 0..num_games-1 on `threads` threads (ParallelFor: each game independent, taken
/// from a shared counter), reporting progress after each game. Results are in game order. If any game
/// throws, the exception of the lowest failing index is rethrown after all threads stop.
/// Throws UsageError on invalid options.
std::vector<GameScore> RunGames(const RunGamesOptions& options, const GameFunction& play);

// ---------------------------------------------------------------------------------------------
// soty-play match: R (team 0, the ASM with the intervention module when a model is given)
// against O (team 1, the ASM without intervention), or R alone.

struct TournamentOptions {
  int games = 5;               ///< count, >= 1
  double minutes = 5.0;        ///< minutes of game time per game, in (0, 120]
  std::uint64_t seed = 1;      ///< tournament seed; game i plays with GameSeed(seed, i)
  int threads = 1;             ///< worker threads, in [1, 256]
  std::string model_path;      ///< intervention model for R; "" = R plays without intervention
  /// A rule for R's intervention module in place of a model (e.g. rules::LivePolicy, the
  /// teacher played live): called once per game with that game's field and the side R defends,
  /// for a fresh rule, since rules may keep state. Empty = none. Not with model_path.
  std::function<agent::InterventionPolicy(const FieldGeometry& field, Side home_side)> make_policy;
  std::string policy_name;     ///< names the rule in logs, JSON and the table ("teacher")
  bool solo = false;           ///< R plays with no opponent
  std::string field = "mirosot96";  ///< field preset name
  std::string record_dir;      ///< write game i's log as RecordPath(DIR, i, games); "" = none
  bool overwrite = false;      ///< allow replacing logs already in record_dir
  /// The camera's noise (GameConfig::position_noise / heading_noise). The simulator is
  /// deterministic, so this seeded noise is what makes one game differ from the next; with
  /// both at 0 every game of a tournament is the same game.
  double position_noise = 0.002;  ///< metres, std dev of observed x and y
  double heading_noise = 0.02;    ///< radians, std dev of observed headings
  Conditions conditions;          ///< sensing, link latency, prediction, the paper preset
  /// Robots a team (GameConfig::SetTeamSize): 1 (one on one) or 3 (three a side, with the
  /// goal-area fouls). `controllers` / `controller_name` as in GameConfig (empty: the
  /// baseline team::IndependentController).
  int team_size = 1;
  TeamControllerFactory controllers;
  std::string controller_name;
  /// O's top speed (m/s; TeamConfig::SetTopSpeed): a fast team ~0.8, a slow one ~0.4;
  /// nullopt = the same as R (0.6).
  std::optional<double> opponent_speed;
  team::TeamPlayOptions team_play;      ///< three a side (docs/team.md)
  bool IsValid(std::string* why) const;
};

/// Reads and checks an intervention model: a missing file, an unreadable one, or one whose
/// layers do not take the ten situation variables (first layer 10) and give sweep_ball and
/// block (last layer 2) throws DataError naming the file and the field.
nn::Model LoadInterventionModel(const std::string& path);

/// The configuration of game `index` (0-based) of the tournament: seed GameSeed(seed, index),
/// field, duration, solo, camera noise, R's model, the log path when recording; the first
/// kick-off alternates between R (even games) and O (odd games).
GameConfig TournamentGame(const TournamentOptions& options, const std::optional<nn::Model>& model,
                          int index);

struct TournamentResult {
  std::vector<GameScore> games;  ///< shape = [games], in game order
  TournamentStats stats;
  TournamentInfo info;           ///< model path, seed, minutes, solo, field, log paths
  double wall_seconds = 0.0;     ///< seconds of wall time the games took
  double game_seconds = 0.0;     ///< seconds of game time played in all
  /// Three a side: per game, in game order (shape = [games]); empty one on one.
  std::vector<TeamGameStats> team_games;
};

/// Plays the tournament: validates the options (UsageError), loads the model (DataError),
/// creates record_dir, then runs the games in parallel (RunGames) with progress per game.
TournamentResult RunTournament(const TournamentOptions& options);

}  // namespace soty::game
