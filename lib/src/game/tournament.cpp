#include "soty/game/tournament.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <mutex>
#include <iomanip>
#include <sstream>
#include <thread>

#include "soty/core/error.hpp"
#include "soty/rules/outputs.hpp"
#include "soty/core/hash.hpp"
#include "soty/core/log.hpp"
#include "soty/features/situation.hpp"
#include "soty/io/model_file.hpp"

namespace soty::game {
namespace {

// Continued fraction for I_x(a, b) (modified Lentz), valid and fast for x < (a+1)/(a+b+2).
double BetaContinuedFraction(double x, double a, double b) {
  constexpr double kTiny = 1e-300;
  constexpr double kEps = 1e-16;
  const double qab = a + b, qap = a + 1.0, qam = a - 1.0;
  double c = 1.0;
  double d = 1.0 - qab * x / qap;
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 10000; ++m) {
    const double dm = static_cast<double>(m);
    const double m2 = 2.0 * dm;
    // Even step.
    double aa = dm * (b - dm) * x / ((qam + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    // Odd step.
    aa = -(a + dm) * (qab + dm) * x / ((a + m2) * (qap + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < kEps) break;
  }
  return h;
}

double LogBeta(double a, double b) {
  return std::lgamma(a) + std::lgamma(b) - std::lgamma(a + b);
}

// P(T > t) for t >= 0, computed without cancellation: 0.5 * I_{v/(v+t^2)}(v/2, 1/2).
double UpperTail(double t, double dof) {
  assert(t >= 0.0);
  const double x = dof / (dof + t * t);
  return 0.5 * RegularizedIncompleteBeta(x, 0.5 * dof, 0.5);
}

double TDensity(double t, double dof) {
  const double log_c = -0.5 * std::log(dof) - LogBeta(0.5 * dof, 0.5);
  return std::exp(log_c - 0.5 * (dof + 1.0) * std::log1p(t * t / dof));
}

void AppendNumber(std::string* out, double v) {
  if (!std::isfinite(v)) {
    *out += "null";
    return;
  }
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  *out += buf;
}

std::string Fixed(double v, int digits) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%+.*f", digits, v);
  return buf;
}

}  // namespace

double RegularizedIncompleteBeta(double x, double a, double b) {
  assert(a > 0.0 && b > 0.0);
  assert(x >= 0.0 && x <= 1.0);
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double log_front = a * std::log(x) + b * std::log1p(-x) - LogBeta(a, b);
  const double front = std::exp(log_front);
  if (x < (a + 1.0) / (a + b + 2.0)) return front * BetaContinuedFraction(x, a, b) / a;
  return 1.0 - front * BetaContinuedFraction(1.0 - x, b, a) / b;
}

double StudentTCdf(double t, double dof) {
  assert(dof > 0.0);
  if (std::isnan(t)) return t;
  const double tail = UpperTail(std::abs(t), dof);
  return t >= 0.0 ? 1.0 - tail : tail;
}

double StudentTQuantile(double p, double dof) {
  assert(dof > 0.0);
  assert(p > 0.0 && p < 1.0);
  if (p == 0.5) return 0.0;
  if (p < 0.5) return -StudentTQuantile(1.0 - p, dof);
  const double target = 1.0 - p;  // upper-tail probability, in (0, 0.5)
  // Bracket: the tail decreases from 0.5 at t = 0.
  double lo = 0.0, hi = 1.0;
  while (UpperTail(hi, dof) > target) {
    lo = hi;
    hi *= 2.0;
    if (hi > 1e300) return std::numeric_limits<double>::infinity();
  }
  double t = 0.5 * (lo + hi);
  for (int iter = 0; iter < 200; ++iter) {
    const double f = UpperTail(t, dof) - target;  // decreasing in t
    if (f > 0.0) lo = t; else hi = t;
    if (f == 0.0) break;
    // Newton step on the tail (derivative -density); fall back to bisection if it leaves the
    // bracket.
    double next = t + f / TDensity(t, dof);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - t) <= 1e-15 * std::max(1.0, std::abs(t))) {
      t = next;
      break;
    }
    t = next;
  }
  return t;
}

MeanEstimate EstimateMean(std::span<const double> sample, double level) {
  assert(!sample.empty());
  assert(level > 0.0 && level < 1.0);
  MeanEstimate e;
  e.n = static_cast<int>(sample.size());
  double sum = 0.0;
  for (double v : sample) sum += v;
  e.mean = sum / e.n;
  if (e.n < 2) return e;
  double ss = 0.0;
  for (double v : sample) ss += (v - e.mean) * (v - e.mean);
  e.stddev = std::sqrt(ss / (e.n - 1));
  e.std_error = e.stddev / std::sqrt(static_cast<double>(e.n));
  e.t_quantile = StudentTQuantile(0.5 * (1.0 + level), e.n - 1.0);
  e.ci = ConfidenceInterval{e.mean - e.t_quantile * e.std_error,
                            e.mean + e.t_quantile * e.std_error};
  return e;
}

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

std::string FormatStats(const TournamentStats& s) {
  std::ostringstream o;
  o << "games " << s.games << ": R won " << s.wins << ", drew " << s.draws << ", lost "
    << s.losses << "\n";
  o << "goals: R " << s.goals_for << " : O " << s.goals_against << " (" << std::fixed;
  o.precision(2);
  o << static_cast<double>(s.goals_for) / s.games << " : "
    << static_cast<double>(s.goals_against) / s.games << " per game)\n";
  const MeanEstimate& d = s.goal_difference;
  o << "mean goal difference (R - O): " << Fixed(d.mean, 3) << " per game";
  if (d.ci) {
    o << ", 95% CI [" << Fixed(d.ci->low, 3) << ", " << Fixed(d.ci->high, 3) << "]"
      << " (t = " << std::setprecision(3) << d.t_quantile << ", " << d.n - 1
      << " dof, sd " << d.stddev << ")\n";
  } else {
    o << ", 95% CI undefined (1 game: no variance estimate)\n";
  }
  return o.str();
}

std::string JsonString(std::string_view s) {
  std::string out = "\"";
  for (char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (ch) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += ch;
        }
    }
  }
  return out + "\"";
}

std::string TournamentJson(std::span<const GameScore> games, const TournamentStats& stats,
                           const TournamentInfo& info) {
  std::string j = "{";
  j += "\"model\": " + (info.model_path.empty() ? std::string("null") : JsonString(info.model_path));
  j += ", \"policy\": " +
       (info.policy_name.empty() ? std::string("null") : JsonString(info.policy_name));
  j += ", \"seed\": " + std::to_string(info.seed);
  j += ", \"minutes\": ";
  AppendNumber(&j, info.minutes);
  j += std::string(", \"solo\": ") + (info.solo ? "true" : "false");
  j += ", \"field\": " + JsonString(info.field);
  j += ", \"games\": [";
  for (std::size_t i = 0; i < games.size(); ++i) {
    if (i) j += ", ";
    j += "{\"home\": " + std::to_string(games[i].home) +
         ", \"away\": " + std::to_string(games[i].away) + "}";
  }
  j += "]";
  j += ", \"num_games\": " + std::to_string(stats.games);
  j += ", \"wins\": " + std::to_string(stats.wins);
  j += ", \"draws\": " + std::to_string(stats.draws);
  j += ", \"losses\": " + std::to_string(stats.losses);
  j += ", \"goals_for\": " + std::to_string(stats.goals_for);
  j += ", \"goals_against\": " + std::to_string(stats.goals_against);
  j += ", \"mean_goal_difference\": ";
  AppendNumber(&j, stats.goal_difference.mean);
  j += ", \"sd_goal_difference\": ";
  if (stats.goal_difference.n >= 2) AppendNumber(&j, stats.goal_difference.stddev);
  else j += "null";
  j += ", \"ci95\": ";
  if (stats.goal_difference.ci) {
    j += "[";
    AppendNumber(&j, stats.goal_difference.ci->low);
    j += ", ";
    AppendNumber(&j, stats.goal_difference.ci->high);
    j += "]";
  } else {
    j += "null";
  }
  j += std::string(", \"ci95_defined\": ") + (stats.goal_difference.ci ? "true" : "false");
  if (!info.logs.empty()) {
    j += ", \"logs\": [";
    for (std::size_t i = 0; i < info.logs.size(); ++i) {
      if (i) j += ", ";
      j += JsonString(info.logs[i]);
    }
    j += "]";
  }
  j += "}";
  return j;
}

std::uint64_t GameSeed(std::uint64_t tournament_seed, int index) {
  assert(index >= 0);
  return Mix64(Mix64(tournament_seed) ^ (static_cast<std::uint64_t>(index) + 1));
}

bool RunGamesOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (num_games < 1) return fail("--games must be at least 1");
  if (threads < 1) return fail("--threads must be at least 1");
  return true;
}

std::vector<GameScore> RunGames(const RunGamesOptions& options, const GameFunction& play) {
  std::string why;
  if (!options.IsValid(&why)) throw UsageError(why);
  const int n = options.num_games;
  const int workers = std::min(options.threads, n);
  std::vector<GameScore> results(n);
  std::vector<std::exception_ptr> errors(n);
  std::atomic<int> next{0};
  std::atomic<bool> failed{false};
  std::mutex progress_mutex;
  long long done = 0;
  auto work = [&] {
    for (;;) {
      const int i = next.fetch_add(1);
      if (i >= n || failed.load()) return;
      try {
        results[i] = play(i, GameSeed(options.seed, i));
      } catch (...) {
        errors[i] = std::current_exception();
        failed.store(true);
        return;
      }
      std::lock_guard lock(progress_mutex);
      ++done;
      const std::string detail = "game " + std::to_string(i + 1) + " R " +
                                 std::to_string(results[i].home) + " : O " +
                                 std::to_string(results[i].away);
      ReportProgress({options.task, done, n, detail});
    }
  };
  if (workers == 1) {
    work();
  } else {
    std::vector<std::jthread> pool;
    pool.reserve(workers);
    for (int w = 0; w < workers; ++w) pool.emplace_back(work);
  }  // jthreads join here
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  return results;
}

bool TournamentOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (games < 1) return fail("--games must be at least 1 (got " + std::to_string(games) + ")");
  if (!(std::isfinite(minutes) && minutes > 0.0 && minutes <= 120.0))
    return fail("--minutes must be in (0, 120]");
  if (threads < 1 || threads > 256)
    return fail("--threads must be in [1, 256] (got " + std::to_string(threads) + ")");
  if (!FieldGeometry::FromName(field))
    return fail("--field must be mirosot96 or vss3v3 (got '" + field + "')");
  if (make_policy && !model_path.empty()) return fail("--model and --teacher exclude each other");
  if (!(std::isfinite(position_noise) && position_noise >= 0.0 && position_noise <= 0.05))
    return fail("--position-noise must be in [0, 0.05] m");
  if (!(std::isfinite(heading_noise) && heading_noise >= 0.0 && heading_noise <= 0.5))
    return fail("--heading-noise must be in [0, 0.5] rad");
  return true;
}

nn::Model LoadInterventionModel(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw DataError(path, "", "model file not found");
  if (std::filesystem::is_directory(path, ec))
    throw DataError(path, "", "is a folder, not a model file");
  nn::Model model = io::ReadModel(path);
  rules::CheckInterventionModel(model, path);
  return model;
}

std::string TournamentLogPath(const std::string& record_dir, int index, int num_games) {
  const int digits = std::max(3, static_cast<int>(std::to_string(num_games).size()));
  std::string number = std::to_string(index + 1);
  number.insert(0, static_cast<std::size_t>(std::max(0, digits - static_cast<int>(number.size()))),
                '0');
  return (std::filesystem::path(record_dir) / ("game-" + number + ".h5")).string();
}

GameConfig TournamentGame(const TournamentOptions& options, const std::optional<nn::Model>& model,
                          int index) {
  GameConfig c;
  const std::optional<FieldGeometry> field = FieldGeometry::FromName(options.field);
  if (!field) throw UsageError("--field must be mirosot96 or vss3v3 (got '" + options.field + "')");
  c.SetField(*field);
  c.referee.duration = options.minutes * 60.0;
  c.seed = GameSeed(options.seed, index);
  c.solo = options.solo;
  c.model = model;
  if (!model && options.make_policy) {
    c.policy = options.make_policy();
    c.policy_name = options.policy_name.empty() ? "rule" : options.policy_name;
  }
  c.world.position_noise = options.position_noise;
  c.world.heading_noise = options.heading_noise;
  c.referee.first_kickoff_team = options.solo ? 0 : index % 2;
  if (!options.record_dir.empty())
    c.record_path = TournamentLogPath(options.record_dir, index, options.games);
  c.overwrite = options.overwrite;
  c.notes = "soty-play match: game " + std::to_string(index + 1) + " of " +
            std::to_string(options.games) + ", tournament seed " + std::to_string(options.seed) +
            (options.solo ? ", R solo" : "") + ", R " +
            (model                ? "with intervention (" + options.model_path + ")"
             : options.make_policy ? "with intervention by rule (" + c.policy_name + ")"
                                   : "without intervention") +
            ", O without intervention";
  return c;
}

TournamentResult RunTournament(const TournamentOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw UsageError(why);
  std::optional<nn::Model> model;
  if (!options.model_path.empty()) model = LoadInterventionModel(options.model_path);
  if (!options.record_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(options.record_dir, ec);
    if (ec) throw DataError(options.record_dir, "", "cannot create the folder: " + ec.message());
  }
  TournamentResult result;
  result.info.model_path = options.model_path;
  if (options.make_policy)
    result.info.policy_name = options.policy_name.empty() ? "rule" : options.policy_name;
  result.info.seed = options.seed;
  result.info.minutes = options.minutes;
  result.info.solo = options.solo;
  result.info.field = options.field;
  std::vector<double> durations(options.games, 0.0);

  RunGamesOptions run;
  run.num_games = options.games;
  run.threads = options.threads;
  run.seed = options.seed;
  run.task = options.solo ? "solo games" : "games";
  const auto start = std::chrono::steady_clock::now();
  result.games = RunGames(run, [&](int index, [[maybe_unused]] std::uint64_t seed) {
    GameConfig config = TournamentGame(options, model, index);
    assert(config.seed == seed);
    const GameResult r = RunGame(config);
    durations[index] = r.duration;
    return GameScore{r.goals[0], r.goals[1]};
  });
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (double d : durations) result.game_seconds += d;
  result.stats = ComputeStats(result.games);
  if (!options.record_dir.empty()) {
    for (int i = 0; i < options.games; ++i)
      result.info.logs.push_back(TournamentLogPath(options.record_dir, i, options.games));
  }
  return result;
}

}  // namespace soty::game
