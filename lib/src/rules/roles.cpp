#include "soty/rules/roles.hpp"

#include "soty/core/error.hpp"

namespace soty::rules {

Roles HomeAndOpponent(const io::GameLogHeader& header, int home_team, const std::string& path) {
  if (home_team != 0 && home_team != 1)
    throw UsageError("the home team must be 0 or 1 (got " + std::to_string(home_team) + ")");
  Roles r;
  for (int k = 0; k < header.num_robots(); ++k) {
    const int team = header.robot_team[static_cast<std::size_t>(k)];
    if (team == home_team && r.home < 0) r.home = k;
    if (team == 1 - home_team && r.opponent < 0) r.opponent = k;
  }
  if (r.home < 0)
    throw DataError(path, "/robot_team", "no robot of home team " + std::to_string(home_team));
  if (r.opponent < 0)
    throw DataError(path, "/robot_team",
                    "no robot of opponent team " + std::to_string(1 - home_team) +
                        " (the situation variables need an opponent)");
  return r;
}

}  // namespace soty::rules
