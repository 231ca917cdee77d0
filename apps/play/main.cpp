// soty-play: tournaments of simulated one-on-one games (R, the ASM with the intervention
// module, against O, the ASM without it), their statistics and the paper's Table 1; a replay
// of one game in a window or as PNG frames; the paper's Figs. 22 and 23 from a game log; the
// match host (`host`) and its test peer (`serve`), docs/host.md.
// Flags -> options structs -> lib game / lib view / lib host. See docs/play.md.
// Each subcommand lives in its own header beside this file (match.hpp, figures.hpp, host.hpp,
// serve.hpp): its arguments, its flags and its run.
#include "common/app_main.hpp"
#include "play/figures.hpp"
#include "play/host.hpp"
#include "play/match.hpp"
#include "play/serve.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "soty-play: simulated one-on-one MiroSot tournaments of R (the ASM with the intervention "
      "module) against O (the ASM without it), with the paper's Table 1 and statistics; the "
      "paper's Figs. 22 and 23 from a game log."};
  app.require_subcommand(1);
  app.fallthrough();  // -q / -v may come after the subcommand too
  soty::play::MatchArgs m;
  CLI::App* match = soty::play::AddMatch(&app, m);
  soty::play::FiguresArgs f;
  soty::play::AddFigures(&app, f);
  soty::play::AreasArgs areas_args;
  CLI::App* areas = soty::play::AddAreas(&app, areas_args);
  soty::play::HostArgs host_args;
  CLI::App* host = soty::play::AddHostCommand(&app, host_args);
  soty::play::ServeArgs serve_args;
  CLI::App* serve = soty::play::AddServeCommand(&app, serve_args);
  return soty::app::Main(app, argc, argv, [&] {
    if (host->parsed()) return soty::play::RunHostCommand(host_args);
    if (serve->parsed()) return soty::play::RunServeCommand(serve_args);
    if (areas->parsed()) return soty::play::RunAreas(areas_args);
    if (match->parsed()) return soty::play::RunMatch(m);
    return soty::play::RunFigures(f);
  });
}
