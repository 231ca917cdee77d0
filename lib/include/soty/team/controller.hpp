#pragma once
// A team's controller: what one team of K robots decides each frame (three a side, issue 14).
// The game runner (game::RunGame with GameConfig::team_size > 1) and the match host show a
// controller the whole team's view of the field and send each robot the command of its own
// Decision. IndependentController (team/independent.hpp) is the baseline: one ASM per robot.
#include <optional>
#include <vector>

#include "soty/agent/agent.hpp"
#include "soty/features/play.hpp"
#include "soty/geometry/field.hpp"
#include "soty/geometry/vec2.hpp"
#include "soty/rules/roles.hpp"

namespace soty::team {

/// One frame as a team's host sees it, in the field frame.
struct TeamObservation {
  double time = 0.0;  ///< seconds since the game's start
  PlayState state = PlayState::kPlay;
  /// The restart being taken while state != kPlay (kick-off, penalty kick, free kick, free
  /// ball, goal kick, and the team taking it); nullopt in play.
  std::optional<Restart> restart;
  Vec2 ball;                    ///< metres
  std::vector<Pose> own;        ///< this team's robots in id order, shape = [K]; metres, radians
  std::vector<Pose> opponents;  ///< the other team's robots in id order, shape = [K'] (K' may be 0)
  int team = 0;                 ///< this team's index (0 or 1), as in Restart::team
  Side side = Side::kNegX;      ///< the goal this team defends
  FieldGeometry field;
  /// Seconds: how old this view is when the team's host acts on it (vision latency and the
  /// frames it was held; agent::Observation::age).
  double age = 0.0;
};

/// Index of the robot nearest to `ball` (the lowest index on a tie), -1 when there is none:
/// rules::NearestToBall, the rule the teacher's labels and the datasets of three a side use
/// for each robot's O too (soty/rules/roles.hpp).
using rules::NearestToBall;

/// Robot k's Observation for its own ASM (the one rule of who is O for each robot of a team;
/// every controller uses it): self = own[k]; its O (the opponent of the ten situation
/// variables and of the actions) is the opponent nearest to the ball this frame (ties: the
/// lowest id); with no opponents, has_opponent = false. k < own.size().
agent::Observation RobotObservation(const TeamObservation& observation, std::size_t k);

class TeamController {
 public:
  virtual ~TeamController();
  /// One control step; call once per frame, in time order. Returns one Decision per own robot,
  /// shape = [K], in the order of TeamObservation::own.
  virtual std::vector<agent::Decision> Step(const TeamObservation& observation) = 0;
  /// The same step into *decisions (its storage reused: the frame loop's, every frame).
  virtual void StepInto(const TeamObservation& observation, std::vector<agent::Decision>* decisions) {
    *decisions = Step(observation);
  }
  /// Forget all history (velocity estimates, held actions), e.g. after a placement.
  virtual void Reset() = 0;
};

}  // namespace soty::team
