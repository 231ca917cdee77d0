#pragma once
// Where the referee puts ball and robots for each restart (MiroSot / VSS rules, simplified;
// docs/rules-and-robots.md "Fouls"): the one placement rule that the simulator's referee, the
// built-in referee of `soty-play serve` and the match host's answer to the league referee's
// fouls (VSSRef_Placement) all use. Pure geometry: no jitter (the simulator's referee adds its
// hand-placement jitter), no world.
//
// One robot a team (one-on-one) keeps the original placements exactly. With K >= 2 robots a
// team, each robot has a placement slot by its id: id 0 is the taker (the robot at the ball:
// the kicker of a kick-off, penalty kick or free kick, the one nearest a free ball), id K-1
// the goal-keeper (in its goal area; it takes its team's goal kick), the ids between are
// supporters. A team controller may rely on these slots right after a placement, nothing else.
#include <array>
#include <vector>

#include "soty/features/play.hpp"
#include "soty/geometry/field.hpp"
#include "soty/geometry/vec2.hpp"

namespace soty::rules {

/// The lengths a placement keeps (the referee's, rules::RefereeDef; the world's robot size).
struct PlacementGeometry {
  double kickoff_distance = 0.09;    ///< metres from the ball to a kicker's centre
  double free_ball_distance = 0.15;  ///< metres from the ball to each robot taking a free ball
  double robot_size = 0.075;         ///< metres, side of the square robot
};

/// One robot to place: its team (0, 1) and its id within the team.
struct RobotSlot {
  int team = 0;
  int id = 0;
};

struct Placement {
  Vec2 ball;                 ///< metres
  std::vector<Pose> robots;  ///< in the order of the robots given, shape = [N]
};

/// The free-ball spots of the field (metres): one per quarter, (+-length/4, +-width/4), in
/// the order (-,-), (+,-), (+,+), (-,+).
std::array<Vec2, 4> FreeBallSpots(const FieldGeometry& field);
/// The spot of FreeBallSpots nearest to `p` (the first on a tie).
Vec2 NearestFreeBallSpot(const FieldGeometry& field, Vec2 p);

/// Ball and robot poses for `restart` (Restart::team takes it; -1 for a free ball). sides[t]
/// is the goal team t defends; `where` is where the ball was (a free ball goes to the spot
/// nearest to it; the other restarts have fixed spots). Robots face the ball, a goal-keeper
/// away from its goal. Throws UsageError for a restart without a valid team (kick-off,
/// penalty, free kick and goal kick need 0 or 1) or a robot of another team.
Placement PlaceRestart(const FieldGeometry& field, std::array<Side, 2> sides,
                       const std::vector<RobotSlot>& robots, const Restart& restart, Vec2 where,
                       const PlacementGeometry& geometry);

/// The restart a placement event of a log or a referee names, and the other way round.
RestartKind RestartOf(EventKind kind);  ///< UsageError for kGoal and kEnd
EventKind EventOf(RestartKind kind);

}  // namespace soty::rules
