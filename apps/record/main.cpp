// soty-record: game logs for training. `sim` plays the paper's training-data games in the
// simulator (docs/simulator.md); flags -> game::RecordOptions -> game::RecordTrainingGames.
// `udp` records a FIRASim-protocol vision feed without playing (docs/host.md).
// `repair` makes a log whose recorder was killed readable by h5py and h5dump
// (io::RepairGameLog; docs/formats.md).
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "common/app_main.hpp"
#include "common/live.hpp"
#include "soty/core/error.hpp"
#include "soty/game/match.hpp"
#include "soty/host/serve.hpp"
#include "soty/io/gamelog.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "soty-record: record game logs (GAME.h5) for labelling and training.\n"
      "Subcommand `sim` plays simulated one-on-one MiroSot games; `udp` records a live vision\n"
      "feed; `repair` makes a log whose recorder was killed readable by h5py and h5dump."};
  app.require_subcommand(1, 1);

  soty::game::RecordOptions o;
  std::string field = "mirosot96";
  CLI::App* sim = app.add_subcommand(
      "sim",
      "Play the paper's training-data games in the simulator: both robots run the ASM without\n"
      "the intervention module. R keeps its speed (0.6 m/s) and style; the opponent O\n"
      "alternates a fast (0.75-0.90 m/s) and a slow (0.35-0.45 m/s) team with a seeded\n"
      "aggression in [0.1, 0.9]. Game i's seed is derived from --seed and i, so the same\n"
      "--seed gives the same files byte for byte. Writes DIR/game-000.h5, game-001.h5, ...,\n"
      "prints a line per game and the total goals. Existing logs are never replaced without\n"
      "--overwrite (the run refuses before playing).");
  sim->add_option("--games", o.games, "Number of games (>= 1)")->capture_default_str();
  sim->add_option("--minutes", o.minutes, "Minutes of game time per game (> 0)")
      ->capture_default_str();
  sim->add_option("--seed", o.seed, "Base seed of the run")
      ->check(soty::app::NonNegativeInteger())
      ->capture_default_str();
  sim->add_option("--out", o.out_dir, "Folder for the logs (created if missing)")->required();
  sim->add_option("--field", field, "Field preset")
      ->check(CLI::IsMember({"mirosot96", "vss3v3"}))
      ->capture_default_str();
  sim->add_flag("--overwrite", o.overwrite, "Replace existing logs in --out");
  sim->add_option("--position-noise", o.position_noise,
                  "Camera noise in the logs, std dev of observed positions (m, [0, 0.05])")
      ->capture_default_str();
  sim->add_option("--heading-noise", o.heading_noise,
                  "Camera noise in the logs, std dev of observed headings (rad, [0, 0.5])")
      ->capture_default_str();

  soty::host::RecordUdpOptions u;
  std::string u_vision = "224.0.0.1:10002", u_team = "blue", u_defend = "-x",
              u_field = "vss3v3";
  CLI::App* udp = app.add_subcommand(
      "udp",
      "Record a FIRASim-protocol vision feed (Environment datagrams) as a game log (source udp)\n"
      "without playing: another team's match, a human driving. R (team 0 of the log) is\n"
      "--team's robot --robot, O the other team's --opponent. Stops after --duration seconds\n"
      "or on SIGINT / SIGTERM, closing the log. See docs/host.md.");
  udp->add_option("--vision", u_vision, "Where the Environment datagrams arrive")
      ->type_name("ADDR:PORT")->capture_default_str();
  udp->add_option("--out", u.out, "The game log to write")->required()->type_name("GAME.h5");
  udp->add_option("--duration", u.duration, "Seconds of wall time (0: until stopped)")
      ->capture_default_str();
  udp->add_option("--team", u_team, "R's colour")
      ->check(CLI::IsMember({"blue", "yellow"}))->capture_default_str();
  udp->add_option("--defend", u_defend, "The goal R defends: -x or +x")->capture_default_str();
  udp->add_option("--robot", u.robot, "R's robot id")
      ->check(soty::app::NonNegativeInteger())->capture_default_str();
  udp->add_option("--opponent", u.opponent, "O's robot id in the other team")
      ->check(soty::app::NonNegativeInteger())->capture_default_str();
  udp->add_option("--field", u_field, "Field preset")
      ->check(CLI::IsMember({"mirosot96", "vss3v3"}))->capture_default_str();
  udp->add_flag("--overwrite", u.overwrite, "Replace an existing --out file");

  std::vector<std::string> repair_logs;
  CLI::App* repair = app.add_subcommand(
      "repair",
      "Make game logs whose recorder died (kill -9, a crash, a power cut) readable by plain\n"
      "HDF5 tools: clears the superblock's 'open for writing' marks in place, as h5clear -s\n"
      "does. soty's own tools read such logs without it. The frames up to the writer's last\n"
      "flush (at most the last 0.5 s of wall time is lost) are kept; nothing else changes.");
  repair->add_option("logs", repair_logs, "Game logs GAME.h5")->required();

  return soty::app::Main(app, argc, argv, [&] {
    if (udp->parsed()) {
      u.vision = soty::app::Endpoint("--vision", u_vision);
      u.yellow = u_team == "yellow";
      u.defend = soty::app::DefendSide(u_defend);
      u.field = soty::app::Field(u_field);
      soty::app::InstallStopSignals();
      const soty::host::RecordUdpResult r = soty::host::RecordUdp(u, &soty::app::g_stop);
      std::printf("recorded %lld frames of %lld datagrams to %s (%lld not logged)\n", r.frames,
                  r.datagrams, u.out.c_str(), r.dropped);
      return soty::app::kExitOk;
    }
    if (repair->parsed()) {
      for (const std::string& path : repair_logs) {
        const soty::io::GameLog log = soty::io::RepairGameLog(path);
        std::printf("repaired %s: %lld frames%s\n", path.c_str(),
                    static_cast<long long>(log.num_frames()),
                    log.cut ? " (cut: no end event)" : "");
      }
      return soty::app::kExitOk;
    }
    o.field = *soty::FieldGeometry::FromName(field);
    const soty::game::RecordSummary s = soty::game::RecordTrainingGames(o);
    std::printf("recorded %zu games (%.1f min each) in %s: goals R %d, O %d (%.2f s)\n",
                s.games.size(), o.minutes, o.out_dir.c_str(), s.goals[0], s.goals[1],
                s.wall_seconds);
    return soty::app::kExitOk;
  });
}
