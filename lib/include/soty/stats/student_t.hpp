#pragma once
// Student's t distribution and the mean of a sample with its t confidence interval: the
// statistics behind a tournament's "mean goal difference, 95% CI" (docs/play.md).
#include <optional>
#include <span>

namespace soty::stats {

/// Quantile of Student's t distribution with `dof` > 0 degrees of freedom at probability p in
/// (0, 1): the t with P(T <= t) = p. Computed by solving the tail equation
/// 0.5 * I_{dof/(dof+t^2)}(dof/2, 1/2) = 1 - p (regularised incomplete beta by Lentz's
/// continued fraction) with safeguarded Newton steps; relative error below 1e-10.
double StudentTQuantile(double p, double dof);
/// P(T <= t) for Student's t with `dof` > 0 degrees of freedom.
double StudentTCdf(double t, double dof);
/// Regularised incomplete beta function I_x(a, b), a, b > 0, x in [0, 1].
double RegularizedIncompleteBeta(double x, double a, double b);

/// A two-sided confidence interval for a mean.
struct ConfidenceInterval {
  double low = 0.0;   ///< same unit as the sample (goals per game)
  double high = 0.0;  ///< same unit as the sample (goals per game)
};

/// Mean with a two-sided t confidence interval at `level` (e.g. 0.95) over `sample`
/// (shape = [n], n >= 1). The interval is nullopt when n = 1 (undefined: no variance estimate).
struct MeanEstimate {
  int n = 0;                ///< sample size
  double mean = 0.0;        ///< sample mean
  double stddev = 0.0;      ///< sample standard deviation (n - 1 in the denominator); 0 if n = 1
  double std_error = 0.0;   ///< stddev / sqrt(n)
  double t_quantile = 0.0;  ///< t_{(1+level)/2, n-1}; 0 if n = 1
  std::optional<ConfidenceInterval> ci;  ///< nullopt if n = 1
};
MeanEstimate EstimateMean(std::span<const double> sample, double level = 0.95);

}  // namespace soty::stats
