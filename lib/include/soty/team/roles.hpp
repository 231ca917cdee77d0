#pragma once
// Roles, areas and strategies of the three-a-side team ASM (Shim, Kim et al. 1997, section
// 6.2): each robot of a team has a role (striker, defender, goal-keeper) and an area of the
// field; a strategy (3-0-0, 1-1-1, 0-2-1) is the list of the team's robots with their role and
// area. Strategies are data (models/strategies/strategies.json, docs/team.md).
//
// Areas are written in the team's own frame (its own goal at -x: agent::OwnFrame) as
// fractions of the field, so the same file works on every field preset: u = x / length runs
// from -0.5 (own goal line) to +0.5 (the opponent's goal line), v = y / width from -0.5 to
// +0.5. A team that defends +x sees the field rotated by pi (as every agent does), so its
// "left" (+v) is the field's -y.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "soty/geometry/field.hpp"
#include "soty/geometry/vec2.hpp"

namespace soty::team {

enum class Role : int { kGoalKeeper = 0, kDefender = 1, kStriker = 2 };
/// "goal-keeper", "defender", "striker" (the names the strategy and set-play files use).
std::string_view RoleName(Role role);
std::optional<Role> RoleFromName(std::string_view name);

/// An axis-parallel rectangle in the team's own frame, in fractions of the field (see above):
/// u along the length, v across. A rectangle touching a goal line (u_min <= -0.5 or
/// u_max >= 0.5) reaches into that goal box too.
struct Rect {
  double u_min = -0.5;  ///< fraction of the field length, >= -0.5
  double u_max = 0.5;   ///< fraction of the field length, <= 0.5, > u_min
  double v_min = -0.5;  ///< fraction of the field width, >= -0.5
  double v_max = 0.5;   ///< fraction of the field width, <= 0.5, > v_min
  bool Contains(Vec2 uv) const;  ///< uv in fractions
};

/// A robot's area: a union of rectangles, and its home spot (where a robot of the plain zone
/// defense waits while the ball is elsewhere), which lies inside the area.
struct Area {
  std::vector<Rect> rects;  ///< shape = [n >= 1]
  Vec2 home;                ///< fractions (u, v), own frame
};

/// The point `p` (field frame, metres) in the own-frame fractions of the team defending `side`.
Vec2 ToFractions(const FieldGeometry& field, Side side, Vec2 p);
/// Own-frame fractions of the team defending `side` -> field frame, metres.
Vec2 FromFractions(const FieldGeometry& field, Side side, Vec2 uv);
/// True when the field point `p` (metres) lies in `area` of the team defending `side`.
bool InArea(const FieldGeometry& field, Side side, const Area& area, Vec2 p);
/// The area's home spot in the field frame (metres).
Vec2 HomeSpot(const FieldGeometry& field, Side side, const Area& area);

/// One robot of a strategy: its role and its area.
struct RobotRole {
  Role role = Role::kStriker;
  Area area;
};

/// A strategy: robot i of the team plays robots[i].
struct Strategy {
  std::string name;         ///< "1-1-1"
  std::string description;  ///< one line, for docs and the host
  std::vector<RobotRole> robots;  ///< shape = [team size]
  /// The index of the goal-keeper, or -1 when the strategy has none.
  int GoalKeeper() const;
};

/// Every strategy of a strategies file, in file order.
struct StrategyBook {
  std::vector<Strategy> strategies;
  /// The strategy called `name`, or nullptr.
  const Strategy* Find(std::string_view name) const;
  /// The names, comma-separated ("3-0-0, 1-1-1, 0-2-1"), for messages.
  std::string Names() const;
};

/// Parses a strategies file's text (JSON, format in docs/team.md). Throws DataError naming
/// `path` and the JSON pointer of the bad field ("/strategies/1/robots/0/area/home") for
/// anything that is not a valid strategy: a missing or mistyped field, an unknown role, a
/// rectangle outside the field or empty, a home spot outside its area, more than one
/// goal-keeper, a duplicate name, a team size other than `team_size`.
StrategyBook ParseStrategies(const std::string& text, const std::string& path,
                             int team_size = 3);
/// Reads and parses a strategies file (DataError when it cannot be read).
StrategyBook ReadStrategies(const std::string& path, int team_size = 3);
/// The shipped strategies (models/strategies/strategies.json, compiled in).
const StrategyBook& BuiltinStrategies();
/// The file the built-in strategies come from, for messages ("models/strategies/...").
inline constexpr std::string_view kBuiltinStrategiesPath = "models/strategies/strategies.json";

}  // namespace soty::team
