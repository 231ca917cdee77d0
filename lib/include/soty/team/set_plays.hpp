#pragma once
// Set-position plays (Shim, Kim et al. 1997, section 6.3): after a foul the referee places
// ball and robots, and each robot then follows an if-then rule for the restart: go to a point,
// then run an action. The rules are data (models/strategies/set-plays.json, docs/team.md).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "soty/agent/action.hpp"
#include "soty/features/play.hpp"
#include "soty/team/roles.hpp"

namespace soty::team {

/// The restarts a set play answers are the referee's (soty::RestartKind, features/play.hpp):
/// "kick-off", "penalty", "free-kick", "free-ball", "goal-kick" in the file.
std::string_view RestartName(RestartKind restart);
std::optional<RestartKind> RestartFromName(std::string_view name);

/// Who takes the restart, from the team's point of view (a free ball has no taker: kAny).
enum class Taker : int { kUs = 0, kThem = 1, kAny = 2 };
std::string_view TakerName(Taker taker);  ///< "us", "them", "any"
std::optional<Taker> TakerFromName(std::string_view name);
/// Who takes `restart` for the team with index `team` (0 or 1): kAny for a free ball.
Taker TakerOf(const Restart& restart, int team);

/// What a point of a set play is measured from.
enum class Anchor : int { kField = 0, kBall = 1, kOwnGoal = 2 };
std::string_view AnchorName(Anchor anchor);  ///< "field", "ball", "own-goal"
std::optional<Anchor> AnchorFromName(std::string_view name);

/// What the robot does once at its point.
enum class Then : int {
  kHold = 0,   ///< stay at the point
  kZone = 1,   ///< what the zone controller gives it (as a robot with no move)
  kShoot = 2,  ///< the ASM's actions, run as agent::ActionCommand
  kInterceptBall = 3,
  kPositionToShoot = 4,
  kSweepBall = 5,
  kBlock = 6,
};
/// "hold", "zone", or the action's name (agent::ActionName).
std::string_view ThenName(Then then);
std::optional<Then> ThenFromName(std::string_view name);
/// The ASM action of kShoot..kBlock, kUnknown for hold and zone.
agent::ActionId ThenAction(Then then);
/// True for the actions that go for the ball (shoot, intercept, position_to_shoot, sweep):
/// at most one robot of a set play may have one.
bool ThenChasesBall(Then then);

/// One robot's rule: the `index`-th robot of the team with role `role` (in strategy order).
struct SetPlayMove {
  Role role = Role::kStriker;
  int index = 0;            ///< 0 = the first robot with this role
  Anchor anchor = Anchor::kField;
  /// Offset from the anchor in own-frame fractions of the field (u along the length towards
  /// the opponent, v across), so the rules work on both presets.
  Vec2 at;
  Then then = Then::kZone;
};

/// The rule for one restart: if `restart` and `taker`, then `moves`, for `seconds` after play
/// resumes (then the zone controller takes over again).
struct SetPlay {
  RestartKind restart = RestartKind::kKickoff;
  Taker taker = Taker::kAny;
  double seconds = 2.0;          ///< s, > 0
  std::vector<SetPlayMove> moves;  ///< robots with no move keep the zone controller's choice
  std::string why;                 ///< the reason, as the file gives it
  /// The move for robot `robot` of `strategy` (its role and its rank among robots of that
  /// role), or nullptr.
  const SetPlayMove* MoveFor(const Strategy& strategy, int robot) const;
};

struct SetPlayBook {
  std::vector<SetPlay> plays;
  /// The play for this restart and taker: an exact taker match first, then one for kAny;
  /// nullptr when the file has none.
  const SetPlay* Select(RestartKind restart, Taker taker) const;
};

/// The move's point in the field frame (metres) for the team defending `side`, the ball at
/// `ball` (field frame), clipped into the playing area `inset` metres from the walls.
/// `mirrored`: the move of the play's mirror image across the own goal's axis (v -> -v).
Vec2 MovePoint(const FieldGeometry& field, Side side, const SetPlayMove& move, Vec2 ball,
               double inset, bool mirrored = false);

/// Metres: the least distance between two of the team's robots on their way to the play's
/// points, each going straight from where it stands (`own`, field frame, shape = [K], in
/// strategy order) to its MovePoint at the same fraction of its way; a robot without a move
/// or with `then` zone stays where it is. Infinity for fewer than two robots.
double SetPlayClearance(const FieldGeometry& field, Side side, const SetPlay& play,
                        const Strategy& strategy, const std::vector<Pose>& own, Vec2 ball,
                        double inset, bool mirrored);

/// Whether the team plays `play` as its mirror image (MovePoint's `mirrored`): when the image
/// keeps the robots farther apart on their ways (SetPlayClearance), else as written. The
/// choice depends on the robots' places only, and a scene's mirror image chooses the mirror
/// image, so a team plays the same on either side of the field whatever the placement's
/// own symmetry (the referee's rows are the same y for both teams, the mirror image x -> -x
/// of the field, while a team's own frame is the field turned half a turn: a sideways point
/// as written then lay beyond a teammate for the team at -x only; docs/team.md).
bool MirrorSetPlay(const FieldGeometry& field, Side side, const SetPlay& play,
                   const Strategy& strategy, const std::vector<Pose>& own, Vec2 ball, double inset);

/// Parses a set-play file (JSON, docs/team.md). Throws DataError naming `path` and the JSON
/// pointer of the bad field: unknown names, a non-positive duration, two plays for the same
/// restart and taker, two moves for the same robot, or more than one ball-chasing move in a
/// play.
SetPlayBook ParseSetPlays(const std::string& text, const std::string& path);
SetPlayBook ReadSetPlays(const std::string& path);
/// The shipped rules (models/strategies/set-plays.json, compiled in).
const SetPlayBook& BuiltinSetPlays();
inline constexpr std::string_view kBuiltinSetPlaysPath = "models/strategies/set-plays.json";

}  // namespace soty::team
