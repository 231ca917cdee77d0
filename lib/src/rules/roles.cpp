#include "soty/rules/roles.hpp"

#include <algorithm>
#include <string_view>

#include "soty/core/error.hpp"
#include "soty/io/labels.hpp"
#include "soty/rules/stoppages.hpp"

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

int NearestToBall(std::span<const Pose> robots, Vec2 ball) {
  int best = -1;
  double best_d2 = 0.0;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const double d2 = (robots[i].position - ball).SquaredNorm();
    if (best < 0 || d2 < best_d2) {
      best = static_cast<int>(i);
      best_d2 = d2;
    }
  }
  return best;
}

std::vector<int> TeamRobots(const io::GameLogHeader& header, int team) {
  std::vector<int> out;
  for (int k = 0; k < header.num_robots(); ++k)
    if (header.robot_team[static_cast<std::size_t>(k)] == team) out.push_back(k);
  return out;
}

RobotTracks TracksOf(const io::GameLog& log, int home_robot, const std::string& path) {
  const int k = log.header.num_robots();
  if (home_robot < 0 || home_robot >= k)
    throw UsageError("home robot index " + std::to_string(home_robot) +
                     " is not a robot of the log (it has " + std::to_string(k) + ")");
  const int home_team = log.header.robot_team[static_cast<std::size_t>(home_robot)];
  const std::vector<int> others = TeamRobots(log.header, 1 - home_team);
  if (others.empty())
    throw DataError(path, "/robot_team",
                    "no robot of opponent team " + std::to_string(1 - home_team) +
                        " (the situation variables need an opponent)");
  const auto n = static_cast<std::size_t>(log.num_frames());
  RobotTracks t;
  t.home.resize(n);
  t.opponent.resize(n);
  t.opponent_robot.resize(n);
  t.segment_starts = PlacementStarts(log);
  std::vector<Pose> candidates(others.size());
  for (std::size_t i = 0; i < n; ++i) {
    const auto f = static_cast<std::int64_t>(i);
    t.home[i] = log.robot(f, home_robot);
    for (std::size_t j = 0; j < others.size(); ++j) candidates[j] = log.robot(f, others[j]);
    const int o = others[static_cast<std::size_t>(NearestToBall(candidates, log.ball[i]))];
    t.opponent_robot[i] = o;
    t.opponent[i] = log.robot(f, o);
    if (i > 0 && o != t.opponent_robot[i - 1]) t.segment_starts.push_back(i);
  }
  std::sort(t.segment_starts.begin(), t.segment_starts.end());
  t.segment_starts.erase(std::unique(t.segment_starts.begin(), t.segment_starts.end()),
                         t.segment_starts.end());
  return t;
}

std::string RobotLabelsPath(const std::string& log_path, const io::GameLogHeader& header,
                            int home_robot) {
  const std::string own = io::LabelsPathFor(log_path);
  if (home_robot < 0 || home_robot >= header.num_robots())
    throw UsageError("home robot index " + std::to_string(home_robot) +
                     " is not a robot of the log (it has " + std::to_string(header.num_robots()) +
                     ")");
  const int team = header.robot_team[static_cast<std::size_t>(home_robot)];
  const std::vector<int> mates = TeamRobots(header, team);
  if (!mates.empty() && mates.front() == home_robot) return own;
  const std::string_view ext = ".labels.h5";
  return own.substr(0, own.size() - ext.size()) + ".robot" + std::to_string(home_robot) +
         std::string(ext);
}

std::string LogPathOfLabels(const std::string& path) {
  const std::string_view ext = ".labels.h5";
  if (path.size() <= ext.size() || !path.ends_with(ext)) return "";
  std::string stem = path.substr(0, path.size() - ext.size());
  // GAME.robotK: the robot's part goes too.
  if (const std::size_t dot = stem.rfind(".robot"); dot != std::string::npos) {
    const std::string digits = stem.substr(dot + 6);
    if (!digits.empty() &&
        std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
      stem.resize(dot);
  }
  return stem + ".h5";
}

}  // namespace soty::rules
