#pragma once
// soty-play serve: soty's simulator behind FIRASim's protocol (docs/serve.md) (included by
// apps/play/main.cpp only).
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

struct ServeArgs {
  soty::serve::ServeOptions o;
  std::vector<std::string> vision{"224.0.0.1:10002"};
  std::string commands = "127.0.0.1:20011";
  std::string field = "vss3v3";
  std::string speed = "1";
  std::string clients = "blue,yellow";
  std::vector<std::string> referee_to{"224.5.23.2:10003"};
  std::string placement = "224.5.23.2:10004";
  double minutes = 5.0;
  int max_columns = 10;
};

inline void AddServe(CLI::App* s, ServeArgs& a) {
  s->add_option("--vision", a.vision,
                "Send Environment datagrams here (repeat for several "
                "unicast receivers)")
      ->type_name("ADDR:PORT")
      ->capture_default_str();
  s->add_option("--commands", a.commands, "Listen for Commands and Replacements here")
      ->type_name("ADDR:PORT")
      ->capture_default_str();
  soty::app::AddFieldFlag(s, &a.field);
  // The numbers' ranges and help: ServeOptions' table (soty/serve/serve.hpp).
  using soty::app::AddEntry;
  AddEntry(s, "--blue", &a.o, "blue_robots");
  AddEntry(s, "--yellow", &a.o, "yellow_robots");
  AddEntry(s, "--rate", &a.o, "frame_rate");
  AddEntry(s, "--duration", &a.o, "duration");
  AddEntry(s, "--max-wheel-speed", &a.o, "max_wheel_speed");
  AddEntry(s, "--position-noise", &a.o, "position_noise");
  s->add_option("--seed", a.o.seed,
                std::string(soty::opt::Find<soty::serve::ServeOptions>("seed")->help))
      ->check(soty::app::NonNegativeInteger())
      ->capture_default_str();
  // The pace (docs/serve.md).
  s->add_option("--speed", a.speed,
                "Game seconds per wall second (10: ten times real time; in [0.01, 10000]), or "
                "max: as fast as the clients keep up (needs --lockstep)")
      ->type_name("FLOAT|max")
      ->check(soty::app::SpeedOrMax())
      ->capture_default_str();
  s->add_flag("--lockstep", a.o.pace.lockstep,
              "Advance one frame only when every --clients team sent its command for the last "
              "frame (or after --lockstep-timeout); the first frame goes out again every 50 ms "
              "until every client answered it, so clients may start in any order");
  s->add_option("--clients", a.clients, "The teams lockstep waits for: blue, yellow or blue,yellow")
      ->capture_default_str();
  soty::app::AddNumber(s, "--lockstep-timeout", &a.o.pace.timeout, soty::opt::Closed(0.001, 60),
                       "s", "Wall time lockstep waits for a client before advancing without it");
  // The built-in referee and the series.
  s->add_flag("--referee", a.o.referee.enabled,
              "Run the league's referee: soty's rules, VSSRef_Command out, VSSRef_Placement in");
  s->add_option("--referee-to", a.referee_to,
                "Send VSSRef_Command datagrams here (repeat for several unicast receivers)")
      ->type_name("ADDR:PORT")
      ->capture_default_str();
  s->add_option("--placement", a.placement, "Listen for VSSRef_Placement replies here")
      ->type_name("ADDR:PORT")
      ->capture_default_str();
  soty::app::AddMinutesFlag(s, &a.minutes, "Minutes of game time per game (--referee)");
  soty::app::AddNumber(s, "--games", &a.o.referee.games, soty::opt::Closed(1, 100000), "",
                       "Games in the series (--referee), then exit");
  soty::app::AddNumber(s, "--placement-time", &a.o.referee.placement_time, soty::opt::Closed(0, 60),
                       "s", "Game time the teams have to answer a foul (twice after a goal)");
  soty::app::AddNumber(s, "--stop-time", &a.o.referee.stop_time, soty::opt::Closed(0, 60), "s",
                       "Game time from STOP to GAME_ON");
  s->add_option("--record", a.o.referee.record_dir,
                "Write each game as a game log in this folder (game-000.h5, ...)")
      ->type_name("DIR");
  s->add_flag("--overwrite", a.o.referee.overwrite, "Replace logs already in --record DIR");
  soty::app::AddColumnsFlag(s, &a.max_columns, "Games shown in the score table");
}

inline int RunServeCommand(ServeArgs& a) {
  a.o.vision.clear();
  for (const std::string& v : a.vision) a.o.vision.push_back(soty::app::Endpoint("--vision", v));
  a.o.commands = soty::app::Endpoint("--commands", a.commands);
  a.o.field = soty::app::Field(a.field);
  std::string why;
  const std::optional<double> speed = soty::serve::ParseSpeed(a.speed, &why);
  if (!speed) throw UsageError(why);
  a.o.pace.speed = *speed;
  const auto clients = soty::serve::ParseClients(a.clients, &why);
  if (!clients) throw UsageError(why);
  a.o.pace.clients = *clients;
  a.o.referee.commands_to.clear();
  for (const std::string& v : a.referee_to)
    a.o.referee.commands_to.push_back(soty::app::Endpoint("--referee-to", v));
  a.o.referee.placement = soty::app::Endpoint("--placement", a.placement);
  a.o.referee.rules.duration = a.minutes * 60.0;
  // Three a side: the goal-area fouls (penalty kick, free kick, goal kick), as in soty's games.
  a.o.referee.rules.fouls = a.o.blue_robots >= 3 && a.o.yellow_robots >= 3;
  a.o.referee.goal_placement_time = 2.0 * a.o.referee.placement_time;
  a.o.referee.seed = a.o.seed;
  soty::app::InstallStopSignals();
  const soty::serve::ServeResult r = soty::serve::RunServe(a.o, &soty::app::g_stop);
  if (!r.games.empty()) {
    std::vector<soty::stats::GameScore> scores;
    for (const soty::serve::ServedGame& g : r.games) scores.push_back({g.blue, g.yellow});
    std::printf("%zu game(s) of %g min served, seed %llu (blue is the first row)\n\n",
                r.games.size(), a.minutes, static_cast<unsigned long long>(a.o.seed));
    std::fputs(soty::stats::FormatScoreTable(scores, a.max_columns, "blue", "yellow").c_str(),
               stdout);
    std::puts("");
    std::fputs(
        soty::stats::FormatStats(soty::stats::ComputeStats(scores), "blue", "yellow").c_str(),
        stdout);
    if (!a.o.referee.record_dir.empty()) std::printf("logs: %s\n", a.o.referee.record_dir.c_str());
  }
  soty::stats::Json games = soty::stats::Json::array();
  for (const soty::serve::ServedGame& g : r.games)
    games.push_back(
        {{"blue", g.blue}, {"yellow", g.yellow}, {"seed", g.seed}, {"frames", g.frames}});
  const soty::stats::Json j = {{"frames", r.frames},
                               {"packets", r.packets},
                               {"malformed", r.malformed},
                               {"unknown_robot", r.unknown_robot},
                               {"replacements", r.replacements},
                               {"lockstep_timeouts", r.lockstep_timeouts},
                               {"repeats", r.repeats},
                               {"game_seconds", r.game_seconds},
                               {"startup_seconds", r.startup_seconds},
                               {"wall_seconds", r.wall_seconds},
                               {"referee_commands", r.referee.commands},
                               {"placements", r.referee.placements},
                               {"robots_placed", r.referee.robots_placed},
                               {"robots_refused", r.referee.robots_refused},
                               {"games", games}};
  std::printf("%s\n", soty::stats::JsonLine(j).c_str());
  return soty::app::kExitOk;
}

// The serve subcommand and its flags, into a.
inline CLI::App* AddServeCommand(CLI::App* app, ServeArgs& a) {
  CLI::App* serve = app->add_subcommand(
      "serve",
      "soty's simulator behind FIRASim's protocol in real time: Environment datagrams out at "
      "60 Hz, wheel-speed Commands and Replacements in (the match host's test peer; "
      "docs/host.md).");
  AddServe(serve, a);
  return serve;
}

}  // namespace soty::play
