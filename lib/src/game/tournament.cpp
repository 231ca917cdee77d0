#include "soty/game/tournament.hpp"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>

#include "soty/core/check.hpp"
#include "soty/core/error.hpp"
#include "soty/rules/outputs.hpp"
#include "soty/core/hash.hpp"
#include "soty/core/log.hpp"
#include "soty/core/parallel.hpp"
#include "soty/features/situation.hpp"
#include "soty/io/model_file.hpp"
#include "soty/stats/json.hpp"
#include "soty/team/independent.hpp"
#include "soty/team/roles.hpp"
#include "soty/team/set_plays.hpp"
#include "soty/team/zone_controller.hpp"

namespace soty::game {

std::string TournamentJson(std::span<const GameScore> games, const TournamentStats& stats,
                           const TournamentInfo& info, std::span<const TeamGameStats> team_games) {
  using stats::Json;
  const stats::MeanEstimate& d = stats.goal_difference;
  Json j;
  j["model"] = info.model_path.empty() ? Json() : Json(info.model_path);
  j["policy"] = info.policy_name.empty() ? Json() : Json(info.policy_name);
  j["seed"] = info.seed;
  j["minutes"] = info.minutes;
  j["solo"] = info.solo;
  j["field"] = info.field;
  j["games"] = Json::array();
  for (const GameScore& g : games) j["games"].push_back({{"home", g.home}, {"away", g.away}});
  j["num_games"] = stats.games;
  j["wins"] = stats.wins;
  j["draws"] = stats.draws;
  j["losses"] = stats.losses;
  j["goals_for"] = stats.goals_for;
  j["goals_against"] = stats.goals_against;
  j["mean_goal_difference"] = d.mean;
  j["sd_goal_difference"] = d.n >= 2 ? Json(d.stddev) : Json();
  j["ci95"] = d.ci ? Json::array({d.ci->low, d.ci->high}) : Json();
  j["ci95_defined"] = d.ci.has_value();
  if (!info.logs.empty()) j["logs"] = info.logs;
  if (!team_games.empty()) {
    const TeamSummary t = SummariseTeamGames(team_games);
    auto estimate = [](const stats::MeanEstimate& m) {
      Json e;
      e["mean"] = m.mean;
      e["ci95"] = m.ci ? Json::array({m.ci->low, m.ci->high}) : Json();
      return e;
    };
    auto both = [&](const std::array<stats::MeanEstimate, 2>& m) {
      Json e;
      e["R"] = estimate(m[0]);
      e["O"] = estimate(m[1]);
      return e;
    };
    j["team"] = {{"stalls", both(t.stalls)},
                 {"teammate_collisions", both(t.teammate_collisions)},
                 {"conceded_after_foul", both(t.conceded_after_foul)},
                 {"fouls_for", both(t.fouls_for)}};
    j["team_games"] = Json::array();
    for (const TeamGameStats& g : team_games) {
      j["team_games"].push_back({{"stalls", g.stalls},
                                 {"teammate_collisions", g.teammate_collisions},
                                 {"conceded_after_foul", g.conceded_after_foul},
                                 {"fouls_for", g.fouls_for},
                                 {"free_balls", g.free_balls}});
    }
  }
  if (info.team_size != 1) {
    j["team_size"] = info.team_size;
    const RestartCounts& r = info.restarts;
    j["restarts"] = {{"kickoff", r.kickoffs},         {"free_ball", r.free_balls},
                     {"penalty_kick", r.penalty_kicks}, {"free_kick", r.free_kicks},
                     {"goal_kick", r.goal_kicks}};
  }
  return stats::JsonLine(j);
}

TeamSummary SummariseTeamGames(std::span<const TeamGameStats> games) {
  SOTY_CHECK(!games.empty(), "no games");
  TeamSummary out;
  auto mean = [&](auto field, std::size_t t) {
    std::vector<double> v;
    for (const TeamGameStats& g : games) v.push_back(static_cast<double>(field(g)[t]));
    return stats::EstimateMean(v);
  };
  for (std::size_t t = 0; t < 2; ++t) {
    out.stalls[t] = mean([](const TeamGameStats& g) { return g.stalls; }, t);
    out.teammate_collisions[t] = mean([](const TeamGameStats& g) { return g.teammate_collisions; }, t);
    out.conceded_after_foul[t] = mean([](const TeamGameStats& g) { return g.conceded_after_foul; }, t);
    out.fouls_for[t] = mean([](const TeamGameStats& g) { return g.fouls_for; }, t);
  }
  return out;
}

std::string FormatTeamSummary(const TeamSummary& s) {
  auto line = [](const char* name, const std::array<stats::MeanEstimate, 2>& m) {
    char buf[256];
    auto one = [](const stats::MeanEstimate& e) {
      char b[96];
      if (e.ci)
        std::snprintf(b, sizeof b, "%.2f [%.2f, %.2f]", e.mean, e.ci->low, e.ci->high);
      else
        std::snprintf(b, sizeof b, "%.2f", e.mean);
      return std::string(b);
    };
    std::snprintf(buf, sizeof buf, "%-36s R %-22s O %s\n", name, one(m[0]).c_str(),
                  one(m[1]).c_str());
    return std::string(buf);
  };
  return "per game, mean [95% CI]:\n" + line("stalls (no progress > 2 s)", s.stalls) +
         line("teammate collisions", s.teammate_collisions) +
         line("goals conceded <= 5 s after a foul", s.conceded_after_foul) +
         line("fouls awarded (penalty/free/goal kick)", s.fouls_for);
}

void RestartCounts::Add(const GameResult& r) {
  kickoffs += r.kickoffs;
  free_balls += r.free_balls;
  penalty_kicks += r.penalty_kicks;
  free_kicks += r.free_kicks;
  goal_kicks += r.goal_kicks;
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
  if (num_games < 1) return fail("`games` must be at least 1");
  if (threads < 1) return fail("`threads` must be at least 1");
  return true;
}

std::vector<GameScore> RunGames(const RunGamesOptions& options, const GameFunction& play) {
  std::string why;
  if (!options.IsValid(&why)) throw UsageError(why);
  const int n = options.num_games;
  std::vector<GameScore> results(n);
  std::mutex progress_mutex;
  long long done = 0;
  ParallelFor(n, options.threads, [&](int i) {
    results[i] = play(i, GameSeed(options.seed, i));
    std::lock_guard lock(progress_mutex);
    ++done;
    const std::string detail = "game " + std::to_string(i + 1) + " R " +
                               std::to_string(results[i].home) + " : O " +
                               std::to_string(results[i].away);
    ReportProgress({options.task, done, n, detail});
  });
  return results;
}

bool TournamentOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (games < 1) return fail("`games` must be at least 1 (got " + std::to_string(games) + ")");
  if (!(std::isfinite(minutes) && minutes > 0.0 && minutes <= 120.0))
    return fail("`minutes` must be in (0, 120]");
  if (threads < 1 || threads > 256)
    return fail("`threads` must be in [1, 256] (got " + std::to_string(threads) + ")");
  if (!FieldGeometry::FromName(field))
    return fail("`field` must be mirosot96 or vss3v3 (got '" + field + "')");
  if (make_policy && !model_path.empty()) return fail("`model` and `teacher` exclude each other");
  if (team_size != 1 && team_size != 3)
    return fail("`team_size` must be 1 or 3 (got " + std::to_string(team_size) + ")");
  if (team_size != 1 && solo) return fail("`solo` plays one robot: not with `team_size` 3");
  if (const std::string p = sim::CameraNoiseProblem(position_noise, heading_noise); !p.empty())
    return fail(p);
  if (!conditions.IsValid(why)) return false;
  if (!conditions.preset.empty() && field != "mirosot96")
    return fail("`preset` " + conditions.preset + " plays on mirosot96, not `field` " + field);
  if (opponent_speed && !(std::isfinite(*opponent_speed) && *opponent_speed >= 0.1 &&
                          *opponent_speed <= 3.0))
    return fail("`opponent_speed` must be in [0.1, 3] m/s");
  if (opponent_speed && solo) return fail("`opponent_speed` needs an opponent (not `solo`)");
  if (!team_play.IsValid(team_size, static_cast<bool>(controllers), why)) return false;
  return true;
}

TeamGameStats ComputeTeamGameStats(const GameResult& r, double frame_period) {
  TeamGameStats s;
  for (int t = 0; t < 2; ++t) {
    const TeamStats& ts = r.teams[static_cast<std::size_t>(t)];
    s.stalls[static_cast<std::size_t>(t)] = ts.stalls;
    s.stalled_seconds[static_cast<std::size_t>(t)] = ts.stalled_seconds;
    s.teammate_collisions[static_cast<std::size_t>(t)] = ts.teammate_collisions;
  }
  s.fouls_for = r.fouls_for;
  s.free_balls = r.free_balls;
  double last_foul = -1e300;  // seconds of the latest foul restart
  for (const io::Event& e : r.events) {
    const double t = static_cast<double>(e.frame) * frame_period;
    if (e.kind == EventKind::kPenaltyKick || e.kind == EventKind::kFreeKick ||
        e.kind == EventKind::kGoalKick || e.kind == EventKind::kFreeBall) {
      last_foul = t;
    } else if (e.kind == EventKind::kGoal && (e.team == 0 || e.team == 1) &&
               t - last_foul <= kConcededWindow) {
      ++s.conceded_after_foul[static_cast<std::size_t>(1 - e.team)];
    }
  }
  return s;
}

nn::Model LoadInterventionModel(const std::string& path) {
  nn::Model model = io::ReadModel(path);  // io checks the file first (RequireInputFile)
  rules::CheckInterventionModel(model, path);
  return model;
}

GameConfig TournamentGame(const TournamentOptions& options, const std::optional<nn::Model>& model,
                          int index) {
  GameConfig c;
  const std::optional<FieldGeometry> field = FieldGeometry::FromName(options.field);
  if (!field) throw UsageError("`field` must be mirosot96 or vss3v3 (got '" + options.field + "')");
  c.SetField(*field);
  c.referee.duration = options.minutes * 60.0;
  c.seed = GameSeed(options.seed, index);
  c.solo = options.solo;
  c.model = model;
  if (!model && options.make_policy) {
    c.policy = options.make_policy(*field, c.teams[0].agent.side);
    c.policy_name = options.policy_name.empty() ? "rule" : options.policy_name;
  }
  c.world.position_noise = options.position_noise;
  c.world.heading_noise = options.heading_noise;
  options.conditions.Apply(&c);
  c.referee.first_kickoff_team = options.solo ? 0 : index % 2;
  // Whose body Box2D creates first, alternating in pairs of games so that it and the first
  // kick-off are balanced together (GameConfig::first_body_team).
  c.first_body_team = options.solo ? 0 : (index / 2) % 2;
  if (!options.record_dir.empty())
    c.record_path = RecordPath(options.record_dir, index, options.games);
  c.overwrite = options.overwrite;
  if (options.opponent_speed) c.teams[1].SetTopSpeed(*options.opponent_speed);
  std::string team_notes;
  if (const team::TeamPlayOptions& tp = options.team_play; options.team_size > 1) {
    c.SetTeamSize(options.team_size);
    c.controllers = options.controllers;
    c.controller_name = options.controller_name;
    team_notes = ", " + std::to_string(options.team_size) + " a side";
    if (!tp.strategy.empty() || !tp.opponent_strategy.empty()) {
      const team::StrategyBook book = team::LoadStrategyBook(tp, options.team_size);
      std::array<std::optional<team::Strategy>, 2> strategy;
      const std::array<std::string, 2> names = {tp.strategy, tp.opponent_strategy};
      const std::array<const char*, 2> flags = {"`strategy`", "`opponent_strategy`"};
      for (std::size_t t = 0; t < 2; ++t)
        if (!names[t].empty()) strategy[t] = team::FindStrategy(book, tp, names[t], flags[t]);
      const std::optional<team::SetPlayBook> plays = team::LoadSetPlays(tp);
      const std::array<team::Zone, 2> zones = {tp.zone, tp.opponent_zone};
      c.controllers = [strategy, plays, zones](int t, const GameConfig& g)
          -> std::unique_ptr<team::TeamController> {
        const std::size_t ti = static_cast<std::size_t>(t);
        const pipeline::Intervention intervention{g.model, g.policy};
        std::vector<agent::Agent> agents;
        for (int k = 0; k < g.team_size; ++k)
          agents.push_back(intervention.MakeAgent(g.teams[ti].agent, t));
        return team::MakeTeamController(strategy[ti], zones[ti], plays, std::move(agents));
      };
      auto describe = [&](std::size_t t) {
        if (!strategy[t]) return std::string("independent");
        return strategy[t]->name + " " + std::string(team::ZoneName(zones[t])) + " zone" +
               (plays ? " with set plays" : "");
      };
      c.controller_name = "R " + describe(0) + ", O " + describe(1) +
                          (tp.strategies_path.empty() ? "" : ", strategies " + tp.strategies_path) +
                          (tp.set_plays_path.empty() ? "" : ", set plays " + tp.set_plays_path);
      team_notes += " (" + c.controller_name + ")";
    }
  }
  c.notes = "soty-play match: game " + std::to_string(index + 1) + " of " +
            std::to_string(options.games) + ", tournament seed " + std::to_string(options.seed) +
            (options.solo ? ", R solo" : "") + ", R " +
            (model                ? "with intervention (" + options.model_path + ")"
             : options.make_policy ? "with intervention by rule (" + c.policy_name + ")"
                                   : "without intervention") +
            ", O without intervention" + team_notes;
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
  result.info.team_size = options.team_size;
  std::vector<double> durations(options.games, 0.0);
  std::vector<RestartCounts> restarts(static_cast<std::size_t>(options.games));

  RunGamesOptions run;
  run.num_games = options.games;
  run.threads = options.threads;
  run.seed = options.seed;
  run.task = options.solo ? "solo games" : "games";
  const auto start = std::chrono::steady_clock::now();
  const bool teams = options.team_size > 1;
  if (teams) result.team_games.resize(static_cast<std::size_t>(options.games));
  result.games = RunGames(run, [&](int index, [[maybe_unused]] std::uint64_t seed) {
    GameConfig config = TournamentGame(options, model, index);
    assert(config.seed == seed);
    const GameResult r = RunGame(config);
    durations[index] = r.duration;
    if (teams) {
      result.team_games[static_cast<std::size_t>(index)] =
          ComputeTeamGameStats(r, config.world.frame_period);
    }
    restarts[static_cast<std::size_t>(index)].Add(r);
    return GameScore{r.goals[0], r.goals[1]};
  });
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (double d : durations) result.game_seconds += d;
  for (const RestartCounts& r : restarts) {
    result.info.restarts.kickoffs += r.kickoffs;
    result.info.restarts.free_balls += r.free_balls;
    result.info.restarts.penalty_kicks += r.penalty_kicks;
    result.info.restarts.free_kicks += r.free_kicks;
    result.info.restarts.goal_kicks += r.goal_kicks;
  }
  result.stats = ComputeStats(result.games);
  if (!options.record_dir.empty()) {
    for (int i = 0; i < options.games; ++i)
      result.info.logs.push_back(RecordPath(options.record_dir, i, options.games));
  }
  return result;
}

}  // namespace soty::game
