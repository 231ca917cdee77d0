#include "soty/geometry/field.hpp"

#include <cmath>

namespace soty {

FieldGeometry FieldGeometry::Mirosot96() { return FieldGeometry{}; }

FieldGeometry FieldGeometry::Vss3v3() {
  FieldGeometry f;
  f.name = "vss3v3";
  f.length = 1.50;
  f.width = 1.30;
  f.goal_width = 0.40;
  f.goal_depth = 0.10;
  f.corner = 0.07;
  f.centre_circle_radius = 0.20;
  return f;
}

std::optional<FieldGeometry> FieldGeometry::FromName(std::string_view name) {
  if (name == "mirosot96") return Mirosot96();
  if (name == "vss3v3") return Vss3v3();
  return std::nullopt;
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
  return true;
}

}  // namespace soty
