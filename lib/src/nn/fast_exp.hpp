#pragma once
// A branch-free exp for the sigmoids, for doubles and for g++ vectors of doubles (no libm
// call, no table, so loops over it vectorise). Range reduction x = n ln2 + r with
// |r| <= ln2 / 2 (Cody-Waite, two-part ln2), a degree-12 Taylor polynomial for e^r by
// Estrin's scheme (truncation below 1.7e-16 relative), and 2^n built in the exponent bits.
// Inputs are clamped to [-708, 708], so the result is always a normal double; the measured
// max relative error against std::exp is under 3 ulp (tests/nn/fast_exp_test.cpp). Scalar
// and vector versions give the same results: the same operations in the same order, except
// that vectors apply the clamp as a final blend (tested lane by lane, in and out of range).
// NaN inputs give unspecified values: callers validate data.
#include <algorithm>
#include <bit>
#include <cstdint>
#include <type_traits>

namespace soty::nn::detail {

/// g++ vectors of 4 and 8 doubles, and the matching 64-bit integer vectors.
typedef double VecD4 __attribute__((vector_size(32)));
typedef double VecD8 __attribute__((vector_size(64)));
typedef std::int64_t VecI4 __attribute__((vector_size(32)));
typedef std::int64_t VecI8 __attribute__((vector_size(64)));
template <class T>
struct IntVec;
template <>
struct IntVec<VecD4> {
  using type = VecI4;
};
template <>
struct IntVec<VecD8> {
  using type = VecI8;
};

// FastExp(-708) and FastExp(708), what the scalar form returns for inputs beyond the clamp
// (each 1 ulp from the correctly rounded value; the same with and without FMA; tested).
inline constexpr double kExpLo = 0x1.7c8ab2288c9acp-1022;
inline constexpr double kExpHi = 0x1.586f6bf260cfp+1021;

// Always inlined: the vector forms must be compiled for the caller's instruction set (the
// kernels are multi-versioned), never called across that boundary.
template <class T>
inline __attribute__((always_inline)) T FastExp(T x) {
  constexpr double kMax = 708.0;
  constexpr double kLog2e = 1.4426950408889634;
  constexpr double kShift = 0x1.8p52;  // adding it rounds to an integer held in the low bits
  constexpr double kLn2Hi = 0x1.62e42fefa3800p-1;  // ln2 with its low 11 bits cleared
  constexpr double kLn2Lo = 0x1.ef35793c76730p-45;  // ln2 - kLn2Hi
  // Scalars clamp the input. Vectors compute on the raw input and replace the lanes outside
  // [-kMax, kMax] by the clamped results at the end (kExpLo, kExpHi), so the compare and the
  // blend run beside the polynomial instead of before it: the sigmoids of online training
  // wait on this latency. Out-of-range lanes may compute garbage (even NaN) before the blend.
  if constexpr (std::is_same_v<T, double>) {
    x = std::max(x, -kMax);
    x = std::min(x, kMax);
  }
  const T t = x * kLog2e + kShift;
  const T n = t - kShift;
  T r = x - n * kLn2Hi;
  r = r - n * kLn2Lo;
  // Estrin's scheme on 1/k!, k = 0 .. 12: a dependency chain of 4 multiply-adds instead of
  // Horner's 12, which matters because online training is latency-bound.
  const T r2 = r * r;
  const T r4 = r2 * r2;
  const T r8 = r4 * r4;
  const T q0 = 1.0 + r;
  const T q1 = 0.5 + r * 1.66666666666666666667e-01;
  const T q2 = 4.16666666666666666667e-02 + r * 8.33333333333333333333e-03;
  const T q3 = 1.38888888888888888889e-03 + r * 1.98412698412698412698e-04;
  const T q4 = 2.48015873015873015873e-05 + r * 2.75573192239858906526e-06;
  const T q5 = 2.75573192239858906526e-07 + r * 2.50521083854417187751e-08;
  const T s0 = q0 + r2 * q1;
  const T s1 = q2 + r2 * q3;
  const T s2 = q4 + r2 * q5;
  const T t0 = s0 + r4 * s1;
  const T t1 = s2 + r4 * 2.08767569878680989792e-09;
  const T p = t0 + r8 * t1;
  // n is in [-1022, 1022]: its two's complement sits in the low bits of t.
  if constexpr (std::is_same_v<T, double>) {
    const std::int64_t ni =
        std::bit_cast<std::int64_t>(t) - std::bit_cast<std::int64_t>(kShift);
    return p * std::bit_cast<double>(static_cast<std::uint64_t>(ni + 1023) << 52);
  } else {
    using I = typename IntVec<T>::type;
    const I ni = std::bit_cast<I>(t) - std::bit_cast<std::int64_t>(kShift);
    const I bits = (ni + 1023) << 52;
    T e = p * std::bit_cast<T>(bits);
    e = x < -kMax ? T{} + kExpLo : e;
    e = x > kMax ? T{} + kExpHi : e;
    return e;
  }
}

/// phi(v) = 1 / (1 + exp(-a v)), for doubles or vectors of doubles.
template <class T>
inline __attribute__((always_inline)) T Sigmoid(T v, double a) {
  return 1.0 / (1.0 + FastExp<T>(-a * v));
}

}  // namespace soty::nn::detail
