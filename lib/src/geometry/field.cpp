#include "soty/geometry/field.hpp"

#include <algorithm>
#include <cmath>

namespace soty {

// The goal and penalty areas of the presets, chosen for soty (docs/rules-and-robots.md "Fouls"):
// mirosot96 a goal area 0.15 x 0.50 m and a penalty area 0.30 x 0.70 m; vss3v3 a goal area
// 0.15 x 0.70 m and a penalty area 0.35 x 0.80 m; the penalty mark a quarter of the length
// from the goal line.
FieldGeometry FieldGeometry::Mirosot96() { return FieldGeometry{}; }

void FieldGeometry::AreasOfPreset() {
  if (name == "vss3v3") {
    goal_area_depth = 0.15;
    goal_area_width = 0.70;
    penalty_area_depth = 0.35;
    penalty_area_width = 0.80;
    penalty_mark = 0.375;
  } else {
    const FieldGeometry m;
    goal_area_depth = m.goal_area_depth;
    goal_area_width = m.goal_area_width;
    penalty_area_depth = m.penalty_area_depth;
    penalty_area_width = m.penalty_area_width;
    penalty_mark = m.penalty_mark;
  }
}

FieldGeometry FieldGeometry::Vss3v3() {
  FieldGeometry f;
  f.name = "vss3v3";
  f.length = 1.50;
  f.width = 1.30;
  f.goal_width = 0.40;
  f.goal_depth = 0.10;
  f.corner = 0.07;
  f.centre_circle_radius = 0.20;
  f.AreasOfPreset();
  return f;
}

std::optional<FieldGeometry> FieldGeometry::FromName(std::string_view name) {
  if (name == "mirosot96") return Mirosot96();
  if (name == "vss3v3") return Vss3v3();
  return std::nullopt;
}

namespace {
bool InArea(const FieldGeometry& f, Side side, Vec2 p, double depth, double width) {
  if (std::abs(p.y) > 0.5 * width) return false;
  const double from_line = f.HalfLength() - Sign(side) * p.x;  // < 0 inside the goal box
  if (from_line < 0.0) return std::abs(p.y) <= 0.5 * f.goal_width && -from_line <= f.goal_depth;
  return from_line <= depth && f.InPlayingArea(p);
}
}  // namespace

bool FieldGeometry::InGoalArea(Side side, Vec2 p) const {
  return InArea(*this, side, p, goal_area_depth, goal_area_width);
}

bool FieldGeometry::InPenaltyArea(Side side, Vec2 p) const {
  return InArea(*this, side, p, penalty_area_depth, penalty_area_width);
}

bool FieldGeometry::InPlayingArea(Vec2 p) const {
  const double hx = HalfLength(), hy = HalfWidth();
  if (std::abs(p.x) > hx || std::abs(p.y) > hy) return false;
  // Corner blocks cut the triangle |x| + |y| > hx + hy - corner.
  return std::abs(p.x) + std::abs(p.y) <= hx + hy - corner;
}

std::vector<Vec2> FieldGeometry::Outline() const {
  const double hx = HalfLength(), hy = HalfWidth(), gy = 0.5 * goal_width, c = corner;
  const double gx = hx + goal_depth;
  return {
      {-hx + c, -hy}, {hx - c, -hy},  // bottom wall
      {hx, -hy + c},  {hx, -gy},      // right wall, lower part
      {gx, -gy},      {gx, gy},       // right goal box
      {hx, gy},       {hx, hy - c},   // right wall, upper part
      {hx - c, hy},   {-hx + c, hy},  // top wall
      {-hx, hy - c},  {-hx, gy},      // left wall, upper part
      {-gx, gy},      {-gx, -gy},     // left goal box
      {-hx, -gy},     {-hx, -hy + c},
  };
}

bool FieldGeometry::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(length > 0 && width > 0)) return fail("length and width must be positive");
  if (!(goal_width > 0 && goal_width < width - 2 * corner))
    return fail("goal_width must be positive and fit between the corner blocks");
  if (!(goal_depth > 0)) return fail("goal_depth must be positive");
  if (!(corner >= 0 && corner < 0.5 * width)) return fail("corner must be in [0, width/2)");
  if (!(wall_thickness > 0)) return fail("wall_thickness must be positive");
  if (!(goal_area_depth > 0 && goal_area_depth <= penalty_area_depth &&
        penalty_area_depth < HalfLength()))
    return fail("the areas' depths must satisfy 0 < goal_area_depth <= penalty_area_depth < "
                "length/2");
  if (!(goal_area_width >= goal_width && goal_area_width <= penalty_area_width &&
        penalty_area_width <= width))
    return fail("the areas' widths must satisfy goal_width <= goal_area_width <= "
                "penalty_area_width <= width");
  if (!(penalty_mark > goal_area_depth && penalty_mark < HalfLength()))
    return fail("penalty_mark must be in (goal_area_depth, length/2)");
  return true;
}

namespace {
constexpr double kSqrt2 = 1.4142135623730951;
}  // namespace

Vec2 ClipToField(const FieldGeometry& field, Vec2 q, double inset) {
  const double hx = std::max(field.HalfLength() - inset, 0.0);
  const double hy = std::max(field.HalfWidth() - inset, 0.0);
  double x = std::clamp(q.x, -hx, hx);
  double y = std::clamp(q.y, -hy, hy);
  // Corner blocks: |x| + |y| <= hx + hy - corner, moved inwards by `inset`.
  const double k = field.HalfLength() + field.HalfWidth() - field.corner - inset * kSqrt2;
  double ax = std::abs(x), ay = std::abs(y);
  if (ax + ay > k) {
    const double d = 0.5 * (ax + ay - k);  // project along (1, 1) / sqrt(2)
    ax -= d;
    ay -= d;
    if (ax < 0.0) {
      ay += ax;
      ax = 0.0;
    }
    if (ay < 0.0) {
      ax += ay;
      ay = 0.0;
    }
    x = std::copysign(ax, x);
    y = std::copysign(ay, y);
  }
  return {x, y};
}

Vec2 ClipToPlayable(const FieldGeometry& field, Vec2 q, double inset) {
  const double hx = field.HalfLength();
  if (std::abs(q.x) > hx - inset && std::abs(q.y) <= 0.5 * field.goal_width - inset &&
      std::abs(q.x) <= hx + field.goal_depth - inset) {
    return q;
  }
  return ClipToField(field, q, inset);
}

bool BallPlayable(const FieldGeometry& field, Vec2 ball) {
  if (field.InPlayingArea(ball)) return true;
  return std::abs(ball.y) <= 0.5 * field.goal_width &&
         std::abs(ball.x) <= field.HalfLength() + field.goal_depth;
}

void FieldGeometry::Hash(Hasher& h) const { opt::HashAll(*this, h); }

}  // namespace soty
