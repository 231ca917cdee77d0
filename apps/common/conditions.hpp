#pragma once
// The flags of game::Conditions (sensing, link latency, prediction, the paper preset), shared
// by `soty-record sim` and `soty-play match` so that both take them alike (docs/simulator.md,
// "Sensing" and "The paper preset").
#include <CLI/CLI.hpp>

#include "common/options.hpp"
#include "soty/game/match.hpp"

namespace soty::app {

inline void AddConditionFlags(CLI::App* cmd, game::Conditions* c) {
  CLI::Option* preset =
      cmd->add_option("--preset", c->preset,
                      "Conditions preset: paper1997 (the paper's vision, a frame every 150 ms "
                      "each 150 ms late, and its teams' gearing, on mirosot96)")
          ->check(CLI::IsMember({"paper1997"}));
  for (const auto& [flag, option] : {std::pair{"--camera-period", "camera_period"},
                                     std::pair{"--vision-latency", "vision_latency"},
                                     std::pair{"--frame-drop", "frame_drop"}})
    AddEntry(cmd, flag, &c->sensing, option)->excludes(preset);
  AddNumber(cmd, "--rf-latency", &c->rf_latency, opt::Closed(0, 1), "s",
            "Seconds the radio link takes to deliver a command, whole frames (default: the "
            "field preset's, vss3v3 0.033)")
      ->excludes(preset);
  cmd->add_flag("--predict", c->predict,
                "Both ASMs predict ball and robots forward by the frame's age and the link's "
                "latency before deciding");
}

}  // namespace soty::app
