#pragma once
// soty-play figures (Figs. 22 and 23 from a log) and areas (the strategies' areas) (included by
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

struct FiguresArgs {
  std::string log;
  std::string out_dir = ".";
  std::string prefix;
  bool overwrite = false;
  std::optional<double> to;
  soty::view::FigureOptions options;
};

inline int RunFigures(FiguresArgs a) {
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

inline int RunAreas(const AreasArgs& a) {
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

// The figures subcommand and its flags, into f.
inline CLI::App* AddFigures(CLI::App* app, FiguresArgs& f) {
  CLI::App* figures = app->add_subcommand(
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
  soty::app::AddNumber(figures, "--mark-every", &f.options.mark_period, soty::opt::OpenLo(0, 3600),
                       "s", "Time between marks along the tracks");
  soty::app::AddNumber(figures, "--scale", &f.options.pixels_per_metre, soty::opt::Closed(50, 5000),
                       "px/m", "Fig. 22 scale");
  soty::app::AddNumber(figures, "--plot-width", &f.options.plot_width,
                       soty::opt::Closed(400, 10000), "px", "Fig. 23 width");
  return figures;
}

// The areas subcommand and its flags, into areas_args.
inline CLI::App* AddAreas(CLI::App* app, AreasArgs& areas_args) {
  CLI::App* areas = app->add_subcommand(
      "areas",
      "Draw each team strategy's areas and home spots (3-0-0, 1-1-1, 0-2-1; docs/team.md) as "
      "OUT_DIR/areas-NAME.png.");
  areas->add_option("--out-dir", areas_args.out_dir, "Folder for the PNGs")
      ->type_name("DIR")
      ->capture_default_str();
  soty::app::AddFieldFlag(areas, &areas_args.field);
  areas
      ->add_option("--strategies", areas_args.strategies,
                   "A strategies file (default: the built-in models/strategies/strategies.json)")
      ->type_name("FILE");
  soty::app::AddNumber(areas, "--scale", &areas_args.scale, soty::opt::Closed(50, 5000), "px/m",
                       "Pixels per metre");
  areas->add_flag("--overwrite", areas_args.overwrite, "Replace existing areas-NAME.png files");
  return areas;
}

}  // namespace soty::play
