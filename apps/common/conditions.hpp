#pragma once
// The flags of game::Conditions (sensing, link latency, prediction, the paper preset), shared
// by `soty-record sim` and `soty-play match` so that both take them alike (docs/simulator.md,
// "Sensing" and "The paper preset").
#include <CLI/CLI.hpp>

#include "soty/game/match.hpp"

namespace soty::app {

inline void AddConditionFlags(CLI::App* cmd, game::Conditions* c) {
  CLI::Option* preset =
      cmd->add_option("--preset", c->preset,
                      "Conditions preset: paper1997 (the paper's vision, a frame every 150 ms "
                      "each 150 ms late, and its teams' gearing, on mirosot96)")
          ->check(CLI::IsMember({"paper1997"}));
  const auto sensing = [&](const char* name, double* v, const char* what) {
    cmd->add_option(name, *v, what)->capture_default_str()->excludes(preset);
  };
  sensing("--camera-period", &c->sensing.camera_period,
          "Seconds between camera frames; the host holds the last one (0: every frame, [0, 1])");
  sensing("--vision-latency", &c->sensing.vision_latency,
          "Seconds from a camera frame being taken to the host having it ([0, 1])");
  sensing("--frame-drop", &c->sensing.frame_drop,
          "Probability that a camera frame is lost (seeded; the log marks it unobserved, "
          "[0, 0.9])");
  cmd->add_option("--rf-latency", c->rf_latency,
                  "Seconds the radio link takes to deliver a command, whole frames ([0, 1]; "
                  "default: the field preset's, vss3v3 0.033)")
      ->excludes(preset);
  cmd->add_flag("--predict", c->predict,
                "Both ASMs predict ball and robots forward by the frame's age and the link's "
                "latency before deciding");
}

}  // namespace soty::app
