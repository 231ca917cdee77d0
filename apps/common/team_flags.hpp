#pragma once
// The team-play files' flags (the set plays, whether to play them, the strategies), shared by
// `soty-play match` and `soty-play host` so that both take them alike (docs/team.md).
#include <string>

#include <CLI/CLI.hpp>

#include "soty/game/tournament.hpp"

namespace soty::app {

/// --set-plays FILE, --no-set-plays (into *no_set_plays; `who` says whose set plays it turns
/// off) and --strategies FILE, into `tp`.
inline void AddTeamFileFlags(CLI::App* cmd, team::TeamPlayOptions* tp, bool* no_set_plays,
                             const std::string& who) {
  CLI::Option* set_plays_file =
      cmd->add_option(
             "--set-plays", tp->set_plays_path,
             "Set-play rules file (default: the built-in models/strategies/set-plays.json)")
          ->type_name("FILE");
  cmd->add_flag("--no-set-plays", *no_set_plays, who + " no set plays")->excludes(set_plays_file);
  cmd->add_option("--strategies", tp->strategies_path,
                  "Strategies file (default: the built-in models/strategies/strategies.json)")
      ->type_name("FILE");
}

}  // namespace soty::app
