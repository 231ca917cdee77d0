#include "soty/game/tournament.hpp"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <mutex>

#include "soty/core/error.hpp"
#include "soty/rules/outputs.hpp"
#include "soty/core/hash.hpp"
#include "soty/core/log.hpp"
#include "soty/core/parallel.hpp"
#include "soty/features/situation.hpp"
#include "soty/io/model_file.hpp"
#include "soty/stats/json.hpp"

namespace soty::game {

std::string TournamentJson(std::span<const GameScore> games, const TournamentStats& stats,
                           const TournamentInfo& info) {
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
  if (info.team_size != 1) {
    j["team_size"] = info.team_size;
    const RestartCounts& r = info.restarts;
    j["restarts"] = {{"kickoff", r.kickoffs},         {"free_ball", r.free_balls},
                     {"penalty_kick", r.penalty_kicks}, {"free_kick", r.free_kicks},
                     {"goal_kick", r.goal_kicks}};
  }
  return stats::JsonLine(j);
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
  if (num_games < 1) return fail("--games must be at least 1");
  if (threads < 1) return fail("--threads must be at least 1");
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
  if (games < 1) return fail("--games must be at least 1 (got " + std::to_string(games) + ")");
  if (!(std::isfinite(minutes) && minutes > 0.0 && minutes <= 120.0))
    return fail("--minutes must be in (0, 120]");
  if (threads < 1 || threads > 256)
    return fail("--threads must be in [1, 256] (got " + std::to_string(threads) + ")");
  if (!FieldGeometry::FromName(field))
    return fail("--field must be mirosot96 or vss3v3 (got '" + field + "')");
  if (make_policy && !model_path.empty()) return fail("--model and --teacher exclude each other");
  if (team_size != 1 && team_size != 3)
    return fail("--team-size must be 1 or 3 (got " + std::to_string(team_size) + ")");
  if (team_size != 1 && solo) return fail("--solo plays one robot: not with --team-size 3");
  if (const std::string p = sim::CameraNoiseProblem(position_noise, heading_noise); !p.empty())
    return fail(p);
  if (!conditions.IsValid(why)) return false;
  if (!conditions.preset.empty() && field != "mirosot96")
    return fail("--preset " + conditions.preset + " plays on mirosot96, not --field " + field);
  return true;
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
  if (!field) throw UsageError("--field must be mirosot96 or vss3v3 (got '" + options.field + "')");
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
  if (options.team_size != 1) {
    c.SetTeamSize(options.team_size);
    c.controllers = options.controllers;
    c.controller_name = options.controller_name;
  }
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
  result.info.team_size = options.team_size;
  std::vector<double> durations(options.games, 0.0);
  std::vector<RestartCounts> restarts(static_cast<std::size_t>(options.games));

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
