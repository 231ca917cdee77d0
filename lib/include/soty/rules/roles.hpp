#pragma once
// Who is R and who is O in a game log: the one rule every tool uses (the teacher, the label
// tool, `soty-train dataset` and `evaluate`, and the teams' intervention modules). One on one,
// R is the first robot (lowest index k) of the home team and O the first robot of the other
// team; teams are 0 and 1. Three a side (docs/team.md), every robot of the home team is an R
// of its own, and each R's O is, frame by frame, the opponent nearest to the ball
// (NearestToBall: team::RobotObservation's rule, so what the teacher labels and a dataset
// holds is what each robot's intervention module sees in play). With one opponent that is
// the opponent, so one-on-one logs read as before.
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "soty/geometry/vec2.hpp"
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

/// Index of the robot nearest to `ball` (the lowest index on a tie), -1 when there is none.
/// robots: shape = [K], metres.
int NearestToBall(std::span<const Pose> robots, Vec2 ball);

/// The robots (indices k of the log, in order) of team `team` (0 or 1); shape = [K_team].
std::vector<int> TeamRobots(const io::GameLogHeader& header, int team);

/// Home robot `home_robot`'s R and O tracks (the pose at every frame, shape = [N]): O at
/// frame i is the robot of the other team nearest to the ball at frame i (NearestToBall),
/// and `segment_starts` (velocities never reach back past one: ComputeSituationTrack) are
/// the referee's placements (PlacementStarts) and the frames where O becomes another robot,
/// as the agent's velocity estimates restart when its O jumps (agent::Agent). Throws
/// UsageError when `home_robot` is not a robot of the log, DataError naming `path` and
/// /robot_team when the other team has no robot.
struct RobotTracks {
  std::vector<Pose> home;                   ///< shape = [N], metres, radians
  std::vector<Pose> opponent;               ///< shape = [N], the frame's O
  std::vector<int> opponent_robot;          ///< shape = [N], index k of the frame's O
  std::vector<std::size_t> segment_starts;  ///< sorted frames, placements first as given
};
RobotTracks TracksOf(const io::GameLog& log, int home_robot, const std::string& path);

/// Where home robot `home_robot`'s labels of the log at `log_path` live: the log's own labels
/// file (io::LabelsPathFor, GAME.labels.h5) for R of HomeAndOpponent (the first home robot,
/// the one robot one on one), GAME.robotK.labels.h5 beside it for every other robot k.
std::string RobotLabelsPath(const std::string& log_path, const io::GameLogHeader& header,
                            int home_robot);

/// The log a labels file of RobotLabelsPath belongs to (GAME.labels.h5 and
/// GAME.robotK.labels.h5 -> GAME.h5); "" when `path` is no labels file's name.
std::string LogPathOfLabels(const std::string& path);

}  // namespace soty::rules
