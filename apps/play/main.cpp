// soty-play: tournaments of simulated one-on-one games (R, the ASM with the intervention
// module, against O, the ASM without it), their statistics and the paper's Table 1; a replay
// of one game in a window or as PNG frames; the paper's Figs. 22 and 23 from a game log.
// Flags -> options structs -> lib game / lib view. See docs/play.md.
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include "common/app_main.hpp"
#include "soty/core/error.hpp"
#include "soty/core/log.hpp"
#include "soty/game/match.hpp"
#include "soty/game/tournament.hpp"
#include "soty/io/gamelog.hpp"
#include "soty/rules/teacher.hpp"
#include "soty/view/figures.hpp"
#include "soty/view/render.hpp"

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
};

// --view / --render: replays game `replay_game` (the same seed, so the same game) in memory.
void Replay(const MatchArgs& a, const std::optional<soty::nn::Model>& model) {
  soty::game::TournamentOptions t = a.tournament;
  t.record_dir.clear();
  soty::game::GameConfig config = soty::game::TournamentGame(t, model, a.replay_game - 1);
  config.keep_log = true;
  const soty::game::GameResult r = soty::game::RunGame(config);
  const soty::io::GameLog& log = *r.log;
  soty::view::ViewOptions view;
  view.trails = !a.no_trails;
  view.pixels_per_metre = a.scale;
  if (!a.render_dir.empty()) {
    const std::int64_t n = soty::view::WriteFramePngs(log, a.render_dir, a.render_every, view);
    soty::LogInfo("wrote " + std::to_string(n) + " frames of game " +
                  std::to_string(a.replay_game) + " to " + a.render_dir);
  }
  if (a.view) {
    soty::view::ShowGame(log, view, a.speed,
                         "soty-play: game " + std::to_string(a.replay_game) + " (q quits)");
  }
}

int RunMatch(const MatchArgs& a) {
  std::string why;
  if (!a.tournament.IsValid(&why)) throw UsageError(why);
  if (a.render_every < 1) throw UsageError("--render-every must be at least 1");
  if (a.replay_game < 1 || a.replay_game > a.tournament.games)
    throw UsageError("--replay-game must be in [1, --games]");
  if (a.max_columns < 1) throw UsageError("--columns must be at least 1");
  if (!(a.speed > 0.0)) throw UsageError("--speed must be positive");
  if (!(a.scale >= 100.0 && a.scale <= 3000.0)) throw UsageError("--scale must be in [100, 3000]");
  // Fail before playing anything when the window cannot open.
  if (a.view && !soty::view::HaveDisplay())
    throw UsageError("--view needs a display ($DISPLAY is not set); use --render DIR to write "
                     "the frames as PNG instead");

  const soty::game::TournamentResult r = soty::game::RunTournament(a.tournament);
  const double speedup = r.wall_seconds > 0 ? r.game_seconds / r.wall_seconds : 0.0;
  char timing[160];
  std::snprintf(timing, sizeof timing,
                "played %d games (%.0f s of game time) in %.2f s on %d thread(s): %.0fx real time",
                r.stats.games, r.game_seconds, r.wall_seconds, a.tournament.threads, speedup);
  soty::LogInfo(timing);

  if (a.json) {
    std::puts(soty::game::TournamentJson(r.games, r.stats, r.info).c_str());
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
    std::fputs(soty::game::FormatScoreTable(r.games, a.max_columns).c_str(), stdout);
    std::puts("");
    std::fputs(soty::game::FormatStats(r.stats).c_str(), stdout);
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
  std::optional<double> to;
  soty::view::FigureOptions options;
};

int RunFigures(FiguresArgs a) {
  a.options.to = a.to;
  std::string why;
  if (!a.options.IsValid(&why)) throw UsageError(why);
  std::error_code ec;
  if (!std::filesystem::exists(a.log, ec))
    throw soty::DataError(a.log, "", "game log not found");
  const soty::io::GameLog log = soty::io::ReadGameLog(a.log);
  const std::string prefix =
      a.prefix.empty() ? std::filesystem::path(a.log).stem().string() : a.prefix;
  const soty::view::FigurePaths p = soty::view::WriteFigures(log, a.options, a.out_dir, prefix);
  std::printf("wrote %s\nwrote %s\n", p.tracks.c_str(), p.actions.c_str());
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
  match->add_option("--model", m.tournament.model_path,
                    "Intervention model (MODEL.h5) for R; without it R is the ASM without "
                    "intervention too")
      ->type_name("MODEL.h5");
  bool teacher = false;
  match->add_flag("--teacher", teacher,
                  "R's intervention module plays the rule-based teacher's rules live "
                  "(docs/teacher.md) instead of a model: what a model trained on its labels "
                  "imitates")
      ->excludes("--model");
  match->add_option("--games", m.tournament.games, "Number of games")->capture_default_str();
  match->add_option("--minutes", m.tournament.minutes, "Minutes of game time per game")
      ->capture_default_str();
  match->add_option("--seed", m.tournament.seed,
                    "Tournament seed; game i plays with a seed derived from it and i")
      ->capture_default_str();
  match->add_option("--threads", m.tournament.threads,
                    "Games played in parallel (results do not depend on it)")
      ->capture_default_str();
  match->add_option("--record", m.tournament.record_dir,
                    "Write each game's log as DIR/game-NNN.h5")
      ->type_name("DIR");
  match->add_flag("--overwrite", m.tournament.overwrite, "Replace logs already in --record DIR");
  match->add_option("--field", m.tournament.field, "Field preset")
      ->check(CLI::IsMember({"mirosot96", "vss3v3"}))
      ->capture_default_str();
  match->add_option("--position-noise", m.tournament.position_noise,
                    "Camera noise, std dev of observed positions (m); what makes games differ")
      ->capture_default_str();
  match->add_option("--heading-noise", m.tournament.heading_noise,
                    "Camera noise, std dev of observed headings (rad)")
      ->capture_default_str();
  match->add_flag("--solo", m.tournament.solo,
                  "R plays with no opponent (the paper: 3 to 5 goals in 5 minutes)");
  match->add_flag("--json", m.json,
                  "Print one JSON object (games, wins/draws/losses, mean_goal_difference, ci95, "
                  "model, seed) instead of the table");
  match->add_option("--columns", m.max_columns,
                    "Games shown in the score table before '...' and the total")
      ->capture_default_str();
  match->add_flag("--view", m.view,
                  "After the tournament, show game --replay-game in a window at real time "
                  "(needs a display; space pauses, q quits)");
  match->add_option("--render", m.render_dir,
                    "After the tournament, write the frames of game --replay-game as PNG to DIR "
                    "(no display needed)")
      ->type_name("DIR");
  match->add_option("--render-every", m.render_every, "Write every k-th frame with --render")
      ->capture_default_str();
  match->add_option("--replay-game", m.replay_game, "Game (1-based) shown by --view / --render")
      ->capture_default_str();
  match->add_option("--speed", m.speed, "Replay speed of --view (1 = real time)")
      ->capture_default_str();
  match->add_option("--scale", m.scale, "Pixels per metre of --view / --render frames")
      ->capture_default_str();
  match->add_flag("--no-trails", m.no_trails, "Draw no trails in --view / --render frames");

  FiguresArgs f;
  CLI::App* figures = app.add_subcommand(
      "figures",
      "Draw the paper's Fig. 22 (tracks of ball and robots with time marks) and Fig. 23 (each "
      "robot's selected action over time) from a game log, as PNG.");
  figures->add_option("log", f.log, "Game log (GAME.h5)")->required()->type_name("GAME.h5");
  figures->add_option("--from", f.options.from, "Start of the interval, seconds of game time")
      ->capture_default_str();
  figures->add_option("--to", f.to, "End of the interval, seconds (default: the log's end)");
  figures->add_option("--out-dir", f.out_dir, "Folder for the PNGs")
      ->type_name("DIR")
      ->capture_default_str();
  figures->add_option("--prefix", f.prefix,
                      "File name prefix (default: the log's file name without .h5)");
  figures->add_option("--mark-every", f.options.mark_period,
                      "Seconds between time marks along the tracks")
      ->capture_default_str();
  figures->add_option("--scale", f.options.pixels_per_metre, "Fig. 22 scale, pixels per metre")
      ->capture_default_str();
  figures->add_option("--plot-width", f.options.plot_width, "Fig. 23 width, pixels")
      ->capture_default_str();

  return soty::app::Main(app, argc, argv, [&] {
    if (match->parsed()) {
      if (teacher) {
        const std::optional<soty::FieldGeometry> field =
            soty::FieldGeometry::FromName(m.tournament.field);
        if (!field) throw UsageError("--field must be mirosot96 or vss3v3");
        // R is team 0 and defends -x in every tournament game.
        m.tournament.make_policy = [f = *field] {
          return soty::agent::InterventionPolicy(soty::rules::LivePolicy(f, soty::Side::kNegX));
        };
        m.tournament.policy_name = "teacher";
      }
      return RunMatch(m);
    }
    return RunFigures(f);
  });
}
