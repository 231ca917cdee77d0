#pragma once
// Tournaments of one-on-one games (the paper's Table 1): run N seeded games on T threads,
// then the statistics over them (wins, draws, losses, goals, mean goal difference with a
// Student-t 95% confidence interval), the score table and a JSON summary.
// See docs/play.md.
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "soty/game/match.hpp"
#include "soty/nn/model.hpp"

namespace soty::game {

/// The score of one game, from R's (team 0's) point of view.
struct GameScore {
  int home = 0;  ///< goals scored by R (team 0), count
  int away = 0;  ///< goals scored by O (team 1), count; in solo play, goals R put in its own net
  bool operator==(const GameScore&) const = default;
};

// ---------------------------------------------------------------------------------------------
// Statistics

/// Quantile of Student's t distribution with `dof` > 0 degrees of freedom at probability p in
/// (0, 1): the t with P(T <= t) = p. Computed by solving the tail equation
/// 0.5 * I_{dof/(dof+t^2)}(dof/2, 1/2) = 1 - p (regularised incomplete beta by Lentz's
/// continued fraction) with safeguarded Newton steps; relative error below 1e-10.
double StudentTQuantile(double p, double dof);
/// P(T <= t) for Student's t with `dof` > 0 degrees of freedom.
double StudentTCdf(double t, double dof);
/// Regularised incomplete beta function I_x(a, b), a, b > 0, x in [0, 1].
double RegularizedIncompleteBeta(double x, double a, double b);

/// A two-sided confidence interval for a mean.
struct ConfidenceInterval {
  double low = 0.0;   ///< same unit as the sample (goals per game)
  double high = 0.0;  ///< same unit as the sample (goals per game)
};

/// Mean with a two-sided t confidence interval at `level` (e.g. 0.95) over `sample`
/// (shape = [n], n >= 1). The interval is nullopt when n = 1 (undefined: no variance estimate).
struct MeanEstimate {
  int n = 0;                ///< sample size
  double mean = 0.0;        ///< sample mean
  double stddev = 0.0;      ///< sample standard deviation (n - 1 in the denominator); 0 if n = 1
  double std_error = 0.0;   ///< stddev / sqrt(n)
  double t_quantile = 0.0;  ///< t_{(1+level)/2, n-1}; 0 if n = 1
  std::optional<ConfidenceInterval> ci;  ///< nullopt if n = 1
};
MeanEstimate EstimateMean(std::span<const double> sample, double level = 0.95);

/// Everything reported over a set of games (R's point of view).
struct TournamentStats {
  int games = 0;          ///< count
  int wins = 0;           ///< games R won, count
  int draws = 0;          ///< count
  int losses = 0;         ///< games R lost, count
  int goals_for = 0;      ///< goals by R over all games, count
  int goals_against = 0;  ///< goals by O over all games, count
  MeanEstimate goal_difference;  ///< per game, home - away, goals; ci at 95%
};
/// Statistics over `games` (shape = [n], n >= 1).
TournamentStats ComputeStats(std::span<const GameScore> games);

// ---------------------------------------------------------------------------------------------
// Output

/// The score table laid out like the paper's Table 1: a header row "Game 1 2 ... Total", a row
/// R and a row O with the goals of each game and the totals. With more than `max_columns`
/// games only the first `max_columns` are shown, then "...", then the total over all games,
/// and a note line says so. `home_name` and `away_name` label the two rows.
std::string FormatScoreTable(std::span<const GameScore> games, int max_columns = 10,
                             std::string_view home_name = "R", std::string_view away_name = "O");

/// Human summary of the statistics: wins/draws/losses, goals, mean goal difference with its
/// 95% CI ("undefined (1 game)" for a single game).
std::string FormatStats(const TournamentStats& stats);

/// What the JSON summary states besides the games themselves.
struct TournamentInfo {
  std::string model_path;        ///< "" when R plays without intervention (JSON null)
  std::string policy_name;       ///< R's rule in place of a model; "" for none (JSON null)
  std::uint64_t seed = 0;        ///< the tournament seed (--seed)
  double minutes = 5.0;          ///< minutes, length of each game
  bool solo = false;             ///< R played alone
  std::string field = "mirosot96";  ///< field preset name
  std::vector<std::string> logs;    ///< shape = [n] or empty: log path of each game
};

/// One JSON object: "games": [{"home":..,"away":..}, ...], "wins", "draws", "losses",
/// "goals_for", "goals_against", "mean_goal_difference", "sd_goal_difference",
/// "ci95": [low, high] (null when undefined), "ci95_defined", "model" (null without one),
/// "policy" (R's rule in place of a model, null without one),
/// "seed", "minutes", "solo", "field", "logs" (when recorded). No trailing newline.
std::string TournamentJson(std::span<const GameScore> games, const TournamentStats& stats,
                           const TournamentInfo& info);

/// A JSON string literal for `s` (quotes and escapes included).
std::string JsonString(std::string_view s);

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

/// Runs games 0..num_games-1 on `threads` std::threads (each game independent, taken from a
/// shared counter), reporting progress after each game. Results are in game order. If any game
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
  /// teacher played live): called once per game for a fresh rule, since rules may keep state.
  /// Empty = none. Not with model_path.
  std::function<agent::InterventionPolicy()> make_policy;
  std::string policy_name;     ///< names the rule in logs, JSON and the table ("teacher")
  bool solo = false;           ///< R plays with no opponent
  std::string field = "mirosot96";  ///< field preset name
  std::string record_dir;      ///< write each game's log as DIR/game-NNN.h5; "" = no logs
  bool overwrite = false;      ///< allow replacing logs already in record_dir
  /// The camera's noise (GameConfig::position_noise / heading_noise). The simulator is
  /// deterministic, so this seeded noise is what makes one game differ from the next; with
  /// both at 0 every game of a tournament is the same game.
  double position_noise = 0.002;  ///< metres, std dev of observed x and y
  double heading_noise = 0.02;    ///< radians, std dev of observed headings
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

/// Path of game `index`'s log in `record_dir` (game-001.h5, ...; at least three digits).
std::string TournamentLogPath(const std::string& record_dir, int index, int num_games);

struct TournamentResult {
  std::vector<GameScore> games;  ///< shape = [games], in game order
  TournamentStats stats;
  TournamentInfo info;           ///< model path, seed, minutes, solo, field, log paths
  double wall_seconds = 0.0;     ///< seconds of wall time the games took
  double game_seconds = 0.0;     ///< seconds of game time played in all
};

/// Plays the tournament: validates the options (UsageError), loads the model (DataError),
/// creates record_dir, then runs the games in parallel (RunGames) with progress per game.
TournamentResult RunTournament(const TournamentOptions& options);

}  // namespace soty::game
