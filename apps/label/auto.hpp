#pragma once
// soty-label auto: teacher pre-labels (included by apps/label/main.cpp only).
#include <cstdio>

#include "common/app_main.hpp"
#include "soty/label/tool.hpp"

namespace soty::labelapp {

inline CLI::App* AddAuto(CLI::App* app, soty::label::AutoLabelOptions& autolabel) {
  CLI::App* auto_cmd = app->add_subcommand(
      "auto",
      "Pre-label logs with the rule-based teacher (annotator \"teacher\"; docs/teacher.md)");
  auto_cmd->add_option("logs", autolabel.log_paths, "Game logs GAME.h5")->required();
  auto_cmd->add_flag("--force", autolabel.force, "Replace labels made by a person");
  auto_cmd->add_flag("--check-readiness", autolabel.teacher.check_readiness,
                     "Also require R's readiness (goal-side, lined up, clear way back) in the "
                     "labels; by default they mark the danger alone and the ASM checks readiness "
                     "itself (docs/teacher.md)");
  soty::app::AddEntry(auto_cmd, "--position-noise", &autolabel.teacher.readiness, "position_noise",
                      "The logs' camera noise (std dev per axis): the still speed and the "
                      "hysteresis follow it as the agent's do (research/README.md)");
  auto_cmd
      ->add_option("--home-team", autolabel.home_team,
                   "Team of the home robot R (0 or 1); three a side each of its robots is "
                   "labelled, GAME.robotK.labels.h5 for robot k besides the first "
                   "(docs/labelling.md)")
      ->check(CLI::IsMember({0, 1}));
  return auto_cmd;
}

inline int RunAuto(const soty::label::AutoLabelOptions& autolabel) {
  for (const auto& r : soty::label::AutoLabel(autolabel)) {
    std::printf(
        "%s: %lld sweep_ball (%lld frames), %lld block (%lld frames) of %lld frames"
        " -> %s\n",
        r.log_path.c_str(), static_cast<long long>(r.intervals[1]),
        static_cast<long long>(r.frames[1]), static_cast<long long>(r.intervals[2]),
        static_cast<long long>(r.frames[2]), static_cast<long long>(r.num_frames),
        r.labels_path.c_str());
  }
  return soty::app::kExitOk;
}

}  // namespace soty::labelapp
