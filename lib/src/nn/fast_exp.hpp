#pragma once
// A branch-free exp for the sigmoids, written so that g++ vectorises loops over it (no libm
// call, no table). Range reduction x = n ln2 + r with |r| <= ln2 / 2 (Cody-Waite, two-part
// ln2), a degree-12 Taylor polynomial for e^r (truncation below 1.7e-16 relative), and 2^n
// built in the exponent bits. Inputs are clamped to [-708, 708], so the result is always a
// normal double; the measured max relative error against std::exp is a few ulp (tested in
// tests/nn/fast_exp_test.cpp). NaN inputs give unspecified values: callers validate data.
#include <algorithm>
#include <bit>
#include <cstdint>

namespace soty::nn::detail {

inline double FastExp(double x) {
  constexpr double kMax = 708.0;
  constexpr double kLog2e = 1.4426950408889634;
  constexpr double kShift = 0x1.8p52;  // adding it rounds to an integer held in the low bits
  constexpr double kLn2Hi = 0x1.62e42fefa3800p-1;  // ln2 with its low 11 bits cleared
  constexpr double kLn2Lo = 0x1.ef35793c76730p-45;  // ln2 - kLn2Hi
  x = std::max(x, -kMax);
  x = std::min(x, kMax);
  const double t = x * kLog2e + kShift;
  const double n = t - kShift;
  double r = x - n * kLn2Hi;
  r = r - n * kLn2Lo;
  // Horner, 1/k! for k = 12 .. 0.
  double p = 2.08767569878680989792e-09;
  p = p * r + 2.50521083854417187751e-08;
  p = p * r + 2.75573192239858906526e-07;
  p = p * r + 2.75573192239858906526e-06;
  p = p * r + 2.48015873015873015873e-05;
  p = p * r + 1.98412698412698412698e-04;
  p = p * r + 1.38888888888888888889e-03;
  p = p * r + 8.33333333333333333333e-03;
  p = p * r + 4.16666666666666666667e-02;
  p = p * r + 1.66666666666666666667e-01;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  // n is in [-1022, 1022]: its two's complement sits in the low bits of t.
  const std::int64_t ni = std::bit_cast<std::int64_t>(t) - std::bit_cast<std::int64_t>(kShift);
  const double scale = std::bit_cast<double>(static_cast<std::uint64_t>(ni + 1023) << 52);
  return p * scale;
}

/// phi(v) = 1 / (1 + exp(-a v)).
inline double Sigmoid(double v, double a) { return 1.0 / (1.0 + FastExp(-a * v)); }

}  // namespace soty::nn::detail
