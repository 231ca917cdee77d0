// The sigmoid's exp (a private kernel of the nn module) against std::exp.
#include "../../lib/src/nn/fast_exp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace soty::nn::detail {
namespace {

TEST(FastExp, RelativeErrorBelowThreeUlpOverTheWholeRange) {
  // Dense sweep of [-708, 708] plus the neighbourhood of 0 and of the reduction boundaries.
  double worst = 0.0;
  auto check = [&](double x) {
    const double want = std::exp(x);
    const double rel = std::fabs(FastExp(x) - want) / want;
    worst = std::max(worst, rel);
  };
  for (double x = -708.0; x <= 708.0; x += 1.0 / 1024.0 + 1e-7) check(x);
  for (double x = -2.0; x <= 2.0; x += 1.0 / 65536.0) check(x);
  for (int k = -1000; k <= 1000; ++k)
    for (double eps : {-1e-12, 0.0, 1e-12}) check((k + 0.5) * std::log(2.0) + eps);
  EXPECT_LT(worst, 3.0 * std::numeric_limits<double>::epsilon()) << "worst " << worst;
}

TEST(FastExp, ExactAtZeroAndClampedOutsideTheRange) {
  EXPECT_EQ(FastExp(0.0), 1.0);
  EXPECT_EQ(FastExp(-0.0), 1.0);
  EXPECT_EQ(FastExp(-1e300), FastExp(-708.0));
  EXPECT_EQ(FastExp(1e300), FastExp(708.0));
  EXPECT_GT(FastExp(-708.0), 0.0);
  EXPECT_TRUE(std::isnormal(FastExp(-708.0)));
  EXPECT_TRUE(std::isfinite(FastExp(708.0)));
  EXPECT_EQ(FastExp(-std::numeric_limits<double>::infinity()), FastExp(-708.0));
}

TEST(FastExp, SigmoidMatchesTheFormula) {
  for (double a : {0.5, 1.0, 3.0})
    for (double v = -50.0; v <= 50.0; v += 0.01) {
      const double want = 1.0 / (1.0 + std::exp(-a * v));
      EXPECT_NEAR(Sigmoid(v, a), want, 1e-15 * want);
    }
  EXPECT_EQ(Sigmoid(0.0, 1.0), 0.5);
}

}  // namespace
}  // namespace soty::nn::detail
