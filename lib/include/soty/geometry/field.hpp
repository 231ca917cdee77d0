#pragma once
// Field presets. The field frame has its origin at the centre, x along the length, y across.
// Every length is in metres.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "soty/core/hash.hpp"
#include "soty/core/options.hpp"
#include "soty/geometry/vec2.hpp"

namespace soty {

/// Which goal a team defends: the one at -x or the one at +x.
enum class Side : int { kNegX = -1, kPosX = +1 };
constexpr Side Opposite(Side s) { return s == Side::kNegX ? Side::kPosX : Side::kNegX; }
constexpr double Sign(Side s) { return static_cast<double>(static_cast<int>(s)); }

struct FieldGeometry {
  std::string name = "mirosot96";  ///< preset name
  double length = 1.30;            ///< metres, playing area along x (goal line to goal line)
  double width = 0.90;             ///< metres, playing area along y
  double goal_width = 0.40;        ///< metres, goal mouth along y
  double goal_depth = 0.15;        ///< metres, behind the goal line
  double corner = 0.07;            ///< metres, leg of each 45-degree corner block
  double wall_thickness = 0.025;   ///< metres, for drawing and physics
  double centre_circle_radius = 0.20;  ///< metres, for drawing and kick-off placement
  /// The areas in front of each goal, centred on it (three-a-side fouls, docs/simulator.md
  /// "Fouls"): the goal area (where only one defender may be) and the larger penalty area;
  /// depth along x from the goal line, width along y.
  double goal_area_depth = 0.15;     ///< metres
  double goal_area_width = 0.50;     ///< metres
  double penalty_area_depth = 0.30;  ///< metres
  double penalty_area_width = 0.70;  ///< metres
  double penalty_mark = 0.325;       ///< metres from the goal line to the penalty kick's spot

  double HalfLength() const { return 0.5 * length; }
  double HalfWidth() const { return 0.5 * width; }
  /// Centre of the goal mouth on the goal line of the goal defended from `side`.
  Vec2 GoalCentre(Side side) const { return {Sign(side) * HalfLength(), 0.0}; }
  /// True if `p` lies inside the playing area (corner blocks excluded), goal boxes excluded.
  bool InPlayingArea(Vec2 p) const;
  /// True if `p` lies in the goal area (penalty area) in front of the goal defended from
  /// `side`: inside the playing area, within the area's depth of the goal line and its half
  /// width of the centre line (or inside that goal box).
  bool InGoalArea(Side side, Vec2 p) const;
  bool InPenaltyArea(Side side, Vec2 p) const;
  /// The goal-area fouls' counts (rules::Referee calls the fouls; team::ModifiedZone keeps out
  /// of them): this many robots of the defending team in its goal area while the ball is in
  /// it give a penalty kick, and kPenaltyAreaFoulRobots of a team in its own penalty area
  /// (for RefereeDef::crowd_time) a free kick.
  static constexpr int kGoalAreaFoulRobots = 2;
  static constexpr int kPenaltyAreaFoulRobots = 3;
  /// Closed outline of the playing area and both goal boxes, counter-clockwise, for walls
  /// and drawing: the walls of the field are the segments of this polygon.
  std::vector<Vec2> Outline() const;

  /// Feeds every field into `h` (the configuration UUID of a log), as its table
  /// (soty::opt::Table, below) says: a field missing from the table fails to compile. The areas are fed only when they differ from
  /// those of the preset named `name` (AreasOfPreset), so that every configuration made before
  /// they existed keeps its UUID.
  void Hash(Hasher& h) const;
  /// Sets the five area lengths to those of the preset `name` (mirosot96's for another name).
  void AreasOfPreset();
  /// Checks that all lengths are positive and consistent; on failure fills *why.
  bool IsValid(std::string* why) const;
  bool operator==(const FieldGeometry&) const = default;

  static FieldGeometry Mirosot96();
  static FieldGeometry Vss3v3();
  /// A preset by name ("mirosot96", "vss3v3"), or nullopt.
  static std::optional<FieldGeometry> FromName(std::string_view name);
};

/// Clamps a point (field frame) into the playing area, `inset` metres from the walls and the
/// corner blocks.
Vec2 ClipToField(const FieldGeometry& field, Vec2 p, double inset);
/// As ClipToField, but points inside either goal box (`inset` from its walls) stay as they are.
Vec2 ClipToPlayable(const FieldGeometry& field, Vec2 p, double inset);
/// True when the ball can still be played: inside the playing area or inside a goal box (a
/// ball in the goal mouth that is not yet fully past the goal line is no goal yet).
bool BallPlayable(const FieldGeometry& field, Vec2 ball);

}  // namespace soty

namespace soty {

template <>
struct opt::Table<FieldGeometry> {
  using S = FieldGeometry;
  // The areas only when they differ from the preset's (AreasOfPreset), so that the logs from
  // before them keep their UUIDs.
  static bool AreasDiffer(const S& f) {
    S preset = f;
    preset.AreasOfPreset();
    return !(preset == f);
  }
  // IsValid checks the field by hand: every limit depends on another dimension.
  static constexpr std::array kEntries = {
      opt::Text(&S::name, "name", "Preset name (mirosot96, vss3v3)"),
      opt::Real(&S::length, "length", "m", opt::Above(0), "Goal line to goal line").Unchecked(),
      opt::Real(&S::width, "width", "m", opt::Above(0), "Playing area along y").Unchecked(),
      opt::Real(&S::goal_width, "goal_width", "m", opt::Above(0), "Goal mouth").Unchecked(),
      opt::Real(&S::goal_depth, "goal_depth", "m", opt::Above(0), "Behind the goal line")
          .Unchecked(),
      opt::Real(&S::corner, "corner", "m", opt::AtLeast(0), "Leg of each corner block")
          .Unchecked(),
      opt::Real(&S::wall_thickness, "wall_thickness", "m", opt::Above(0), "For drawing and physics")
          .Unchecked(),
      opt::Real(&S::centre_circle_radius, "centre_circle_radius", "m", opt::Above(0),
                "For drawing and kick-off placement")
          .Unchecked(),
      opt::Group<S>("areas", &AreasDiffer, 5),
      opt::Real(&S::goal_area_depth, "goal_area_depth", "m", opt::Above(0), "Goal area depth")
          .Unchecked(),
      opt::Real(&S::goal_area_width, "goal_area_width", "m", opt::Above(0), "Goal area width")
          .Unchecked(),
      opt::Real(&S::penalty_area_depth, "penalty_area_depth", "m", opt::Above(0),
                "Penalty area depth")
          .Unchecked(),
      opt::Real(&S::penalty_area_width, "penalty_area_width", "m", opt::Above(0),
                "Penalty area width")
          .Unchecked(),
      opt::Real(&S::penalty_mark, "penalty_mark", "m", opt::Above(0),
                "Goal line to the penalty kick's spot")
          .Unchecked(),
  };
};
static_assert(opt::Covers<FieldGeometry>());

}  // namespace soty
