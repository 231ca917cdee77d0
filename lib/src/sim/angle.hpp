#pragma once
// Private to lib sim: a cheap angle wrap for the hot loops (firmware ticks, body poses).
#include <numbers>

#include "soty/geometry/vec2.hpp"

namespace soty::sim {

/// WrapAngle for the common case |a| <= 3 pi by one or two subtractions; falls back to
/// WrapAngle (std::remainder) otherwise. Result in (-pi, pi].
inline double FastWrap(double a) {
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

}  // namespace soty::sim
