#pragma once
// The zone defenses of Shim, Kim et al. 1997, section 6.2, as pure assignment logic: each
// frame every robot of the team gets a task from the strategy's areas, the ball and the
// robots' poses. The team controllers (soty/team/zone_controller.hpp) turn tasks into robot
// commands. See docs/team.md.
//
// Plain zone defense: a robot acts only when the ball is in its area, otherwise it holds its
// area's home spot. No coordination: when the ball lies where two areas overlap both act
// (the paper's collisions on a boundary), and when the ball is in nobody's area nobody moves.
//
// Modified zone defense: the robot in whose area the ball is (the one nearest the ball when
// several areas hold it, the current owner kept while its area still does) has the priority
// of action selection, and only it goes for the ball; when no area holds the ball the
// nearest robot that is not the goal-keeper takes it; a ball in the own goal area is always
// the goal-keeper's (a second robot there is a penalty kick). The others choose tasks that do not
// conflict: the goal-keeper guards its goal line; a defender stands between the ball and its
// goal (keeping clear of the ball and out of the owner's path, outside the goal area); everyone
// else moves to a free place in its own area, out of the owner's path (outside the own penalty
// area). When the owner has been on the ball for `relief_time` without moving it on by
// `blocked_ball_distance` (blocked, the paper's stall), it keeps the priority and the nearest
// other field robot comes to support it (support_distance from the ball, out of its path).
#include <string>
#include <string_view>
#include <optional>
#include <vector>

#include "soty/geometry/field.hpp"
#include "soty/team/roles.hpp"

namespace soty::team {

enum class Zone : int { kPlain = 0, kModified = 1 };
std::string_view ZoneName(Zone zone);  ///< "plain", "modified"
std::optional<Zone> ZoneFromName(std::string_view name);

/// What a robot does this frame.
enum class Task : int {
  kPlay = 0,    ///< its own ASM (internal motive, intervention): it has the ball
  kSweep = 1,   ///< the goal-keeper with the ball: sweep_ball, out towards the opponent
  kHold = 2,    ///< go to (and wait at) `target`: the home spot of its area
  kGuard = 3,   ///< the goal-keeper without the ball: stand on its goal line facing the ball
  kBlock = 4,   ///< go to `target`, between ball and own goal, clear of the ball
  kFree = 5,    ///< go to `target`, a free place
};
std::string_view TaskName(Task task);
/// True for the tasks that go for the ball (kPlay, kSweep).
constexpr bool TaskChasesBall(Task task) { return task == Task::kPlay || task == Task::kSweep; }

struct Assignment {
  Task task = Task::kHold;
  Vec2 target;  ///< metres, field frame; meaningful for kHold, kGuard, kBlock, kFree
};

/// What the assignment looks at, in the field frame.
struct TeamView {
  FieldGeometry field;
  Side side = Side::kNegX;  ///< the goal the team defends
  double time = 0.0;        ///< seconds
  Vec2 ball;                ///< metres
  Vec2 ball_velocity;       ///< m/s
  std::vector<Pose> own;        ///< shape = [team size]: metres, radians
  std::vector<Pose> opponents;  ///< shape = [K] (any number, 0 in solo play)
};

struct ZoneParams {
  /// Metres: a blocking or free robot keeps at least this far from the ball (it must not
  /// become a second chaser).
  double ball_clearance = 0.15;
  /// Metres from the own goal line to the goal-keeper's guard line (inside the field).
  double guard_depth = 0.06;
  /// Metres: the block point lies at least this far from the own goal centre.
  double block_min_distance = 0.18;
  /// Metres: the owner is blocked while the ball stays this close to where it lay when the
  /// owner came onto it (low progress, though owner and ball may shake on the spot).
  double blocked_ball_distance = 0.05;
  /// Metres: the owner is "on" the ball within this distance of it.
  double owner_near = 0.15;
  /// Seconds the owner must be on the ball without moving it on before a teammate comes to
  /// support it.
  double relief_time = 1.5;
  /// Metres from the ball to the supporter's point.
  double support_distance = 0.25;
  /// Metres: a new free place replaces the current one only if it scores this much better.
  double free_hysteresis = 0.05;
  /// Metres: a robot's half size plus this from the walls bounds every target.
  double wall_inset = 0.06;
  /// Metres: a ball within this of the own goal area is the goal-keeper's (a second robot
  /// following it in is a penalty kick: the referee's goal-area rule).
  double keeper_margin = 0.06;
  /// Metres: a robot other than the goal-keeper keeps its centre this far outside the own
  /// goal area (modified zone defense; ZoneController clips its destinations).
  double goal_area_clearance = 0.03;
  /// Metres: a non-owner's block point or free place keeps this far from the owner's path
  /// (owner -> ball -> the opponent's goal centre).
  double path_clearance = 0.15;
  /// Metres: the goal-keeper gives way (modified zone defense; ZoneController): on its sweep
  /// or guard it steers round (IR obstacle avoidance) a teammate whose centre lies within
  /// this of the next `yield_look_ahead` of its way.
  double yield_clearance = 0.12;
  /// Metres of the goal-keeper's way checked for a teammate.
  double yield_look_ahead = 0.2;
  /// m/s: it does not give way while the ball comes at the own goal faster than this.
  double yield_ball_speed = 0.1;
  bool IsValid(std::string* why) const;
};

/// The robots whose area holds the ball (indices into view.own, ascending).
std::vector<int> BallAreaRobots(const Strategy& strategy, const TeamView& view);

/// Plain zone defense: kPlay (kSweep for the goal-keeper) for every robot whose area holds
/// the ball, kHold at its home spot for the others. shape = [team size].
std::vector<Assignment> AssignPlain(const Strategy& strategy, const TeamView& view);

/// Modified zone defense; keeps the owner, the relief timer and the free places between
/// frames (call once per frame in time order; Reset after a placement).
class ModifiedZone {
 public:
  explicit ModifiedZone(ZoneParams params = {});
  /// shape = [team size]; exactly one robot has a ball-chasing task while the ball is
  /// playable (none when it is not).
  std::vector<Assignment> Assign(const Strategy& strategy, const TeamView& view);
  void Reset();
  int owner() const { return owner_; }  ///< robot index, -1 before the first frame
  const ZoneParams& params() const { return params_; }

 private:
  ZoneParams params_;
  int owner_ = -1;
  double still_since_ = -1.0;  ///< seconds; -1 while the ball moves on or the owner is away
  Vec2 still_ball_;            ///< metres: the ball when still_since_ began
  std::vector<Vec2> free_;     ///< current free place per robot
  std::vector<bool> has_free_;
};

/// The goal-keeper's guard point: guard_depth in front of the own goal centre, at the ball's
/// y clamped to the goal mouth less half a robot. Field frame, metres.
Vec2 GuardPoint(const FieldGeometry& field, Side side, Vec2 ball, const ZoneParams& params,
                double robot_size);
/// The block point of a non-owner: on the own goal centre -> ball line, block_min_distance
/// or more from the goal centre and ball_clearance or more short of the ball (nullopt when
/// the ball is too near the goal for both). Field frame, metres.
std::optional<Vec2> ZoneBlockPoint(const FieldGeometry& field, Side side, Vec2 ball,
                                   const ZoneParams& params);
/// True when `p` (metres) lies in the own goal area of the team defending `side` grown by
/// `margin` metres on its open sides (the referee's goal area, FieldGeometry::InGoalArea, for
/// margin 0).
bool NearGoalArea(const FieldGeometry& field, Side side, Vec2 p, double margin);
/// `p` moved to the nearest point `clearance` outside the own goal area (p itself when it is
/// that far out already). Field frame, metres.
Vec2 OutOfGoalArea(const FieldGeometry& field, Side side, Vec2 p, double clearance);
/// Where a robot other than the goal-keeper at `from` heads for `to` (field frame, metres)
/// without crossing the own goal area grown by `clearance`: `to` when the straight way is
/// clear; from inside it the nearest way out; else the grown area's corner on its side.
Vec2 AroundGoalArea(const FieldGeometry& field, Side side, Vec2 from, Vec2 to, double clearance);
/// Metres from `p` to the owner's path: the segments owner -> ball -> the opponent's goal
/// centre (the team defends `side`).
/// The teammate (index into `own`, not `self`) whose centre lies within `clearance` of the
/// first `look_ahead` metres of the straight way from own[self] to `to`, ahead of own[self]
/// (the nearest such; -1 when there is none). Metres, field frame.
int TeammateInWay(const std::vector<Pose>& own, int self, Vec2 to, double clearance,
                  double look_ahead);
double DistanceToOwnerPath(const FieldGeometry& field, Side side, Vec2 owner, Vec2 ball, Vec2 p);

}  // namespace soty::team
