#pragma once
// A team's play as soty-play match and the match host take it (docs/team.md): its strategy,
// zone defense and set plays, and the controller made of them.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "soty/agent/agent.hpp"
#include "soty/team/controller.hpp"
#include "soty/team/set_plays.hpp"
#include "soty/team/strategy.hpp"
#include "soty/team/zone.hpp"

namespace soty::team {

/// Three a side in soty-play match (docs/team.md): each team's strategy and zone defense.
struct TeamPlayOptions {
  /// R's (team 0's) strategy by name (3-0-0, 1-1-1, 0-2-1 in the built-in file); "" = the
  /// baseline IndependentController (one ASM per robot, no team play).
  std::string strategy;
  std::string opponent_strategy;  ///< O's (team 1's); "" = the IndependentController
  Zone zone = Zone::kModified;           ///< R's zone defense
  Zone opponent_zone = Zone::kModified;  ///< O's
  bool set_plays = true;          ///< both teams with a strategy play set plays after restarts
  std::string set_plays_path;     ///< set-play file; "" = models/strategies/set-plays.json
  std::string strategies_path;    ///< strategies file; "" = models/strategies/strategies.json
  /// With TournamentOptions::team_size 3 only, the strategies (and not with
  /// TournamentOptions::controllers).
  bool IsValid(int team_size, bool controllers, std::string* why) const;
};

/// The strategies of `tp.strategies_path` (or the built-in file) for teams of `team_size`.
StrategyBook LoadStrategyBook(const TeamPlayOptions& tp, int team_size);
/// The strategy called `name` in `book` (read from tp's strategies file); UsageError naming
/// `flag`, the file and the strategies it has when there is none.
const Strategy& FindStrategy(const StrategyBook& book, const TeamPlayOptions& tp,
                                   const std::string& name, const std::string& flag);
/// tp's set plays (its file or the built-in one); nullopt when tp.set_plays is false.
std::optional<SetPlayBook> LoadSetPlays(const TeamPlayOptions& tp);
/// A team's controller as soty-play match makes it: ZoneController with `strategy`,
/// `zone` and `plays`, or the baseline IndependentController without a strategy. One
/// agent per robot, shape = [K].
std::unique_ptr<TeamController> MakeTeamController(
    const std::optional<Strategy>& strategy, Zone zone,
    const std::optional<SetPlayBook>& plays, std::vector<agent::Agent> agents);

}  // namespace soty::team
