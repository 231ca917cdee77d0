#include "soty/team/roles.hpp"

#include <set>

#include "soty/agent/actions.hpp"
#include "team/builtin.hpp"
#include "team/json_read.hpp"

namespace soty::team {

std::string_view RoleName(Role role) {
  switch (role) {
    case Role::kGoalKeeper: return "goal-keeper";
    case Role::kDefender: return "defender";
    case Role::kStriker: return "striker";
  }
  return "unknown";
}

std::optional<Role> RoleFromName(std::string_view name) {
  for (Role r : {Role::kGoalKeeper, Role::kDefender, Role::kStriker}) {
    if (RoleName(r) == name) return r;
  }
  return std::nullopt;
}

bool Rect::Contains(Vec2 uv) const {
  // A rectangle at a goal line (or a side line) reaches past it: into the goal box, and over
  // the rounding of a point that lies on the wall.
  const bool u_low = u_min <= -0.5 ? true : uv.x >= u_min;
  const bool u_high = u_max >= 0.5 ? true : uv.x <= u_max;
  const bool v_low = v_min <= -0.5 ? true : uv.y >= v_min;
  const bool v_high = v_max >= 0.5 ? true : uv.y <= v_max;
  return u_low && u_high && v_low && v_high;
}

Vec2 ToFractions(const FieldGeometry& field, Side side, Vec2 p) {
  const Vec2 own = agent::OwnFrame{side}.Point(p);
  return {own.x / field.length, own.y / field.width};
}

Vec2 FromFractions(const FieldGeometry& field, Side side, Vec2 uv) {
  return agent::OwnFrame{side}.Point(Vec2{uv.x * field.length, uv.y * field.width});
}

bool InArea(const FieldGeometry& field, Side side, const Area& area, Vec2 p) {
  const Vec2 uv = ToFractions(field, side, p);
  for (const Rect& r : area.rects) {
    if (r.Contains(uv)) return true;
  }
  return false;
}

Vec2 HomeSpot(const FieldGeometry& field, Side side, const Area& area) {
  return FromFractions(field, side, area.home);
}

int Strategy::GoalKeeper() const {
  for (std::size_t i = 0; i < robots.size(); ++i) {
    if (robots[i].role == Role::kGoalKeeper) return static_cast<int>(i);
  }
  return -1;
}

const Strategy* StrategyBook::Find(std::string_view name) const {
  for (const Strategy& s : strategies) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

std::string StrategyBook::Names() const {
  std::string out;
  for (const Strategy& s : strategies) {
    if (!out.empty()) out += ", ";
    out += s.name;
  }
  return out;
}

namespace {

using detail::Index;
using detail::Json;
using detail::Reader;

Rect ParseRect(const Reader& r, const Json& j, const std::string& p) {
  r.Array(j, p, 4);
  if (j.size() != 4) r.Fail(p, "must be [u_min, u_max, v_min, v_max]");
  Rect rect{r.Number(j[0], p + "/0"), r.Number(j[1], p + "/1"), r.Number(j[2], p + "/2"),
            r.Number(j[3], p + "/3")};
  if (rect.u_min < -0.5 || rect.u_max > 0.5 || rect.u_min >= rect.u_max) {
    r.Fail(p, "u_min < u_max must lie in [-0.5, 0.5] (fractions of the field length)");
  }
  if (rect.v_min < -0.5 || rect.v_max > 0.5 || rect.v_min >= rect.v_max) {
    r.Fail(p, "v_min < v_max must lie in [-0.5, 0.5] (fractions of the field width)");
  }
  return rect;
}

Strategy ParseStrategy(const Reader& r, const Json& j, const std::string& p, int team_size) {
  r.OnlyKeys(j, p, {"name", "description", "robots"});
  Strategy s;
  s.name = r.String(r.Member(j, p, "name"), p + "/name");
  if (s.name.empty()) r.Fail(p + "/name", "must not be empty");
  if (const Json* d = r.Optional(j, p, "description")) s.description = r.String(*d, p + "/description");
  const std::string rp = p + "/robots";
  const Json& robots = r.Array(r.Member(j, p, "robots"), rp, 1);
  if (static_cast<int>(robots.size()) != team_size) {
    r.Fail(rp, "has " + std::to_string(robots.size()) + " robots, the team has " +
                   std::to_string(team_size));
  }
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const std::string ip = Index(rp, i);
    r.OnlyKeys(robots[i], ip, {"role", "area"});
    RobotRole robot;
    const std::string role = r.String(r.Member(robots[i], ip, "role"), ip + "/role");
    const auto parsed = RoleFromName(role);
    if (!parsed) r.Fail(ip + "/role", "'" + role + "' is not goal-keeper, defender or striker");
    robot.role = *parsed;
    const std::string ap = ip + "/area";
    const Json& area = r.Member(robots[i], ip, "area");
    r.OnlyKeys(area, ap, {"rects", "home"});
    const Json& rects = r.Array(r.Member(area, ap, "rects"), ap + "/rects", 1);
    for (std::size_t k = 0; k < rects.size(); ++k) {
      robot.area.rects.push_back(ParseRect(r, rects[k], Index(ap + "/rects", k)));
    }
    const std::string hp = ap + "/home";
    const Json& home = r.Array(r.Member(area, ap, "home"), hp, 2);
    if (home.size() != 2) r.Fail(hp, "must be [u, v]");
    robot.area.home = {r.Number(home[0], hp + "/0"), r.Number(home[1], hp + "/1")};
    bool inside = false;
    for (const Rect& rect : robot.area.rects) inside = inside || rect.Contains(robot.area.home);
    if (!inside || std::abs(robot.area.home.x) > 0.5 || std::abs(robot.area.home.y) > 0.5) {
      r.Fail(hp, "lies outside its area");
    }
    s.robots.push_back(robot);
  }
  int keepers = 0;
  for (const RobotRole& robot : s.robots) keepers += robot.role == Role::kGoalKeeper;
  if (keepers > 1) r.Fail(rp, "has more than one goal-keeper");
  return s;
}

}  // namespace

StrategyBook ParseStrategies(const std::string& text, const std::string& path, int team_size) {
  const Reader r{path};
  const Json j = r.Parse(text);
  r.OnlyKeys(j, "", {"format", "strategies"});
  if (r.String(r.Member(j, "", "format"), "/format") != "soty-strategies-1") {
    r.Fail("/format", "must be \"soty-strategies-1\"");
  }
  const Json& list = r.Array(r.Member(j, "", "strategies"), "/strategies", 1);
  StrategyBook book;
  std::set<std::string> names;
  for (std::size_t i = 0; i < list.size(); ++i) {
    Strategy s = ParseStrategy(r, list[i], Index("/strategies", i), team_size);
    if (!names.insert(s.name).second) {
      r.Fail(Index("/strategies", i) + "/name", "'" + s.name + "' is used twice");
    }
    book.strategies.push_back(std::move(s));
  }
  return book;
}

StrategyBook ReadStrategies(const std::string& path, int team_size) {
  return ParseStrategies(detail::ReadText(path), path, team_size);
}

const StrategyBook& BuiltinStrategies() {
  static const StrategyBook book =
      ParseStrategies(std::string(detail::kStrategiesJson), std::string(kBuiltinStrategiesPath));
  return book;
}

}  // namespace soty::team
