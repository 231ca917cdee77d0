#include "soty/team/play_options.hpp"

#include "soty/core/error.hpp"
#include "soty/team/independent.hpp"
#include "soty/team/zone_controller.hpp"

namespace soty::team {

bool TeamPlayOptions::IsValid(int team_size, bool controllers, std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  const bool strategies = !strategy.empty() || !opponent_strategy.empty();
  if (team_size == 1 && strategies)
    return fail("`strategy` and `opponent_strategy` need `team_size` 3");
  if (controllers && strategies)
    return fail("`strategy` and `opponent_strategy` make the controllers: not with controllers");
  return true;
}

StrategyBook LoadStrategyBook(const TeamPlayOptions& tp, int team_size) {
  return tp.strategies_path.empty() ? BuiltinStrategies()
                                    : ReadStrategies(tp.strategies_path, team_size);
}

const Strategy& FindStrategy(const StrategyBook& book, const TeamPlayOptions& tp,
                                   const std::string& name, const std::string& flag) {
  const Strategy* found = book.Find(name);
  if (!found) {
    const std::string file =
        tp.strategies_path.empty() ? std::string(kBuiltinStrategiesPath) : tp.strategies_path;
    throw UsageError(flag + ": '" + name + "' is not a strategy of " + file + " (" +
                     book.Names() + ")");
  }
  return *found;
}

std::optional<SetPlayBook> LoadSetPlays(const TeamPlayOptions& tp) {
  if (!tp.set_plays) return std::nullopt;
  return tp.set_plays_path.empty() ? BuiltinSetPlays() : ReadSetPlays(tp.set_plays_path);
}

std::unique_ptr<TeamController> MakeTeamController(
    const std::optional<Strategy>& strategy, Zone zone,
    const std::optional<SetPlayBook>& plays, std::vector<agent::Agent> agents) {
  if (!strategy) return std::make_unique<IndependentController>(std::move(agents));
  ZoneControllerConfig zc;
  zc.strategy = *strategy;
  zc.zone = zone;
  zc.set_plays = plays;
  return std::make_unique<ZoneController>(std::move(zc), std::move(agents));
}

}  // namespace soty::team
