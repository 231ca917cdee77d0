#pragma once
// Small 2D value types for the field frame. Units: metres, radians.
#include <cmath>
#include <numbers>

namespace soty {

struct Vec2 {
  double x = 0.0;  ///< metres (or m/s for velocities)
  double y = 0.0;  ///< metres (or m/s for velocities)

  constexpr Vec2() = default;
  constexpr Vec2(double x_, double y_) : x(x_), y(y_) {}
  constexpr Vec2 operator+(Vec2 o) const { return {x + o.x, y + o.y}; }
  constexpr Vec2 operator-(Vec2 o) const { return {x - o.x, y - o.y}; }
  constexpr Vec2 operator-() const { return {-x, -y}; }
  constexpr Vec2 operator*(double s) const { return {x * s, y * s}; }
  constexpr Vec2 operator/(double s) const { return {x / s, y / s}; }
  constexpr Vec2& operator+=(Vec2 o) { x += o.x; y += o.y; return *this; }
  constexpr Vec2& operator-=(Vec2 o) { x -= o.x; y -= o.y; return *this; }
  constexpr Vec2& operator*=(double s) { x *= s; y *= s; return *this; }
  constexpr bool operator==(const Vec2&) const = default;
  double Norm() const { return std::hypot(x, y); }
  constexpr double SquaredNorm() const { return x * x + y * y; }
  /// Angle of the vector in radians, (-pi, pi]; 0 for the zero vector.
  double Angle() const { return std::atan2(y, x); }
};

constexpr Vec2 operator*(double s, Vec2 v) { return v * s; }
constexpr double Dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
constexpr double Cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline double Distance(Vec2 a, Vec2 b) { return (a - b).Norm(); }
/// Distance (same unit as the points) from `p` to the segment a-b; to `a` when a == b.
inline double SegmentDistance(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double len2 = Dot(ab, ab);
  double t = len2 > 0.0 ? Dot(p - a, ab) / len2 : 0.0;
  t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
  return Distance(p, a + ab * t);
}
inline Vec2 FromPolar(double r, double angle) { return {r * std::cos(angle), r * std::sin(angle)}; }
inline Vec2 Rotate(Vec2 v, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * v.x - s * v.y, s * v.x + c * v.y};
}

/// Wraps an angle to (-pi, pi].
inline double WrapAngle(double a) {
  constexpr double kPi = std::numbers::pi;
  // Already in (-pi, pi]: std::remainder would return a itself (|a / 2pi| <= 1/2, the tie at
  // pi rounding to the even quotient 0), so skip the library call.
  if (a > -kPi && a <= kPi) return a;
  a = std::remainder(a, 2.0 * kPi);  // [-pi, pi]
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}

/// WrapAngle for the common case |a| <= 3 pi by one or two subtractions (the hot loops:
/// firmware ticks, body poses); falls back to WrapAngle otherwise. Result in (-pi, pi].
inline double FastWrapAngle(double a) {
  constexpr double kPi = std::numbers::pi, kTwoPi = 2.0 * std::numbers::pi;
  if (a > kPi) {
    a -= kTwoPi;
    if (a > kPi) return WrapAngle(a);
  } else if (a <= -kPi) {
    a += kTwoPi;
    if (a <= -kPi) return WrapAngle(a);
  }
  return a;
}

/// A planar pose: position and heading.
struct Pose {
  Vec2 position;         ///< metres, field frame
  double heading = 0.0;  ///< radians, (-pi, pi], 0 along +x
  constexpr bool operator==(const Pose&) const = default;
};

}  // namespace soty
