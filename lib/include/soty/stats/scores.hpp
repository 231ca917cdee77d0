#pragma once
// Statistics over the scores of a set of one-on-one games (the paper's Table 1): wins, draws,
// losses, goals, the mean goal difference with its Student-t 95% confidence interval, and the
// score table and summary text that soty-play match prints. See docs/play.md.
#include <span>
#include <string>
#include <string_view>

#include "soty/stats/student_t.hpp"

namespace soty::stats {

/// The score of one game, from R's (team 0's) point of view.
struct GameScore {
  int home = 0;  ///< goals scored by R (team 0), count
  int away = 0;  ///< goals scored by O (team 1), count; in solo play, goals R put in its own net
  bool operator==(const GameScore&) const = default;
};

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

/// The score table laid out like the paper's Table 1: a header row "Game 1 2 ... Total", a row
/// R and a row O with the goals of each game and the totals. With more than `max_columns`
/// games only the first `max_columns` are shown, then "...", then the total over all games,
/// and a note line says so. `home_name` and `away_name` label the two rows.
std::string FormatScoreTable(std::span<const GameScore> games, int max_columns = 10,
                             std::string_view home_name = "R", std::string_view away_name = "O");

/// Human summary of the statistics: wins/draws/losses, goals, mean goal difference with its
/// 95% CI ("undefined (1 game)" for a single game). The names label the two sides.
std::string FormatStats(const TournamentStats& stats, std::string_view home_name = "R",
                        std::string_view away_name = "O");

}  // namespace soty::stats
