#pragma once
// soty-label GAME.h5: the 2D replay and label tool (included by apps/label/main.cpp only).
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include "common/app_main.hpp"
#include "soty/core/error.hpp"
#include "soty/core/log.hpp"
#include "soty/label/keys.hpp"
#include "soty/label/tool.hpp"

namespace soty::labelapp {

inline std::string KeyMapText() {
  std::string s =
      "Keys (the window opens paused at frame 0; every completed edit is saved at once\n"
      "to GAME.labels.h5 beside the log):\n";
  for (const soty::label::KeyHelp& k : soty::label::KeyMap()) {
    s += "  " + k.keys + std::string(k.keys.size() < 20 ? 20 - k.keys.size() : 1, ' ') + k.action +
         "\n";
  }
  s += "\nThe class keys follow the labels file's classes (--classes): 1 sweep_ball, 2 block,\n"
       "3 guard, 4 keeper_out, 5 clear_wing; 0 is always none.\n";
  s += "\nWith --keys FILE: one key a line; a printable key is its character, the others are\n"
       "space left right pageup pagedown home end enter esc delete backspace; 'wait' is a\n"
       "display tick with no key. Each line is one display tick (1/60 s of playback at x1).\n";
  return s;
}

inline std::string DefaultAnnotator() {
  for (const char* var : {"SOTY_ANNOTATOR", "USER", "LOGNAME"}) {
    const char* v = std::getenv(var);
    if (v && *v) return v;
  }
  return "anonymous";
}

struct ReplayArgs {
  soty::label::LabelToolOptions tool;
  std::string classes;  ///< --classes, comma-separated
  bool trace = false;
};

/// The tool's flags on the app itself (no subcommand).
inline void AddReplay(CLI::App* app, ReplayArgs& a) {
  app->footer(KeyMapText());
  a.tool.annotator = DefaultAnnotator();
  app->add_option("log", a.tool.log_path, "Game log GAME.h5 (opened read-only)");
  app->add_option("--labels", a.tool.labels_path,
                  "Labels file to load and save (default: GAME.labels.h5 beside the log; give "
                  "another path when the log's folder is read-only)")
      ->type_name("FILE");
  app->add_option("--classes", a.classes,
                  "The labels file's classes, comma-separated, in value order (a new file gets "
                  "them; an existing one must have them; default: sweep_ball,block): of "
                  "sweep_ball, block, guard, keeper_out, clear_wing")
      ->type_name("NAME,NAME,...");
  app->add_option("--annotator", a.tool.annotator,
                  "Name written into every label you edit (default: $SOTY_ANNOTATOR, $USER)")
      ->type_name("NAME");
  app->add_option("--keys", a.tool.keys_path,
                  "Read keys from FILE (one a line) instead of a window; needs no display")
      ->type_name("FILE");
  app->add_option("--render", a.tool.render_dir, "Write every displayed frame as PNG into DIR")
      ->type_name("DIR");
  app->add_option("--key-delay", a.tool.key_delay,
                  "Seconds to wait after each key of --keys (pacing)")
      ->check(soty::app::InRange(0.0, 60.0));
  app->add_option("--frame", a.tool.start_frame, "Open at this frame instead of 0")
      ->check(soty::app::NonNegativeInteger());
  app->add_option("--scale", a.tool.window.view.pixels_per_metre, "Pixels per metre of the field")
      ->check(soty::app::InRange(100.0, 3000.0));
  app->add_flag("--trace", a.trace,
                "With --keys: print the state after every displayed frame to stdout");
}

inline int RunReplay(ReplayArgs& a) {
  if (a.tool.log_path.empty()) throw soty::UsageError("give a game log GAME.h5 (see --help)");
  if (!a.classes.empty()) {
    std::string why;
    a.tool.classes = soty::ClassSet::Parse(a.classes, &why);
    if (!a.tool.classes) throw soty::UsageError("--classes " + a.classes + ": " + why);
  }
  if (a.trace) {
    if (a.tool.keys_path.empty()) throw soty::UsageError("--trace needs --keys");
    a.tool.trace = &std::cout;
  }
  const auto result = soty::label::RunLabelTool(a.tool);
  soty::LogInfo(std::to_string(result.labels.intervals.size()) + " labels in " +
                result.labels_path + " (" + std::to_string(result.keys) + " keys, " +
                std::to_string(result.saves) + " saves)");
  if (result.mean_draw_ms > 0.0) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.2f ms", result.mean_draw_ms);
    soty::LogDebug(std::string("mean time to draw a window image: ") + buf);
  }
  return soty::app::kExitOk;
}

}  // namespace soty::labelapp
