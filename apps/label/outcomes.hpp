#pragma once
// soty-label outcomes: did the labels matter? (included by apps/label/main.cpp only).
#include <cstdio>
#include <string>
#include <vector>

#include "common/app_main.hpp"
#include "soty/core/log.hpp"
#include "soty/game/branch.hpp"
#include "soty/io/files.hpp"
#include "soty/io/labels.hpp"

namespace soty::labelapp {

struct OutcomesArgs {
  std::string log, labels, out;
  bool overwrite = false;
  soty::game::OutcomeOptions outcomes;
};

inline CLI::App* AddOutcomes(CLI::App* app, OutcomesArgs& o) {
  CLI::App* outcomes_cmd = app->add_subcommand(
      "outcomes",
      "Did the labels matter? Replay a simulated game exactly and branch it at every labelled "
      "interval: R takes the labelled intervention, or plays its own ASM; goals in the window "
      "after (docs/labelling.md)");
  outcomes_cmd->add_option("log", o.log, "Simulated game log GAME.h5 (soty-record sim)")
      ->required();
  outcomes_cmd
      ->add_option("--labels", o.labels, "Labels file (default: GAME.labels.h5 beside the log)")
      ->type_name("FILE");
  outcomes_cmd
      ->add_option("--window", o.outcomes.window,
                   "Seconds after each interval's start over which goals count")
      ->capture_default_str()
      ->check(soty::app::InRange(0.0, 600.0, /*open_lo=*/true));
  outcomes_cmd
      ->add_option("--placebo-frames", o.outcomes.placebo_frames,
                   "Frames of the placebo branch's sweep (a perturbation with no "
                   "intended effect; the ASM's minimum hold lengthens it)")
      ->capture_default_str()
      ->check(CLI::Range(1, 600));
  outcomes_cmd
      ->add_option("--threads", o.outcomes.threads,
                   "Worker threads (the output does not depend on them)")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  outcomes_cmd->add_option("--out", o.out, "Output CSV (default: standard output)")
      ->type_name("CSV");
  outcomes_cmd->add_flag("--overwrite", o.overwrite, "Replace an existing --out file");
  return outcomes_cmd;
}

inline int RunOutcomes(OutcomesArgs& o) {
  soty::io::RequireInputFile(o.log, "a game log");
  if (o.labels.empty()) o.labels = soty::io::LabelsPathFor(o.log);
  const std::vector<std::string> inputs{o.log, o.labels};
  if (!o.out.empty()) soty::io::CheckOutputFile(o.out, "--out", inputs, o.overwrite);
  const soty::game::OutcomeReport report = soty::game::LabelOutcomes(o.log, o.labels, o.outcomes);
  const std::string csv = soty::game::OutcomeCsv(report);
  if (o.out.empty())
    std::fputs(csv.c_str(), stdout);
  else
    soty::io::WriteTextFileAtomically(o.out, csv);
  std::fflush(stdout);
  soty::LogInfo(soty::game::OutcomeSummary(report));
  return soty::app::kExitOk;
}

}  // namespace soty::labelapp
