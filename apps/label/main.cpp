// soty-label: the 2D replay and label tool (docs/labelling.md).
//   soty-label GAME.h5 [--annotator NAME] [--keys FILE] [--render DIR]   label a game
//   soty-label auto GAME.h5... [--force]                                  teacher pre-labels
//   soty-label export GAME.h5 --csv FILE [--per-frame]                    labels as CSV
//   soty-label agree A.labels.h5 B.labels.h5                              kappa and F1
//   soty-label outcomes GAME.h5 [--window S] [--out CSV]                  did the labels matter?
// Each subcommand lives in its own header beside this file (replay.hpp: the tool itself;
// auto.hpp, export.hpp, agree.hpp, outcomes.hpp): its arguments, its flags and its run.
#include "agree.hpp"
#include "auto.hpp"
#include "common/app_main.hpp"
#include "export.hpp"
#include "outcomes.hpp"
#include "replay.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "soty-label: replay a game log in 2D and label the situations where the "
      "opponent's disturbance calls for sweep_ball or block."};
  app.require_subcommand(0, 1);
  soty::labelapp::ReplayArgs replay;
  soty::labelapp::AddReplay(&app, replay);
  soty::label::AutoLabelOptions autolabel;
  CLI::App* auto_cmd = soty::labelapp::AddAuto(&app, autolabel);
  soty::label::ExportOptions exporting;
  CLI::App* export_cmd = soty::labelapp::AddExport(&app, exporting);
  soty::labelapp::AgreeArgs agree;
  CLI::App* agree_cmd = soty::labelapp::AddAgree(&app, agree);
  soty::labelapp::OutcomesArgs outcomes;
  CLI::App* outcomes_cmd = soty::labelapp::AddOutcomes(&app, outcomes);
  // --quiet / --verbose (added by Main) also work after a subcommand.
  for (CLI::App* sub : {auto_cmd, export_cmd, agree_cmd, outcomes_cmd}) sub->fallthrough();
  return soty::app::Main(app, argc, argv, [&] {
    if (auto_cmd->parsed()) return soty::labelapp::RunAuto(autolabel);
    if (export_cmd->parsed()) return soty::labelapp::RunExport(exporting);
    if (agree_cmd->parsed()) return soty::labelapp::RunAgree(agree);
    if (outcomes_cmd->parsed()) return soty::labelapp::RunOutcomes(outcomes);
    return soty::labelapp::RunReplay(replay);
  });
}
