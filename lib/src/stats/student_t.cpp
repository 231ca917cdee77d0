#include "soty/stats/student_t.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace soty::stats {
namespace {

// Continued fraction for I_x(a, b) (modified Lentz), valid and fast for x < (a+1)/(a+b+2).
double BetaContinuedFraction(double x, double a, double b) {
  constexpr double kTiny = 1e-300;
  constexpr double kEps = 1e-16;
  const double qab = a + b, qap = a + 1.0, qam = a - 1.0;
  double c = 1.0;
  double d = 1.0 - qab * x / qap;
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 10000; ++m) {
    const double dm = static_cast<double>(m);
    const double m2 = 2.0 * dm;
    // Even step.
    double aa = dm * (b - dm) * x / ((qam + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    // Odd step.
    aa = -(a + dm) * (qab + dm) * x / ((a + m2) * (qap + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < kEps) break;
  }
  return h;
}

double LogBeta(double a, double b) {
  return std::lgamma(a) + std::lgamma(b) - std::lgamma(a + b);
}

// P(T > t) for t >= 0, computed without cancellation: 0.5 * I_{v/(v+t^2)}(v/2, 1/2).
double UpperTail(double t, double dof) {
  assert(t >= 0.0);
  const double x = dof / (dof + t * t);
  return 0.5 * RegularizedIncompleteBeta(x, 0.5 * dof, 0.5);
}

double TDensity(double t, double dof) {
  const double log_c = -0.5 * std::log(dof) - LogBeta(0.5 * dof, 0.5);
  return std::exp(log_c - 0.5 * (dof + 1.0) * std::log1p(t * t / dof));
}

}  // namespace

double RegularizedIncompleteBeta(double x, double a, double b) {
  assert(a > 0.0 && b > 0.0);
  assert(x >= 0.0 && x <= 1.0);
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double log_front = a * std::log(x) + b * std::log1p(-x) - LogBeta(a, b);
  const double front = std::exp(log_front);
  if (x < (a + 1.0) / (a + b + 2.0)) return front * BetaContinuedFraction(x, a, b) / a;
  return 1.0 - front * BetaContinuedFraction(1.0 - x, b, a) / b;
}

double StudentTCdf(double t, double dof) {
  assert(dof > 0.0);
  if (std::isnan(t)) return t;
  const double tail = UpperTail(std::abs(t), dof);
  return t >= 0.0 ? 1.0 - tail : tail;
}

double StudentTQuantile(double p, double dof) {
  assert(dof > 0.0);
  assert(p > 0.0 && p < 1.0);
  if (p == 0.5) return 0.0;
  if (p < 0.5) return -StudentTQuantile(1.0 - p, dof);
  const double target = 1.0 - p;  // upper-tail probability, in (0, 0.5)
  // Bracket: the tail decreases from 0.5 at t = 0.
  double lo = 0.0, hi = 1.0;
  while (UpperTail(hi, dof) > target) {
    lo = hi;
    hi *= 2.0;
    if (hi > 1e300) return std::numeric_limits<double>::infinity();
  }
  double t = 0.5 * (lo + hi);
  for (int iter = 0; iter < 200; ++iter) {
    const double f = UpperTail(t, dof) - target;  // decreasing in t
    if (f > 0.0) lo = t; else hi = t;
    if (f == 0.0) break;
    // Newton step on the tail (derivative -density); fall back to bisection if it leaves the
    // bracket.
    double next = t + f / TDensity(t, dof);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - t) <= 1e-15 * std::max(1.0, std::abs(t))) {
      t = next;
      break;
    }
    t = next;
  }
  return t;
}

MeanEstimate EstimateMean(std::span<const double> sample, double level) {
  assert(!sample.empty());
  assert(level > 0.0 && level < 1.0);
  MeanEstimate e;
  e.n = static_cast<int>(sample.size());
  double sum = 0.0;
  for (double v : sample) sum += v;
  e.mean = sum / e.n;
  if (e.n < 2) return e;
  double ss = 0.0;
  for (double v : sample) ss += (v - e.mean) * (v - e.mean);
  e.stddev = std::sqrt(ss / (e.n - 1));
  e.std_error = e.stddev / std::sqrt(static_cast<double>(e.n));
  e.t_quantile = StudentTQuantile(0.5 * (1.0 + level), e.n - 1.0);
  e.ci = ConfidenceInterval{e.mean - e.t_quantile * e.std_error,
                            e.mean + e.t_quantile * e.std_error};
  return e;
}

}  // namespace soty::stats
