// soty-play: tournaments of simulated one-on-one games (R, the ASM with the intervention
// module, against O, the ASM without it), their statistics and the paper's Table 1; a replay
// of one game in a window or as PNG frames; the paper's Figs. 22 and 23 from a game log; the
// match host (`host`) and its test peer (`serve`), docs/host.md.
// Flags -> options structs -> lib game / lib view / lib host. See docs/play.md.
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
#include "soty/serve/serve.hpp"
#include "soty/io/files.hpp"
#include "soty/io/gamelog.hpp"
#include "soty/stats/json.hpp"
#include "soty/stats/scores.hpp"
#include "soty/view/figures.hpp"
#include "soty/view/live.hpp"
#include "soty/view/render.hpp"
#include "soty/view/team.hpp"
#include "soty/team/roles.hpp"
#include "soty/team/zone.hpp"
#include "soty/team/zone_controller.hpp"
#include "soty/vision/calibration.hpp"

namespace {

using soty::UsageError;

struct MatchArgs {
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
soty::game::GameResult PlayLive(const MatchArgs& a, soty::game::GameConfig config,
                                const soty::view::ViewOptions& view) {
  const soty::game::TournamentOptions& t = a.tournament;
  soty::view::LiveViewOptions lv;
  lv.title = "soty-play: game " + std::to_string(a.replay_game) + " (s: R's next strategy, q closes)";
  lv.speed = a.speed;
  lv.view = view;
  if (!a.keys.empty()) lv.keys = soty::view::ReadScriptedKeys(a.keys);
  const soty::team::StrategyBook book = soty::team::LoadStrategyBook(t.team_play, t.team_size);
  const soty::game::TeamControllerFactory inner = config.controllers;
  soty::view::LiveReport report;  // outlives the controller, which the game owns
  bool live = false;
  config.controllers = [&](int team, const soty::game::GameConfig& g)
      -> std::unique_ptr<soty::team::TeamController> {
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
void Replay(const MatchArgs& a, const std::optional<soty::nn::Model>& model) {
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

int RunMatch(MatchArgs a) {
  a.tournament.team_play.zone = *soty::team::ZoneFromName(a.zone);
  a.tournament.team_play.opponent_zone = *soty::team::ZoneFromName(a.opponent_zone);
  a.tournament.team_play.set_plays = !a.no_set_plays;
  std::string why;
  if (!a.tournament.IsValid(&why)) throw UsageError(why);
  if (a.replay_game > a.tournament.games)
    throw UsageError("--replay-game must be in [1, --games]");
  if (!a.keys.empty() && !(a.view && a.tournament.team_size > 1 &&
                           !a.tournament.team_play.strategy.empty()))
    throw UsageError("--keys drives the live view of three a side: it needs --view, --team-size 3 "
                     "and --strategy");
  // Fail before playing anything when the window cannot open or an output cannot be written.
  if (a.view && !soty::view::HaveDisplay())
    throw soty::UnavailableError("--view needs a display ($DISPLAY is not set); use --render DIR "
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
    const std::string r_desc =
        !a.tournament.model_path.empty()
            ? "the ASM with intervention (" + a.tournament.model_path + ")"
        : a.tournament.make_policy ? "the ASM with the teacher's rules as intervention module"
                                   : "the ASM without intervention";
    const std::string o_desc = a.tournament.solo
                                   ? "absent (R plays solo; O's row counts goals into R's own net)"
                                   : "the ASM without intervention";
    std::printf("R: %s\nO: %s\n%d game(s) of %g min, seed %llu\n\n", r_desc.c_str(),
                o_desc.c_str(), r.stats.games, a.tournament.minutes,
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
      std::printf("\n%d a side: R %s; O %s\n", a.tournament.team_size, who(tp.strategy, tp.zone).c_str(),
                  who(tp.opponent_strategy, tp.opponent_zone).c_str());
      std::fputs(soty::game::FormatTeamSummary(soty::game::SummariseTeamGames(r.team_games)).c_str(),
                 stdout);
    }
    if (r.info.team_size != 1) {
      const soty::game::RestartCounts& k = r.info.restarts;
      std::printf("%d a side; restarts: %lld kick-offs, %lld free balls, %lld penalty kicks, "
                  "%lld free kicks, %lld goal kicks\n",
                  r.info.team_size, k.kickoffs, k.free_balls, k.penalty_kicks, k.free_kicks,
                  k.goal_kicks);
    }
    if (!r.info.logs.empty())
      std::printf("logs: %s\n", a.tournament.record_dir.c_str());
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

struct FiguresArgs {
  std::string log;
  std::string out_dir = ".";
  std::string prefix;
  bool overwrite = false;
  std::optional<double> to;
  soty::view::FigureOptions options;
};

int RunFigures(FiguresArgs a) {
  a.options.to = a.to;
  std::string why;
  if (!a.options.IsValid(&why)) throw UsageError(why);
  const std::string prefix =
      a.prefix.empty() ? std::filesystem::path(a.log).stem().string() : a.prefix;
  const soty::view::FigurePaths out = soty::view::FigurePathsFor(a.out_dir, prefix);
  const std::string inputs[] = {a.log};
  soty::io::CheckOutputFile(out.tracks, "--out-dir", inputs, a.overwrite, /*create_folder=*/true);
  soty::io::CheckOutputFile(out.actions, "--out-dir", inputs, a.overwrite, /*create_folder=*/true);
  const soty::io::GameLog log = soty::io::ReadGameLog(a.log);
  soty::io::RequireFrames(log, a.log);
  const soty::view::FigurePaths p = soty::view::WriteFigures(log, a.options, a.out_dir, prefix);
  std::printf("wrote %s\nwrote %s\n", p.tracks.c_str(), p.actions.c_str());
  return soty::app::kExitOk;
}

// soty-play areas: the team strategies' areas (docs/team.md).
struct AreasArgs {
  std::string out_dir = ".";
  std::string field = "mirosot96";
  std::string strategies;  // "" = the built-in models/strategies/strategies.json
  double scale = 600.0;
  bool overwrite = false;
};

int RunAreas(const AreasArgs& a) {
  const auto field = soty::FieldGeometry::FromName(a.field);
  if (!field) throw UsageError("--field: unknown preset " + a.field);
  const soty::team::StrategyBook book = a.strategies.empty()
                                            ? soty::team::BuiltinStrategies()
                                            : soty::team::ReadStrategies(a.strategies);
  // Every picture is checked before the first is drawn: an existing one refuses the run
  // (exit 2, naming it) unless --overwrite, as `figures`.
  std::vector<std::string> inputs;
  if (!a.strategies.empty()) inputs.push_back(a.strategies);
  for (const soty::team::Strategy& s : book.strategies)
    soty::io::CheckOutputFile(
        (std::filesystem::path(a.out_dir) / ("areas-" + s.name + ".png")).string(), "--out-dir",
        inputs, a.overwrite, /*create_folder=*/true);
  for (const std::string& p : soty::view::WriteAreasFigures(*field, book, a.out_dir, a.scale)) {
    std::printf("wrote %s\n", p.c_str());
  }
  return soty::app::kExitOk;
}

struct HostArgs {
  soty::host::HostOptions o;
  std::string vision = "224.0.0.1:10002";
  std::string commands = "127.0.0.1:20011";
  bool no_commands = false;
  std::string team;
  std::string defend;
  soty::app::ModelChoice r_module;  // --model / --teacher
  std::string referee, referee_out, rf_udp;
  std::string placement = "224.5.23.2:10004";
  std::string field = "vss3v3";
  double minutes = 5.0;
  std::string zone = "modified";
  bool no_set_plays = false;
  std::string operator_port;
  CLI::App* app = nullptr;
};

void AddHost(CLI::App* h, HostArgs& a) {
  a.app = h;
  h->add_option("--vision", a.vision, "Where FIRASim's Environment datagrams arrive (multicast "
                                      "group or unicast address)")
      ->type_name("ADDR:PORT")->capture_default_str();
  h->add_option("--camera", a.o.camera, "An overhead camera's index as the vision instead (the "
                                        "paper's vision-based scheme; docs/vision.md)")
      ->type_name("N")->check(soty::app::InRange(soty::opt::Closed(0, 255), true))
      ->excludes("--vision");
  h->add_option("--video", a.o.video, "A video file as a stand-in camera, paced at its frame "
                                      "rate; the host stops at its end")
      ->type_name("VIDEO")->excludes("--vision")->excludes("--camera");
  h->add_option("--calibration", a.o.calibration, "The camera's CAL.yaml (soty-record "
                                                  "calibrate); its field is the default --field")
      ->type_name("CAL.yaml");
  h->add_option("--commands", a.commands, "Where wheel-speed Commands and Replacements go")
      ->type_name("ADDR:PORT")->capture_default_str();
  h->add_flag("--no-commands", a.no_commands,
              "Send no FIRASim Commands (robots on --rf / --rf-udp only)");
  h->add_option("--team", a.team, "R's team colour")
      ->required()->check(CLI::IsMember({"blue", "yellow"}));
  h->add_option("--defend", a.defend, "The goal R defends: -x or +x")->required();
  h->add_option("--robot", a.o.robot, "R's robot id in its team")
      ->check(soty::app::NonNegativeInteger())->capture_default_str();
  h->add_option("--opponent", a.o.opponent,
                "O's robot id in the other team (absent from vision: R plays solo)")
      ->check(soty::app::NonNegativeInteger())->capture_default_str();
  soty::app::AddModelFlags(h, &a.r_module,
                           "R's intervention model; without it (and --teacher) R is the ASM "
                           "without intervention",
                           "R's intervention module plays the teacher's rules live");
  h->add_option("--referee", a.referee, "Listen for VSSReferee commands here (VSSReferee: "
                                        "224.5.23.2:10003); play only on GAME_ON")
      ->type_name("ADDR:PORT");
  h->add_option("--placement", a.placement, "Where placements answering the referee's fouls go")
      ->type_name("ADDR:PORT")->capture_default_str();
  h->add_flag("--self-referee", a.o.self_referee,
              "Apply soty's referee to live vision (goals, kick-offs, free balls, the clock) and "
              "place ball and robots with Replacement packets")
      ->excludes("--referee");
  h->add_option("--referee-out", a.referee_out, "With --self-referee: publish its decisions as "
                                                "VSSRef_Command datagrams here (for the other "
                                                "team's host, run with --referee)")
      ->type_name("ADDR:PORT");
  soty::app::AddMinutesFlag(h, &a.minutes, "With --self-referee: the game's length");
  h->add_option("--seed", a.o.referee_def.seed, "With --self-referee: seeds its placement jitter")
      ->check(soty::app::NonNegativeInteger())->capture_default_str();
  h->add_option("--rf", a.o.rf_device, "Serial device for the 3-byte command frames (robots "
                                       "running the firmware on board; docs/formats.md)")
      ->type_name("DEVICE");
  soty::app::AddNumber(h, "--baud", &a.o.baud, soty::opt::Closed(50, 4000000), "bit/s",
                       "Serial speed (8N1)");
  h->add_option("--rf-udp", a.rf_udp, "Send the same frames as UDP datagrams (a radio bridge)")
      ->type_name("ADDR:PORT");
  h->add_option("--record", a.o.record_path,
                "Write the live game log (source udp; video with a camera)")
      ->type_name("GAME.h5");
  h->add_flag("--overwrite", a.o.overwrite, "Replace an existing --record or --stats-json file");
  soty::app::AddDurationFlag(h, &a.o.duration,
                             "Seconds of wall time to run (0: until SIGINT / SIGTERM, or the "
                             "self-referee's game ends)");
  soty::app::AddNumber(h, "--stale-ms", &a.o.stale_ms, soty::opt::OpenLo(0, 10000), "ms",
                       "Time without vision before R is stopped");
  soty::app::AddNumber(h, "--latency-ms", &a.o.latency_ms, soty::opt::Closed(0, 500), "ms",
                       "Predict positions this far forward (loop and link delay)");
  soty::app::AddNumber(h, "--late-ms", &a.o.late_ms, soty::opt::OpenLo(0, 1000), "ms",
                       "A frame slower than this receive-to-send is late");
  h->add_option("--stats-json", a.o.stats_json, "Write latency and counters as JSON here")
      ->type_name("FILE");
  soty::app::AddFieldFlag(h, &a.field);
  soty::app::AddNumber(h, "--max-speed", &a.o.max_speed, soty::opt::OpenLo(0, 5), "m/s",
                       "R's wheel speed at velocity level 7");
  soty::app::AddWheelRadiusFlag(h, &a.o.wheel_radius);
  h->add_option("--wheel-track", a.o.wheel_track,
                "Between the wheels (m; default: the --field preset's)")
      ->check(soty::app::InRange(soty::opt::Open(0, 1)));
  soty::app::AddTeamSizeFlag(h, &a.o.team_size,
                             "Robots the host plays: 1 (R, --robot) or 3 (ids 0..2 of --team, a "
                             "team controller; docs/host.md)");
  soty::team::TeamPlayOptions& tp = a.o.team_play;
  h->add_option("--strategy", tp.strategy,
                "With --team-size 3: the team's strategy (3-0-0, 1-1-1, 0-2-1); without it "
                "each robot its own ASM");
  h->add_option("--zone", a.zone, "With --strategy: the zone defense, plain or modified")
      ->check(CLI::IsMember({"plain", "modified"}))->capture_default_str();
  soty::app::AddTeamFileFlags(h, &tp, &a.no_set_plays, "The team plays");
  h->add_option("--operator", a.operator_port,
                "Listen for the operator's commands here (`strategy 0-2-1`, `zone plain`; one "
                "a datagram)")
      ->type_name("ADDR:PORT");
}

int RunHostCommand(HostArgs& a) {
  using soty::app::Endpoint;
  soty::host::HostOptions& o = a.o;
  o.vision = Endpoint("--vision", a.vision);
  // With a camera there is no simulator: FIRASim Commands only when --commands is given.
  const bool commands_given = a.app->count("--commands") > 0;
  if (a.no_commands || (o.UsesCamera() && !commands_given)) o.commands.reset();
  else o.commands = Endpoint("--commands", a.commands);
  o.yellow = a.team == "yellow";
  o.defend = soty::app::DefendSide(a.defend);
  // The robots' and ball's sizes and the drive follow the field's preset; --wheel-track
  // overrides the preset's track.
  const double wheel_track = o.wheel_track;
  if (o.UsesCamera() && !o.calibration.empty() && a.app->count("--field") == 0)
    o.UsePreset(soty::vision::ReadCalibration(o.calibration).field);
  else
    o.UsePreset(soty::app::Field(a.field));
  if (a.app->count("--wheel-track") > 0) o.wheel_track = wheel_track;
  o.team_play.zone = *soty::team::ZoneFromName(a.zone);
  o.team_play.set_plays = !a.no_set_plays;
  if (a.o.team_size == 1 && (!o.team_play.strategy.empty() || a.app->count("--zone") > 0 ||
                             a.no_set_plays || !o.team_play.set_plays_path.empty() ||
                             !o.team_play.strategies_path.empty()))
    throw UsageError("--strategy, --zone, --set-plays, --no-set-plays and --strategies need "
                     "--team-size 3");
  if (!a.operator_port.empty()) o.operator_port = Endpoint("--operator", a.operator_port);
  if (!a.referee.empty()) o.referee = Endpoint("--referee", a.referee);
  if (!a.referee_out.empty()) o.referee_out = Endpoint("--referee-out", a.referee_out);
  o.placement = Endpoint("--placement", a.placement);
  if (!a.rf_udp.empty()) o.rf_udp = Endpoint("--rf-udp", a.rf_udp);
  o.referee_def.duration = a.minutes * 60.0;
  if (!a.r_module.model.empty()) {
    o.model = soty::game::LoadInterventionModel(a.r_module.model);
    o.model_path = a.r_module.model;
  }
  if (a.r_module.teacher) {
    o.policy = soty::app::TeacherPolicy(o.field, o.defend);
    o.policy_name = soty::app::kTeacherPolicyName;
  }
  soty::app::InstallStopSignals();
  const soty::host::HostResult r = soty::host::RunHost(o, &soty::app::g_stop);
  std::printf("%s\n", soty::host::HostStatsJson(r).c_str());
  return soty::app::kExitOk;
}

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

void AddServe(CLI::App* s, ServeArgs& a) {
  s->add_option("--vision", a.vision, "Send Environment datagrams here (repeat for several "
                                      "unicast receivers)")
      ->type_name("ADDR:PORT")->capture_default_str();
  s->add_option("--commands", a.commands, "Listen for Commands and Replacements here")
      ->type_name("ADDR:PORT")->capture_default_str();
  soty::app::AddFieldFlag(s, &a.field);
  soty::app::AddNumber(s, "--blue", &a.o.blue_robots, soty::opt::Closed(0, 3), "",
                       "Robots of the blue team (ids 0..N-1)");
  soty::app::AddNumber(s, "--yellow", &a.o.yellow_robots, soty::opt::Closed(0, 3), "",
                       "Robots of the yellow team");
  soty::app::AddNumber(s, "--rate", &a.o.frame_rate, soty::opt::Closed(1, 1000), "Hz",
                       "Environment datagrams per second");
  soty::app::AddDurationFlag(s, &a.o.duration, "Seconds of wall time (0: until SIGINT / SIGTERM)");
  soty::app::AddNumber(s, "--max-wheel-speed", &a.o.max_wheel_speed, soty::opt::Closed(0, 5),
                       "m/s", "Each wheel's command limit (0: the field preset's robot)");
  soty::app::AddNumber(s, "--position-noise", &a.o.position_noise, soty::opt::Closed(0, 0.05),
                       "m", "Std dev of reported positions");
  s->add_option("--seed", a.o.seed,
                "Seeds the noise and the games of the built-in referee (game i: seed + i)")
      ->check(soty::app::NonNegativeInteger())->capture_default_str();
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
      ->type_name("ADDR:PORT")->capture_default_str();
  s->add_option("--placement", a.placement, "Listen for VSSRef_Placement replies here")
      ->type_name("ADDR:PORT")->capture_default_str();
  soty::app::AddMinutesFlag(s, &a.minutes, "Minutes of game time per game (--referee)");
  soty::app::AddNumber(s, "--games", &a.o.referee.games, soty::opt::Closed(1, 100000), "",
                       "Games in the series (--referee), then exit");
  soty::app::AddNumber(s, "--placement-time", &a.o.referee.placement_time,
                       soty::opt::Closed(0, 60), "s",
                       "Game time the teams have to answer a foul (twice after a goal)");
  soty::app::AddNumber(s, "--stop-time", &a.o.referee.stop_time, soty::opt::Closed(0, 60), "s",
                       "Game time from STOP to GAME_ON");
  s->add_option("--record", a.o.referee.record_dir,
                "Write each game as a game log in this folder (game-000.h5, ...)")
      ->type_name("DIR");
  s->add_flag("--overwrite", a.o.referee.overwrite, "Replace logs already in --record DIR");
  soty::app::AddColumnsFlag(s, &a.max_columns, "Games shown in the score table");
}

int RunServeCommand(ServeArgs& a) {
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
    games.push_back({{"blue", g.blue}, {"yellow", g.yellow}, {"seed", g.seed}, {"frames", g.frames}});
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "soty-play: simulated one-on-one MiroSot tournaments of R (the ASM with the intervention "
      "module) against O (the ASM without it), with the paper's Table 1 and statistics; the "
      "paper's Figs. 22 and 23 from a game log."};
  app.require_subcommand(1);
  app.fallthrough();  // -q / -v may come after the subcommand too

  MatchArgs m;
  CLI::App* match = app.add_subcommand(
      "match",
      "Play N games of R against O (or R alone with --solo); print the score table laid out "
      "like the paper's Table 1, wins/draws/losses, goals, and the mean goal difference with "
      "its 95% confidence interval (Student t).");
  soty::app::ModelChoice r_module;
  soty::app::AddModelFlags(match, &r_module,
                           "Intervention model (MODEL.h5) for R; without it R is the ASM without "
                           "intervention too",
                           "R's intervention module plays the rule-based teacher's rules live "
                           "(docs/teacher.md) instead of a model: what a model trained on its "
                           "labels imitates");
  soty::app::AddNumber(match, "--games", &m.tournament.games, soty::opt::Closed(1, 1000000), "",
                       "Number of games");
  soty::app::AddMinutesFlag(match, &m.tournament.minutes, "Minutes of game time per game",
                            soty::opt::OpenLo(0, 120));
  match->add_option("--seed", m.tournament.seed,
                    "Tournament seed; game i plays with a seed derived from it and i")
      ->check(soty::app::NonNegativeInteger())
      ->capture_default_str();
  soty::app::AddNumber(match, "--threads", &m.tournament.threads, soty::opt::Closed(1, 256), "",
                       "Games played in parallel (results do not depend on it)");
  match->add_option("--record", m.tournament.record_dir,
                    "Write each game's log as DIR/game-NNN.h5")
      ->type_name("DIR");
  match->add_flag("--overwrite", m.tournament.overwrite, "Replace logs already in --record DIR");
  soty::app::AddFieldFlag(match, &m.tournament.field);
  soty::app::AddCameraNoiseFlags(match, &m.tournament.position_noise,
                                 &m.tournament.heading_noise,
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
  match->add_option("--render", m.render_dir,
                    "After the tournament, write the frames of game --replay-game as PNG to DIR "
                    "(no display needed)")
      ->type_name("DIR");
  soty::app::AddNumber(match, "--render-every", &m.render_every, soty::opt::Closed(1, 1000000),
                       "", "Write every k-th frame with --render");
  soty::app::AddNumber(match, "--replay-game", &m.replay_game, soty::opt::Closed(1, 1000000), "",
                       "Game (1-based, at most --games) shown by --view / --render");
  soty::app::AddNumber(match, "--speed", &m.speed, soty::opt::OpenLo(0, 100), "",
                       "Replay speed of --view (1 = real time)");
  soty::app::AddNumber(match, "--scale", &m.scale, soty::opt::Closed(100, 3000), "px/m",
                       "Pixels per metre of --view / --render frames");
  match->add_flag("--no-trails", m.no_trails, "Draw no trails in --view / --render frames");
  match->add_option("--keys", m.keys,
                    "With --view --team-size 3 --strategy: scripted keys, one `FRAME KEY` a line "
                    "(s at a frame switches R's strategy then), besides the window's")
      ->type_name("FILE");

  FiguresArgs f;
  CLI::App* figures = app.add_subcommand(
      "figures",
      "Draw the paper's Fig. 22 (tracks of ball and robots with time marks) and Fig. 23 (each "
      "robot's selected action over time) from a game log, as PNG.");
  figures->add_option("log", f.log, "Game log (GAME.h5)")->required()->type_name("GAME.h5");
  soty::app::AddNumber(figures, "--from", &f.options.from, soty::opt::Closed(0, 86400), "s",
                       "Start of the interval, seconds of game time");
  soty::app::AddNumber(figures, "--to", &f.to, soty::opt::OpenLo(0, 86400), "s",
                       "End of the interval, after --from (default: the log's end)");
  figures->add_option("--out-dir", f.out_dir, "Folder for the PNGs")
      ->type_name("DIR")
      ->capture_default_str();
  figures->add_flag("--overwrite", f.overwrite, "Replace existing figure files");
  figures->add_option("--prefix", f.prefix,
                      "File name prefix (default: the log's file name without .h5)");
  soty::app::AddNumber(figures, "--mark-every", &f.options.mark_period,
                       soty::opt::OpenLo(0, 3600), "s", "Time between marks along the tracks");
  soty::app::AddNumber(figures, "--scale", &f.options.pixels_per_metre,
                       soty::opt::Closed(50, 5000), "px/m", "Fig. 22 scale");
  soty::app::AddNumber(figures, "--plot-width", &f.options.plot_width,
                       soty::opt::Closed(400, 10000), "px", "Fig. 23 width");

  AreasArgs areas_args;
  CLI::App* areas = app.add_subcommand(
      "areas",
      "Draw each team strategy's areas and home spots (3-0-0, 1-1-1, 0-2-1; docs/team.md) as "
      "OUT_DIR/areas-NAME.png.");
  areas->add_option("--out-dir", areas_args.out_dir, "Folder for the PNGs")
      ->type_name("DIR")
      ->capture_default_str();
  soty::app::AddFieldFlag(areas, &areas_args.field);
  areas->add_option("--strategies", areas_args.strategies,
                    "A strategies file (default: the built-in models/strategies/strategies.json)")
      ->type_name("FILE");
  soty::app::AddNumber(areas, "--scale", &areas_args.scale, soty::opt::Closed(50, 5000), "px/m",
                       "Pixels per metre");
  areas->add_flag("--overwrite", areas_args.overwrite, "Replace existing areas-NAME.png files");

  HostArgs host_args;
  CLI::App* host = app.add_subcommand(
      "host",
      "The match host: play R live against a FIRASim-protocol simulator (FIRASim, or `soty-play "
      "serve`) or real robots. Each vision datagram: decode, R's ASM, the command out (FIRASim "
      "wheel speeds via the host-side firmware, serial frames, UDP frames), the frame logged. "
      "With --camera N or --video FILE and --calibration CAL.yaml the vision is an overhead "
      "camera instead (the paper's scheme, camera to commands on one machine). "
      "Stops R when vision goes stale; SIGINT / SIGTERM stop R and close the log. Prints the "
      "statistics as JSON on exit. See docs/host.md.");
  AddHost(host, host_args);
  ServeArgs serve_args;
  CLI::App* serve = app.add_subcommand(
      "serve",
      "soty's simulator behind FIRASim's protocol in real time: Environment datagrams out at "
      "60 Hz, wheel-speed Commands and Replacements in (the match host's test peer; "
      "docs/host.md).");
  AddServe(serve, serve_args);

  return soty::app::Main(app, argc, argv, [&] {
    if (host->parsed()) return RunHostCommand(host_args);
    if (serve->parsed()) return RunServeCommand(serve_args);
    if (areas->parsed()) return RunAreas(areas_args);
    if (match->parsed()) {
      m.tournament.model_path = r_module.model;
      if (r_module.teacher) {
        // The teacher allows for the camera's noise as R's agent does (rules::NoiseMargin).
        m.tournament.make_policy = [noise = m.tournament.position_noise](
                                       const soty::FieldGeometry& field, soty::Side home_side) {
          return soty::app::TeacherPolicy(field, home_side, noise);
        };
        m.tournament.policy_name = soty::app::kTeacherPolicyName;
      }
      return RunMatch(m);
    }
    return RunFigures(f);
  });
}
