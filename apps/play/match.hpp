#pragma once
// soty-play match: tournaments, the score table, a replay (included by apps/play/main.cpp only).
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include "common/app_main.hpp"
#include "common/conditions.hpp"
#include "common/live.hpp"
#include "common/model_flags.hpp"
#include "common/team_flags.hpp"
#include "soty/core/error.hpp"
#include "soty/core/log.hpp"
#include "soty/game/match.hpp"
#include "soty/game/tournament.hpp"
#include "soty/host/host.hpp"
#include "soty/io/files.hpp"
#include "soty/io/gamelog.hpp"
#include "soty/serve/serve.hpp"
#include "soty/stats/json.hpp"
#include "soty/stats/scores.hpp"
#include "soty/team/roles.hpp"
#include "soty/team/zone.hpp"
#include "soty/team/zone_controller.hpp"
#include "soty/view/figures.hpp"
#include "soty/view/live.hpp"
#include "soty/view/render.hpp"
#include "soty/view/team.hpp"
#include "soty/vision/calibration.hpp"

namespace soty::play {

struct MatchArgs {
  soty::app::ModelChoice r_module;  // --model / --teacher
  soty::game::TournamentOptions tournament;
  bool json = false;
  bool view = false;
  std::string render_dir;
  int render_every = 1;
  int replay_game = 1;
  double speed = 1.0;
  double scale = soty::view::ViewOptions{}.pixels_per_metre;
  bool no_trails = false;
  int max_columns = 10;
  std::string zone = "modified";
  std::string opponent_zone = "modified";
  bool no_set_plays = false;
  std::string keys;  // --keys: scripted keys for the live view
};

// Three a side with R's strategy and --view: game `replay_game` played again while the window
// shows it, R's zone controller wrapped so that the operator's key (s) cycles its strategy
// (soty/view/live.hpp). Returns the game's result.
inline soty::game::GameResult PlayLive(const MatchArgs& a, soty::game::GameConfig config,
                                       const soty::view::ViewOptions& view) {
  const soty::game::TournamentOptions& t = a.tournament;
  soty::view::LiveViewOptions lv;
  lv.title =
      "soty-play: game " + std::to_string(a.replay_game) + " (s: R's next strategy, q closes)";
  lv.speed = a.speed;
  lv.view = view;
  if (!a.keys.empty()) lv.keys = soty::view::ReadScriptedKeys(a.keys);
  const soty::team::StrategyBook book = soty::team::LoadStrategyBook(t.team_play, t.team_size);
  const soty::game::TeamControllerFactory inner = config.controllers;
  soty::view::LiveReport report;  // outlives the controller, which the game owns
  bool live = false;
  config.controllers =
      [&](int team,
          const soty::game::GameConfig& g) -> std::unique_ptr<soty::team::TeamController> {
    std::unique_ptr<soty::team::TeamController> c = inner(team, g);
    auto* zone = dynamic_cast<soty::team::ZoneController*>(c.get());
    if (team != 0 || zone == nullptr) return c;
    c.release();
    soty::io::GameLogHeader h;
    h.field = g.world.field;
    for (int side = 0; side < 2; ++side)
      for (int k = 0; k < g.team_size; ++k) {
        h.robot_team.push_back(side);
        h.robot_id.push_back(k);
      }
    auto wrapped = std::make_unique<soty::view::LiveStrategyController>(
        std::unique_ptr<soty::team::ZoneController>(zone), book, h, lv, &report);
    live = true;
    return wrapped;
  };
  config.keep_log = true;
  soty::game::GameResult r = soty::game::RunGame(config);
  if (live)
    soty::LogInfo("live view: game " + std::to_string(a.replay_game) + " played with " +
                  std::to_string(report.switches.size()) + " strategy switch(es), R ends with " +
                  (report.switches.empty() ? t.team_play.strategy : report.switches.back().to) +
                  "; R " + std::to_string(r.goals[0]) + " : " + std::to_string(r.goals[1]) + " O");
  return r;
}

// --view / --render: replays game `replay_game` (the same seed, so the same game) in memory.
inline void Replay(const MatchArgs& a, const std::optional<soty::nn::Model>& model) {
  soty::game::TournamentOptions t = a.tournament;
  t.record_dir.clear();
  soty::game::GameConfig config = soty::game::TournamentGame(t, model, a.replay_game - 1);
  soty::view::ViewOptions view;
  view.trails = !a.no_trails;
  view.pixels_per_metre = a.scale;
  const bool live = a.view && t.team_size > 1 && !t.team_play.strategy.empty();
  config.keep_log = true;
  const soty::game::GameResult r = live ? PlayLive(a, config, view) : soty::game::RunGame(config);
  const soty::io::GameLog& log = *r.log;
  if (!a.render_dir.empty()) {
    const std::int64_t n = soty::view::WriteFramePngs(log, a.render_dir, a.render_every, view);
    soty::LogInfo("wrote " + std::to_string(n) + " frames of game " +
                  std::to_string(a.replay_game) + " to " + a.render_dir);
  }
  if (a.view && !live) {
    soty::view::ShowGame(log, view, a.speed,
                         "soty-play: game " + std::to_string(a.replay_game) + " (q quits)");
  }
}

inline int RunMatch(MatchArgs a) {
  a.tournament.model_path = a.r_module.model;
  if (a.r_module.teacher) {
    // The teacher allows for the camera's noise as R's agent does (rules::NoiseMargin).
    a.tournament.make_policy = [noise = a.tournament.position_noise](
                                   const soty::FieldGeometry& field, soty::Side home_side) {
      return soty::app::TeacherPolicy(field, home_side, noise);
    };
    a.tournament.policy_name = soty::app::kTeacherPolicyName;
  }
  a.tournament.team_play.zone = *soty::team::ZoneFromName(a.zone);
  a.tournament.team_play.opponent_zone = *soty::team::ZoneFromName(a.opponent_zone);
  a.tournament.team_play.set_plays = !a.no_set_plays;
  std::string why;
  if (!a.tournament.IsValid(&why)) throw UsageError(why);
  if (a.replay_game > a.tournament.games) throw UsageError("--replay-game must be in [1, --games]");
  if (!a.keys.empty() &&
      !(a.view && a.tournament.team_size > 1 && !a.tournament.team_play.strategy.empty()))
    throw UsageError(
        "--keys drives the live view of three a side: it needs --view, --team-size 3 "
        "and --strategy");
  // Fail before playing anything when the window cannot open or an output cannot be written.
  if (a.view && !soty::view::HaveDisplay())
    throw soty::UnavailableError(
        "--view needs a display ($DISPLAY is not set); use --render DIR "
        "to write the frames as PNG instead");
  if (!a.render_dir.empty()) soty::io::CheckOutputFolder(a.render_dir, "--render");
  if (!a.tournament.record_dir.empty())
    soty::io::CheckOutputFolder(a.tournament.record_dir, "--record");

  const soty::game::TournamentResult r = soty::game::RunTournament(a.tournament);
  const double speedup = r.wall_seconds > 0 ? r.game_seconds / r.wall_seconds : 0.0;
  char timing[160];
  std::snprintf(timing, sizeof timing,
                "played %d games (%.0f s of game time) in %.2f s on %d thread(s): %.0fx real time",
                r.stats.games, r.game_seconds, r.wall_seconds, a.tournament.threads, speedup);
  soty::LogInfo(timing);

  if (a.json) {
    std::puts(soty::game::TournamentJson(r.games, r.stats, r.info, r.team_games).c_str());
  } else {
    const std::string r_desc = !a.tournament.model_path.empty()
                                   ? "the ASM with intervention (" + a.tournament.model_path + ")"
                               : a.tournament.make_policy
                                   ? "the ASM with the teacher's rules as intervention module"
                                   : "the ASM without intervention";
    const std::string o_desc = a.tournament.solo
                                   ? "absent (R plays solo; O's row counts goals into R's own net)"
                                   : "the ASM without intervention";
    std::printf("R: %s\nO: %s\n%d game(s) of %g min, seed %llu\n\n", r_desc.c_str(), o_desc.c_str(),
                r.stats.games, a.tournament.minutes,
                static_cast<unsigned long long>(a.tournament.seed));
    std::fputs(soty::stats::FormatScoreTable(r.games, a.max_columns).c_str(), stdout);
    std::puts("");
    std::fputs(soty::stats::FormatStats(r.stats).c_str(), stdout);
    if (!r.team_games.empty()) {
      const auto& tp = a.tournament.team_play;
      auto who = [&](const std::string& strategy, soty::team::Zone zone) {
        return strategy.empty() ? std::string("independent ASMs")
                                : strategy + ", " + std::string(soty::team::ZoneName(zone)) +
                                      " zone" + (tp.set_plays ? ", set plays" : "");
      };
      std::printf("\n%d a side: R %s; O %s\n", a.tournament.team_size,
                  who(tp.strategy, tp.zone).c_str(),
                  who(tp.opponent_strategy, tp.opponent_zone).c_str());
      std::fputs(
          soty::game::FormatTeamSummary(soty::game::SummariseTeamGames(r.team_games)).c_str(),
          stdout);
    }
    if (r.info.team_size != 1) {
      const soty::game::RestartCounts& k = r.info.restarts;
      std::printf(
          "%d a side; restarts: %lld kick-offs, %lld free balls, %lld penalty kicks, "
          "%lld free kicks, %lld goal kicks\n",
          r.info.team_size, k.kickoffs, k.free_balls, k.penalty_kicks, k.free_kicks, k.goal_kicks);
    }
    if (!r.info.logs.empty()) std::printf("logs: %s\n", a.tournament.record_dir.c_str());
  }
  std::fflush(stdout);

  if (a.view || !a.render_dir.empty()) {
    std::optional<soty::nn::Model> model;
    if (!a.tournament.model_path.empty())
      model = soty::game::LoadInterventionModel(a.tournament.model_path);
    Replay(a, model);
  }
  return soty::app::kExitOk;
}

// The match subcommand and its flags, into m.
inline CLI::App* AddMatch(CLI::App* app, MatchArgs& m) {
  CLI::App* match = app->add_subcommand(
      "match",
      "Play N games of R against O (or R alone with --solo); print the score table laid out "
      "like the paper's Table 1, wins/draws/losses, goals, and the mean goal difference with "
      "its 95% confidence interval (Student t).");
  soty::app::AddModelFlags(match, &m.r_module,
                           "Intervention model (MODEL.h5) for R; without it R is the ASM without "
                           "intervention too",
                           "R's intervention module plays the rule-based teacher's rules live "
                           "(docs/teacher.md) instead of a model: what a model trained on its "
                           "labels imitates");
  soty::app::AddNumber(match, "--games", &m.tournament.games, soty::opt::Closed(1, 1000000), "",
                       "Number of games");
  soty::app::AddMinutesFlag(match, &m.tournament.minutes, "Minutes of game time per game",
                            soty::opt::OpenLo(0, 120));
  match
      ->add_option("--seed", m.tournament.seed,
                   "Tournament seed; game i plays with a seed derived from it and i")
      ->check(soty::app::NonNegativeInteger())
      ->capture_default_str();
  soty::app::AddNumber(match, "--threads", &m.tournament.threads, soty::opt::Closed(1, 256), "",
                       "Games played in parallel (results do not depend on it)");
  match->add_option("--record", m.tournament.record_dir, "Write each game's log as DIR/game-NNN.h5")
      ->type_name("DIR");
  match->add_flag("--overwrite", m.tournament.overwrite, "Replace logs already in --record DIR");
  soty::app::AddFieldFlag(match, &m.tournament.field);
  soty::app::AddCameraNoiseFlags(match, &m.tournament.position_noise, &m.tournament.heading_noise,
                                 "Camera noise (what makes games differ), std dev of observed");
  soty::app::AddConditionFlags(match, &m.tournament.conditions);
  match->add_flag("--solo", m.tournament.solo,
                  "R plays with no opponent (the paper: 3 to 5 goals in 5 minutes)");
  soty::app::AddTeamSizeFlag(match, &m.tournament.team_size,
                             "Robots a team: 1 (one on one) or 3 (three a side with the "
                             "goal-area fouls; docs/team.md; without --strategy each robot its "
                             "own ASM)");
  soty::app::AddNumber(match, "--opponent-speed", &m.tournament.opponent_speed,
                       soty::opt::Closed(0.1, 3), "m/s",
                       "O's top speed (a fast team ~0.8, a slow one ~0.4; default R's 0.6)");
  soty::team::TeamPlayOptions& tp = m.tournament.team_play;
  match->add_option("--strategy", tp.strategy,
                    "With --team-size 3: R's strategy (3-0-0, 1-1-1, 0-2-1); without it R's "
                    "robots each play their own ASM (the independent baseline)");
  match->add_option("--opponent-strategy", tp.opponent_strategy,
                    "With --team-size 3: O's strategy; without it the independent baseline");
  match->add_option("--zone", m.zone, "R's zone defense: plain or modified")
      ->check(CLI::IsMember({"plain", "modified"}))
      ->capture_default_str();
  match->add_option("--opponent-zone", m.opponent_zone, "O's zone defense: plain or modified")
      ->check(CLI::IsMember({"plain", "modified"}))
      ->capture_default_str();
  soty::app::AddTeamFileFlags(match, &tp, &m.no_set_plays, "Teams with a strategy play");
  match->add_flag("--json", m.json,
                  "Print one JSON object (games, wins/draws/losses, mean_goal_difference, ci95, "
                  "model, seed) instead of the table");
  soty::app::AddColumnsFlag(match, &m.max_columns,
                            "Games shown in the score table before '...' and the total");
  match->add_flag("--view", m.view,
                  "After the tournament, show game --replay-game in a window at real time "
                  "(needs a display; space pauses, q quits)");
  match
      ->add_option("--render", m.render_dir,
                   "After the tournament, write the frames of game --replay-game as PNG to DIR "
                   "(no display needed)")
      ->type_name("DIR");
  soty::app::AddNumber(match, "--render-every", &m.render_every, soty::opt::Closed(1, 1000000), "",
                       "Write every k-th frame with --render");
  soty::app::AddNumber(match, "--replay-game", &m.replay_game, soty::opt::Closed(1, 1000000), "",
                       "Game (1-based, at most --games) shown by --view / --render");
  soty::app::AddNumber(match, "--speed", &m.speed, soty::opt::OpenLo(0, 100), "",
                       "Replay speed of --view (1 = real time)");
  soty::app::AddNumber(match, "--scale", &m.scale, soty::opt::Closed(100, 3000), "px/m",
                       "Pixels per metre of --view / --render frames");
  match->add_flag("--no-trails", m.no_trails, "Draw no trails in --view / --render frames");
  match
      ->add_option("--keys", m.keys,
                   "With --view --team-size 3 --strategy: scripted keys, one `FRAME KEY` a line "
                   "(s at a frame switches R's strategy then), besides the window's")
      ->type_name("FILE");
  return match;
}

}  // namespace soty::play
