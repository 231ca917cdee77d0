#pragma once
// Who is R and who is O in a game log: the one rule every tool uses (the teacher, the label
// tool, `soty-train dataset` and `evaluate`). R is the first robot (lowest index k) of the
// home team, O the first robot of the other team; teams are 0 and 1.
#include <string>

#include "soty/io/gamelog.hpp"

namespace soty::rules {

struct Roles {
  int home = -1;      ///< robot index k of R in the log, 0 <= k < K
  int opponent = -1;  ///< robot index k of O in the log
};

/// R and O of the log whose header is `header`, R from team `home_team` (0 or 1). Throws
/// UsageError for another home_team, DataError naming `path` and /robot_team when either team
/// has no robot.
Roles HomeAndOpponent(const io::GameLogHeader& header, int home_team, const std::string& path);

}  // namespace soty::rules
