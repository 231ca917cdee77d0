#pragma once
// soty-play host: the live match host (docs/host.md) (included by apps/play/main.cpp only).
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

inline void AddHost(CLI::App* h, HostArgs& a) {
  a.app = h;
  h->add_option("--vision", a.vision,
                "Where FIRASim's Environment datagrams arrive (multicast "
                "group or unicast address)")
      ->type_name("ADDR:PORT")
      ->capture_default_str();
  h->add_option("--camera", a.o.camera,
                "An overhead camera's index as the vision instead (the "
                "paper's vision-based scheme; docs/vision.md)")
      ->type_name("N")
      ->check(soty::app::InRange(soty::opt::Closed(0, 255), true))
      ->excludes("--vision");
  h->add_option("--video", a.o.video,
                "A video file as a stand-in camera, paced at its frame "
                "rate; the host stops at its end")
      ->type_name("VIDEO")
      ->excludes("--vision")
      ->excludes("--camera");
  h->add_option("--calibration", a.o.calibration,
                "The camera's CAL.yaml (soty-record "
                "calibrate); its field is the default --field")
      ->type_name("CAL.yaml");
  h->add_option("--commands", a.commands, "Where wheel-speed Commands and Replacements go")
      ->type_name("ADDR:PORT")
      ->capture_default_str();
  h->add_flag("--no-commands", a.no_commands,
              "Send no FIRASim Commands (robots on --rf / --rf-udp only)");
  h->add_option("--team", a.team, "R's team colour")
      ->required()
      ->check(CLI::IsMember({"blue", "yellow"}));
  h->add_option("--defend", a.defend, "The goal R defends: -x or +x")->required();
  h->add_option("--robot", a.o.robot, "R's robot id in its team")
      ->check(soty::app::NonNegativeInteger())
      ->capture_default_str();
  h->add_option("--opponent", a.o.opponent,
                "O's robot id in the other team (absent from vision: R plays solo)")
      ->check(soty::app::NonNegativeInteger())
      ->capture_default_str();
  soty::app::AddModelFlags(h, &a.r_module,
                           "R's intervention model; without it (and --teacher) R is the ASM "
                           "without intervention",
                           "R's intervention module plays the teacher's rules live");
  h->add_option("--referee", a.referee,
                "Listen for VSSReferee commands here (VSSReferee: "
                "224.5.23.2:10003); play only on GAME_ON")
      ->type_name("ADDR:PORT");
  h->add_option("--placement", a.placement, "Where placements answering the referee's fouls go")
      ->type_name("ADDR:PORT")
      ->capture_default_str();
  h->add_flag("--self-referee", a.o.self_referee,
              "Apply soty's referee to live vision (goals, kick-offs, free balls, the clock) and "
              "place ball and robots with Replacement packets")
      ->excludes("--referee");
  h->add_option("--referee-out", a.referee_out,
                "With --self-referee: publish its decisions as "
                "VSSRef_Command datagrams here (for the other "
                "team's host, run with --referee)")
      ->type_name("ADDR:PORT");
  soty::app::AddMinutesFlag(h, &a.minutes, "With --self-referee: the game's length");
  h->add_option("--seed", a.o.referee_def.seed, "With --self-referee: seeds its placement jitter")
      ->check(soty::app::NonNegativeInteger())
      ->capture_default_str();
  h->add_option("--rf", a.o.rf_device,
                "Serial device for the 3-byte command frames (robots "
                "running the firmware on board; docs/formats.md)")
      ->type_name("DEVICE");
  soty::app::AddEntry(h, "--baud", &a.o, "baud");
  h->add_option("--rf-udp", a.rf_udp, "Send the same frames as UDP datagrams (a radio bridge)")
      ->type_name("ADDR:PORT");
  h->add_option("--record", a.o.record_path,
                "Write the live game log (source udp; video with a camera)")
      ->type_name("GAME.h5");
  h->add_flag("--overwrite", a.o.overwrite, "Replace an existing --record or --stats-json file");
  // The numbers' ranges and help: HostOptions' table (soty/host/host.hpp).
  soty::app::AddEntry(h, "--duration", &a.o, "duration");
  soty::app::AddEntry(h, "--stale-ms", &a.o, "stale_ms");
  soty::app::AddEntry(h, "--latency-ms", &a.o, "latency_ms");
  soty::app::AddEntry(h, "--late-ms", &a.o, "late_ms");
  h->add_option("--stats-json", a.o.stats_json, "Write latency and counters as JSON here")
      ->type_name("FILE");
  soty::app::AddFieldFlag(h, &a.field);
  soty::app::AddEntry(h, "--max-speed", &a.o, "max_speed");
  soty::app::AddEntry(h, "--wheel-radius", &a.o, "wheel_radius");
  // Its default is the --field preset's, set after parsing: no default shown.
  soty::app::AddEntry(h, "--wheel-track", &a.o, "wheel_track")->default_str("");
  soty::app::AddTeamSizeFlag(h, &a.o.team_size,
                             "Robots the host plays: 1 (R, --robot) or 3 (ids 0..2 of --team, a "
                             "team controller; docs/host.md)");
  soty::team::TeamPlayOptions& tp = a.o.team_play;
  h->add_option("--strategy", tp.strategy,
                "With --team-size 3: the team's strategy (3-0-0, 1-1-1, 0-2-1); without it "
                "each robot its own ASM");
  h->add_option("--zone", a.zone, "With --strategy: the zone defense, plain or modified")
      ->check(CLI::IsMember({"plain", "modified"}))
      ->capture_default_str();
  soty::app::AddTeamFileFlags(h, &tp, &a.no_set_plays, "The team plays");
  h->add_option("--operator", a.operator_port,
                "Listen for the operator's commands here (`strategy 0-2-1`, `zone plain`; one "
                "a datagram)")
      ->type_name("ADDR:PORT");
}

inline int RunHostCommand(HostArgs& a) {
  using soty::app::Endpoint;
  soty::host::HostOptions& o = a.o;
  o.vision = Endpoint("--vision", a.vision);
  // With a camera there is no simulator: FIRASim Commands only when --commands is given.
  const bool commands_given = a.app->count("--commands") > 0;
  if (a.no_commands || (o.UsesCamera() && !commands_given))
    o.commands.reset();
  else
    o.commands = Endpoint("--commands", a.commands);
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
  if (a.o.team_size == 1 &&
      (!o.team_play.strategy.empty() || a.app->count("--zone") > 0 || a.no_set_plays ||
       !o.team_play.set_plays_path.empty() || !o.team_play.strategies_path.empty()))
    throw UsageError(
        "--strategy, --zone, --set-plays, --no-set-plays and --strategies need "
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

// The host subcommand and its flags, into a.
inline CLI::App* AddHostCommand(CLI::App* app, HostArgs& a) {
  CLI::App* host = app->add_subcommand(
      "host",
      "The match host: play R live against a FIRASim-protocol simulator (FIRASim, or `soty-play "
      "serve`) or real robots. Each vision datagram: decode, R's ASM, the command out (FIRASim "
      "wheel speeds via the host-side firmware, serial frames, UDP frames), the frame logged. "
      "With --camera N or --video FILE and --calibration CAL.yaml the vision is an overhead "
      "camera instead (the paper's scheme, camera to commands on one machine). "
      "Stops R when vision goes stale; SIGINT / SIGTERM stop R and close the log. Prints the "
      "statistics as JSON on exit. See docs/host.md.");
  AddHost(host, a);
  return host;
}

}  // namespace soty::play
