#pragma once
// The referee (MiroSot rules, simplified; docs/simulator.md):
// kick-off placement (first kick-off by `first_kickoff_team`, then the conceding team after a
// goal), goal detection (the whole ball past the goal line inside the goal mouth), free ball
// when the ball makes no progress for `stuck_time`, and the game clock. Teams keep their
// sides for the whole game (no half time). With `fouls` (three a side) it also calls the
// goal-area fouls: penalty kick, free kick and goal kick (docs/rules-and-robots.md "Fouls"). Every
// placement is rules::PlaceRestart's (placement.hpp), plus the hand-placement jitter.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "soty/core/hash.hpp"
#include "soty/core/options.hpp"
#include "soty/core/random.hpp"
#include "soty/features/play.hpp"
#include "soty/geometry/field.hpp"
#include "soty/geometry/vec2.hpp"
#include "soty/rules/placement.hpp"

namespace soty::rules {

/// Whether a game of `team_size` robots a side has the goal-area fouls called
/// (RefereeDef::fouls): three a side does, one on one does not. soty-play match's games
/// (game::GameConfig::SetTeamSize) and the live host's self-referee take it from here.
inline bool FoulsCalled(int team_size) { return team_size > 1; }

struct RefereeDef {
  double duration = 300.0;      ///< seconds of game time (the paper's 5-minute game)
  double restart_pause = 0.25;  ///< seconds robots are held still after a placement
  double stuck_time = 10.0;     ///< seconds without progress before a free ball (MiroSot: 10 s)
  double stuck_radius = 0.05;   ///< metres the ball must move to count as progress
  double kickoff_distance = 0.09;   ///< metres from the ball to the kicker's centre
  double free_ball_distance = 0.15; ///< metres from the ball to each robot's centre
  int first_kickoff_team = 0;   ///< 0 or 1
  /// Robots are placed by hand: each placed robot is off by up to this (uniform, per axis;
  /// the ball is placed exactly). 0 places exactly. Seeded by `seed`, so that games with
  /// different seeds differ even without observation noise.
  double placement_jitter = 0.01;   ///< metres
  double heading_jitter = 0.05;     ///< radians, the same for the robots' headings
  /// Solo play (one team only): every kick-off places the ball and the lone robot at random
  /// spots (uniform, solo_margin from the walls, the robot at least solo_min_gap from the
  /// ball, any heading) instead of the centre kick-off, which is a straight shot at the open
  /// goal. false = the centre kick-off in solo play too.
  bool solo_scatter = true;
  double solo_margin = 0.15;        ///< metres from the side and end walls
  double solo_min_gap = 0.25;       ///< metres between the ball and the robot's centre
  std::uint64_t seed = 0;           ///< seeds the placement jitter and the solo spots
  /// The goal-area fouls (docs/rules-and-robots.md "Fouls"; three-a-side games turn them on): in
  /// play, with the ball in team D's goal area and two or more of D's robots in it, a penalty
  /// kick for the other team; three or more of D's robots in D's penalty area for
  /// crowd_time, a free kick for the other team; the ball in D's goal area for
  /// goal_kick_time, a goal kick for D. false: none of them (one on one, as before).
  bool fouls = false;
  double crowd_time = 1.0;       ///< seconds, with `fouls`
  double goal_kick_time = 3.0;   ///< seconds, with `fouls`
  /// Feeds every field into `h` (the configuration UUID of a log), as its table
  /// (soty::opt::Table, below) says: a field missing from the table fails to compile.
  void Hash(Hasher& h) const;
  bool IsValid(std::string* why) const;
};

/// What the referee knows of the game it judges beyond RefereeDef.
struct PitchDef {
  FieldGeometry field;
  double frame_period = 1.0 / 60.0;  ///< seconds per frame
  double robot_size = 0.075;         ///< metres, side of the square robot
  double ball_radius = 0.02135;      ///< metres
};

/// One frame as the referee sees it: plain state from a simulator's truth or a vision feed.
struct PitchState {
  /// Frames since the source started (a source may serve several games in turn: the
  /// referee counts a game's frames from its first Update).
  std::int64_t frame = 0;
  Vec2 ball;                     ///< metres
  std::vector<Pose> robots;      ///< shape = [N], metres / radians
  std::vector<RobotSlot> slots;  ///< shape = [N]: each robot's team and id
};

/// The referee's hands: how its placements are carried out (a teleport in the simulator,
/// Replacement packets to FIRASim, a request to a person). Robot k is PitchState::robots[k].
class Hands {
 public:
  virtual ~Hands();
  virtual void PlaceBall(Vec2 position) = 0;             ///< metres
  virtual void PlaceRobot(int k, const Pose& pose) = 0;  ///< metres, radians
  /// While held, every robot stands still (the referee is placing or waiting).
  virtual void SetHeld(bool held) = 0;
};

/// The lengths a placement by these rules keeps: the referee's distances, the robots' size.
PlacementGeometry PlacementGeometryOf(const RefereeDef& def, double robot_size);

class Referee {
 public:
  /// sides: the goal each team defends. The robots belong to teams by PitchState::slots; a
  /// team with no robot (solo play) never kicks off.
  Referee(const RefereeDef& def, const PitchDef& pitch, std::array<Side, 2> sides);

  /// Frames in the game: round(duration / frame_period).
  std::int64_t num_frames() const { return num_frames_; }
  /// Call once per frame before the host observes it, with the frame's state. The game's
  /// frames count from the first call (a world may serve several games in turn: soty-play
  /// serve --games); events() carry those frames. Places robots and ball (kick-off, free ball)
  /// through `hands`, detects goals and the stuck ball, runs the clock. Appends new events to
  /// events().
  void Update(const PitchState& state, Hands& hands);

  /// kKickoff while a kick-off is placed and held, kFreeBall while any other restart is
  /// (restart() says which), kPlay in play.
  PlayState state() const { return state_; }
  /// The restart being placed or held (kick-off, penalty kick, ...), nullopt in play.
  const std::optional<Restart>& restart() const { return restart_; }
  bool finished() const { return finished_; }  ///< true once the kEnd event is out
  const std::array<int, 2>& score() const { return score_; }
  const std::vector<Event>& events() const { return events_; }
  /// Free-ball spots of the field (metres): one per quarter.
  const std::array<Vec2, 4>& free_ball_spots() const { return spots_; }

 private:
  Pose Jitter(const Pose& p) const;

 public:

  /// Where a kick-off puts ball and robots: the kicker just behind the ball in its half,
  /// the other team's robot in its half outside the centre circle, both facing the ball
  /// (give or take the placement jitter).
  /// Returns the placement (ball and every robot of `state`), carried out through `hands`.
  Placement PlaceKickoff(const PitchState& state, Hands& hands, int kicker) const;
  /// Free ball: the ball at the spot nearest to `ball`, each robot free_ball_distance from it
  /// on its own side, facing it (give or take the placement jitter).
  Placement PlaceFreeBall(const PitchState& state, Hands& hands, Vec2 ball) const;
  /// Any restart (PlaceRestart with the referee's distances, the placement jitter; a solo
  /// kick-off scatters as PlaceKickoff). `where`: the ball's position at the stoppage.
  /// Returns the placement carried out through `hands`.
  Placement Place(const PitchState& state, Hands& hands, const Restart& restart,
                  Vec2 where) const;
  /// The referee's and world's lengths for rules::PlaceRestart.
  PlacementGeometry placement_geometry() const;

 private:
  enum class Pending { kNone, kKickoff, kFreeBall, kFoul };
  // The foul called this frame in play, if any (with `fouls`).
  std::optional<Restart> CallFoul(const PitchState& state);
  RefereeDef def_;
  PitchDef pitch_;
  std::array<Side, 2> sides_;
  std::array<Vec2, 4> spots_;
  std::int64_t num_frames_ = 0;
  std::int64_t pause_frames_ = 0;
  std::int64_t stuck_frames_ = 0;
  std::array<bool, 2> present_{};  // which teams have a robot
  bool started_ = false;
  std::int64_t start_frame_ = 0;  // PitchState::frame at the first Update
  bool finished_ = false;
  PlayState state_ = PlayState::kKickoff;
  Pending pending_ = Pending::kNone;
  int pending_kicker_ = 0;
  std::int64_t hold_until_ = 0;
  Vec2 anchor_;
  std::int64_t anchor_frame_ = 0;
  std::array<int, 2> score_{};
  Restart pending_foul_;
  std::optional<Restart> restart_;
  std::int64_t crowd_frames_ = 0, goal_kick_frames_ = 0;  // from crowd_time, goal_kick_time
  std::array<std::int64_t, 2> crowded_{};    // frames each team has crowded its penalty area
  std::array<std::int64_t, 2> ball_in_area_{};  // frames the ball has been in each goal area
  mutable Rng rng_;
  std::vector<Event> events_;
};

}  // namespace soty::rules

namespace soty {

template <>
struct opt::Table<rules::RefereeDef> {
  using S = rules::RefereeDef;
  static constexpr bool Fouls(const S& r) { return r.fouls; }
  static constexpr std::array kEntries = {
      opt::Real(&S::duration, "duration", "s", opt::OpenLo(0, 86400), "Seconds of game time"),
      opt::Real(&S::restart_pause, "restart_pause", "s", opt::Closed(0, 60),
                "Robots held still after a placement"),
      opt::Real(&S::stuck_time, "stuck_time", "s", opt::Above(0),
                "Seconds without progress before a free ball"),
      opt::Real(&S::stuck_radius, "stuck_radius", "m", opt::Above(0),
                "How far the ball must move to count as progress"),
      opt::Real(&S::kickoff_distance, "kickoff_distance", "m", opt::Above(0),
                "Ball to the kicker's centre"),
      opt::Real(&S::free_ball_distance, "free_ball_distance", "m", opt::Above(0),
                "Ball to each robot's centre at a free ball"),
      opt::Int(&S::first_kickoff_team, "first_kickoff_team", "", opt::Closed(0, 1),
               "The team that kicks off first"),
      opt::Real(&S::placement_jitter, "placement_jitter", "m", opt::Closed(0, 0.02),
                "Jitter of the placements"),
      opt::Real(&S::heading_jitter, "heading_jitter", "rad", opt::Closed(0, 0.5),
                "Jitter of the robots' headings"),
      opt::Bool(&S::solo_scatter, "solo_scatter", "Solo play: scatter ball and robot"),
      opt::Real(&S::solo_margin, "solo_margin", "m", opt::Closed(0.05, 0.3),
                "Solo spots this far from the walls"),
      opt::Real(&S::solo_min_gap, "solo_min_gap", "m", opt::OpenLo(0, 0.5),
                "Solo spots: ball to robot centre"),
      opt::Seed(&S::seed, "seed", "Seeds the placement jitter (derived from the game's)"),
      // The fouls only when on, so that every configuration made before them keeps its UUID.
      opt::Group<S>("fouls", &Fouls, 3),
      opt::Bool(&S::fouls, "fouls", "The goal-area fouls of three a side").NoHash(),
      opt::Real(&S::crowd_time, "crowd_time", "s", opt::OpenLo(0, 60),
                "Seconds a goal area may stay crowded"),
      opt::Real(&S::goal_kick_time, "goal_kick_time", "s", opt::OpenLo(0, 60),
                "Seconds a goal kick holds the attackers off"),
  };
};
static_assert(opt::Covers<rules::RefereeDef>());

}  // namespace soty
