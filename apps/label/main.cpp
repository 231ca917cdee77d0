// soty-label: the 2D replay and label tool (docs/labelling.md).
//   soty-label GAME.h5 [--annotator NAME] [--keys FILE] [--render DIR]   label a game
//   soty-label auto GAME.h5... [--force]                                  teacher pre-labels
//   soty-label export GAME.h5 --csv FILE [--per-frame]                    labels as CSV
//   soty-label agree A.labels.h5 B.labels.h5                              kappa and F1
//   soty-label outcomes GAME.h5 [--window S] [--out CSV]                  did the labels matter?
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "common/app_main.hpp"
#include "soty/game/branch.hpp"
#include "soty/io/files.hpp"
#include "soty/io/labels.hpp"
#include "soty/label/agreement.hpp"
#include "soty/label/keys.hpp"
#include "soty/label/tool.hpp"

namespace {

std::string KeyMapText() {
  std::string s = "Keys (the window opens paused at frame 0; every completed edit is saved at once\n"
                  "to GAME.labels.h5 beside the log):\n";
  for (const soty::label::KeyHelp& k : soty::label::KeyMap()) {
    s += "  " + k.keys + std::string(k.keys.size() < 20 ? 20 - k.keys.size() : 1, ' ') +
         k.action + "\n";
  }
  s += "\nWith --keys FILE: one key a line; a printable key is its character, the others are\n"
       "space left right pageup pagedown home end enter esc delete backspace; 'wait' is a\n"
       "display tick with no key. Each line is one display tick (1/60 s of playback at x1).\n";
  return s;
}

std::string DefaultAnnotator() {
  for (const char* var : {"SOTY_ANNOTATOR", "USER", "LOGNAME"}) {
    const char* v = std::getenv(var);
    if (v && *v) return v;
  }
  return "anonymous";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"soty-label: replay a game log in 2D and label the situations where the "
               "opponent's disturbance calls for sweep_ball or block."};
  app.footer(KeyMapText());
  app.require_subcommand(0, 1);

  soty::label::LabelToolOptions tool;
  tool.annotator = DefaultAnnotator();
  bool trace = false;
  app.add_option("log", tool.log_path, "Game log GAME.h5 (opened read-only)");
  app.add_option("--labels", tool.labels_path,
                 "Labels file to load and save (default: GAME.labels.h5 beside the log; give "
                 "another path when the log's folder is read-only)")
      ->type_name("FILE");
  app.add_option("--annotator", tool.annotator,
                 "Name written into every label you edit (default: $SOTY_ANNOTATOR, $USER)")
      ->type_name("NAME");
  app.add_option("--keys", tool.keys_path,
                 "Read keys from FILE (one a line) instead of a window; needs no display")
      ->type_name("FILE");
  app.add_option("--render", tool.render_dir, "Write every displayed frame as PNG into DIR")
      ->type_name("DIR");
  app.add_option("--key-delay", tool.key_delay,
                 "Seconds to wait after each key of --keys (pacing)")
      ->check(soty::app::InRange(0.0, 60.0));
  app.add_option("--frame", tool.start_frame, "Open at this frame instead of 0")
      ->check(soty::app::NonNegativeInteger());
  app.add_option("--scale", tool.window.view.pixels_per_metre, "Pixels per metre of the field")
      ->check(soty::app::InRange(100.0, 3000.0));
  app.add_flag("--trace", trace,
               "With --keys: print the state after every displayed frame to stdout");

  soty::label::AutoLabelOptions autolabel;
  CLI::App* auto_cmd = app.add_subcommand(
      "auto", "Pre-label logs with the rule-based teacher (annotator \"teacher\"; docs/teacher.md)");
  auto_cmd->add_option("logs", autolabel.log_paths, "Game logs GAME.h5")->required();
  auto_cmd->add_flag("--force", autolabel.force, "Replace labels made by a person");
  auto_cmd->add_flag("--check-readiness", autolabel.teacher.check_readiness,
                     "Also require R's readiness (goal-side, lined up, clear way back) in the "
                     "labels; by default they mark the danger alone and the ASM checks readiness "
                     "itself (docs/teacher.md)");
  soty::app::AddEntry(auto_cmd, "--position-noise", &autolabel.teacher.readiness,
                      "position_noise",
                      "The logs' camera noise (std dev per axis): the still speed and the "
                      "hysteresis follow it as the agent's do (research/README.md)");
  auto_cmd->add_option("--home-team", autolabel.home_team, "Team of the home robot R (0 or 1)")
      ->check(CLI::IsMember({0, 1}));

  soty::label::ExportOptions exporting;
  CLI::App* export_cmd = app.add_subcommand("export", "Write a log's labels as CSV");
  export_cmd->add_option("log", exporting.log_path, "Game log GAME.h5")->required();
  export_cmd->add_option("--csv", exporting.csv_path,
                         "Output CSV (header class,start_frame,end_frame,...)")
      ->required()->type_name("FILE");
  export_cmd->add_flag("--overwrite", exporting.overwrite, "Replace an existing --csv file");
  export_cmd->add_flag("--per-frame", exporting.per_frame,
                       "One row per frame: frame,time,class,labelled");

  std::string agree_a, agree_b;
  soty::label::AgreementOptions agreement;
  CLI::App* agree_cmd = app.add_subcommand(
      "agree", "Agreement of two annotators: frame-level Cohen's kappa and interval F1");
  agree_cmd->add_option("a", agree_a, "Reference labels A.labels.h5")->required();
  agree_cmd->add_option("b", agree_b, "Labels B.labels.h5 of the same log")->required();
  agree_cmd->add_option("--min-iou", agreement.min_iou,
                        "Intersection over union an interval match needs")
      ->check(soty::app::InRange(0.0, 1.0, /*open_lo=*/true));
  agree_cmd->add_flag("--include-none", agreement.include_none_intervals,
                      "Also match explicit none intervals");

  std::string outcomes_log, outcomes_labels, outcomes_out;
  bool outcomes_overwrite = false;
  soty::game::OutcomeOptions outcomes;
  CLI::App* outcomes_cmd = app.add_subcommand(
      "outcomes",
      "Did the labels matter? Replay a simulated game exactly and branch it at every labelled "
      "interval: R takes the labelled intervention, or plays its own ASM; goals in the window "
      "after (docs/labelling.md)");
  outcomes_cmd->add_option("log", outcomes_log, "Simulated game log GAME.h5 (soty-record sim)")
      ->required();
  outcomes_cmd
      ->add_option("--labels", outcomes_labels,
                   "Labels file (default: GAME.labels.h5 beside the log)")
      ->type_name("FILE");
  outcomes_cmd
      ->add_option("--window", outcomes.window,
                   "Seconds after each interval's start over which goals count")
      ->capture_default_str()
      ->check(soty::app::InRange(0.0, 600.0, /*open_lo=*/true));
  outcomes_cmd
      ->add_option("--placebo-frames", outcomes.placebo_frames,
                   "Frames of the placebo branch's sweep (a perturbation with no "
                   "intended effect; the ASM's minimum hold lengthens it)")
      ->capture_default_str()
      ->check(CLI::Range(1, 600));
  outcomes_cmd
      ->add_option("--threads", outcomes.threads,
                   "Worker threads (the output does not depend on them)")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  outcomes_cmd->add_option("--out", outcomes_out, "Output CSV (default: standard output)")
      ->type_name("CSV");
  outcomes_cmd->add_flag("--overwrite", outcomes_overwrite, "Replace an existing --out file");

  // --quiet / --verbose (added by Main) also work after a subcommand.
  for (CLI::App* sub : {auto_cmd, export_cmd, agree_cmd, outcomes_cmd}) sub->fallthrough();

  return soty::app::Main(app, argc, argv, [&] {
    if (auto_cmd->parsed()) {
      for (const auto& r : soty::label::AutoLabel(autolabel)) {
        std::printf("%s: %lld sweep_ball (%lld frames), %lld block (%lld frames) of %lld frames"
                    " -> %s\n",
                    r.log_path.c_str(), static_cast<long long>(r.intervals[1]),
                    static_cast<long long>(r.frames[1]), static_cast<long long>(r.intervals[2]),
                    static_cast<long long>(r.frames[2]), static_cast<long long>(r.num_frames),
                    r.labels_path.c_str());
      }
      return soty::app::kExitOk;
    }
    if (export_cmd->parsed()) {
      const auto rows = soty::label::ExportLabelsCsv(exporting);
      soty::LogInfo("wrote " + std::to_string(rows) + " rows to " + exporting.csv_path);
      return soty::app::kExitOk;
    }
    if (agree_cmd->parsed()) {
      const soty::io::LabelSet a = soty::io::ReadLabels(agree_a);
      const soty::io::LabelSet b = soty::io::ReadLabels(agree_b);
      std::string why;
      if (!agreement.IsValid(&why)) throw soty::UsageError(why);
      const auto result = soty::label::CompareLabels(a, b, agreement, agree_a, agree_b);
      std::fputs(soty::label::FormatAgreement(result, agree_a, agree_b).c_str(), stdout);
      return soty::app::kExitOk;
    }
    if (outcomes_cmd->parsed()) {
      soty::io::RequireInputFile(outcomes_log, "a game log");
      if (outcomes_labels.empty()) outcomes_labels = soty::io::LabelsPathFor(outcomes_log);
      const std::vector<std::string> inputs{outcomes_log, outcomes_labels};
      if (!outcomes_out.empty())
        soty::io::CheckOutputFile(outcomes_out, "--out", inputs, outcomes_overwrite);
      const soty::game::OutcomeReport report =
          soty::game::LabelOutcomes(outcomes_log, outcomes_labels, outcomes);
      const std::string csv = soty::game::OutcomeCsv(report);
      if (outcomes_out.empty())
        std::fputs(csv.c_str(), stdout);
      else
        soty::io::WriteTextFileAtomically(outcomes_out, csv);
      std::fflush(stdout);
      soty::LogInfo(soty::game::OutcomeSummary(report));
      return soty::app::kExitOk;
    }
    if (tool.log_path.empty()) throw soty::UsageError("give a game log GAME.h5 (see --help)");
    if (trace) {
      if (tool.keys_path.empty()) throw soty::UsageError("--trace needs --keys");
      tool.trace = &std::cout;
    }
    const auto result = soty::label::RunLabelTool(tool);
    soty::LogInfo(std::to_string(result.labels.intervals.size()) + " labels in " +
                  result.labels_path + " (" + std::to_string(result.keys) + " keys, " +
                  std::to_string(result.saves) + " saves)");
    if (result.mean_draw_ms > 0.0) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.2f ms", result.mean_draw_ms);
      soty::LogDebug(std::string("mean time to draw a window image: ") + buf);
    }
    return soty::app::kExitOk;
  });
}
