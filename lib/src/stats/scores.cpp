#include "soty/stats/scores.hpp"

#include <algorithm>
#include <cassert>
#include <cstdio>
#include <iomanip>
#include <sstream>
#include <vector>

namespace soty::stats {
namespace {

std::string Fixed(double v, int digits) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%+.*f", digits, v);
  return buf;
}

}  // namespace

TournamentStats ComputeStats(std::span<const GameScore> games) {
  assert(!games.empty());
  TournamentStats s;
  s.games = static_cast<int>(games.size());
  std::vector<double> diff;
  diff.reserve(games.size());
  for (const GameScore& g : games) {
    s.goals_for += g.home;
    s.goals_against += g.away;
    if (g.home > g.away) ++s.wins;
    else if (g.home < g.away) ++s.losses;
    else ++s.draws;
    diff.push_back(static_cast<double>(g.home - g.away));
  }
  s.goal_difference = EstimateMean(diff, 0.95);
  return s;
}

std::string FormatScoreTable(std::span<const GameScore> games, int max_columns,
                             std::string_view home_name, std::string_view away_name) {
  assert(max_columns >= 1);
  const int n = static_cast<int>(games.size());
  const int shown = std::min(n, max_columns);
  const bool cut = shown < n;
  int total_home = 0, total_away = 0;
  for (const GameScore& g : games) {
    total_home += g.home;
    total_away += g.away;
  }
  // Cells: label column, one per shown game, "..." if cut, "Total".
  std::vector<std::string> head{"Game"}, row_r{std::string(home_name)},
      row_o{std::string(away_name)};
  for (int i = 0; i < shown; ++i) {
    head.push_back(std::to_string(i + 1));
    row_r.push_back(std::to_string(games[i].home));
    row_o.push_back(std::to_string(games[i].away));
  }
  if (cut) {
    head.emplace_back("...");
    row_r.emplace_back("...");
    row_o.emplace_back("...");
  }
  head.emplace_back("Total");
  row_r.push_back(std::to_string(total_home));
  row_o.push_back(std::to_string(total_away));

  std::vector<std::size_t> width(head.size());
  for (std::size_t c = 0; c < head.size(); ++c)
    width[c] = std::max({head[c].size(), row_r[c].size(), row_o[c].size()});
  auto line = [&](const std::vector<std::string>& cells) {
    std::string s;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (c == 0) {
        s += cells[c] + std::string(width[c] - cells[c].size(), ' ');
        s += " |";
      } else {
        s += ' ';
        s += std::string(width[c] - cells[c].size(), ' ') + cells[c];
        if (c + 2 == cells.size()) s += " |";  // rule before the total
      }
    }
    return s + "\n";
  };
  std::string out = line(head);
  const std::string first = line(head);
  std::string rule(first.size() - 1, '-');
  for (std::size_t i = 0; i < first.size(); ++i)
    if (first[i] == '|') rule[i] = '+';
  out += rule + "\n";
  out += line(row_r);
  out += line(row_o);
  if (cut) {
    out += "(first " + std::to_string(shown) + " of " + std::to_string(n) +
           " games shown; Total is over all " + std::to_string(n) + " games)\n";
  }
  return out;
}

std::string FormatStats(const TournamentStats& s, std::string_view home_name,
                        std::string_view away_name) {
  std::ostringstream o;
  o << "games " << s.games << ": " << home_name << " won " << s.wins << ", drew " << s.draws
    << ", lost " << s.losses << "\n";
  o << "goals: " << home_name << " " << s.goals_for << " : " << away_name << " "
    << s.goals_against << " (" << std::fixed;
  o.precision(2);
  o << static_cast<double>(s.goals_for) / s.games << " : "
    << static_cast<double>(s.goals_against) / s.games << " per game)\n";
  const MeanEstimate& d = s.goal_difference;
  o << "mean goal difference (" << home_name << " - " << away_name << "): " << Fixed(d.mean, 3)
    << " per game";
  if (d.ci) {
    o << ", 95% CI [" << Fixed(d.ci->low, 3) << ", " << Fixed(d.ci->high, 3) << "]"
      << " (t = " << std::setprecision(3) << d.t_quantile << ", " << d.n - 1
      << " dof, sd " << d.stddev << ")\n";
  } else {
    o << ", 95% CI undefined (1 game: no variance estimate)\n";
  }
  return o.str();
}

}  // namespace soty::stats
