// The sigmoid's exp (a private kernel of the nn module) against std::exp.
// The vector forms are always inlined, no vector crosses a call: no ABI note (as for the
// library in lib/CMakeLists.txt).
#pragma GCC diagnostic ignored "-Wpsabi"
#include "nn/fast_exp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iterator>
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

TEST(FastExp, VectorFormEqualsScalarFormInAndOutOfRange) {
  // The vector form blends the out-of-range lanes at the end instead of clamping first.
  EXPECT_EQ(kExpLo, FastExp(-708.0));
  EXPECT_EQ(kExpHi, FastExp(708.0));
  const double inf = std::numeric_limits<double>::infinity();
  const double xs[] = {-inf,   -1e300, -709.0, -708.0000001, -708.0, -707.9, -30.5, -1.0,
                       -1e-300, 0.0,   0.3,    1.0,         42.25,  707.9,  708.0, 708.0000001,
                       709.0,  1e300,  inf,    -0.0};
  for (std::size_t k = 0; k + 4 <= std::size(xs); k += 4) {
    const VecD4 v4 = {xs[k], xs[k + 1], xs[k + 2], xs[k + 3]};
    const VecD4 e4 = FastExp(v4);
    for (int j = 0; j < 4; ++j) EXPECT_EQ(e4[j], FastExp(xs[k + j])) << xs[k + j];
  }
  VecD8 v8;
  for (int j = 0; j < 8; ++j) v8[j] = xs[j + 2];
  const VecD8 e8 = FastExp(v8);
  for (int j = 0; j < 8; ++j) EXPECT_EQ(e8[j], FastExp(xs[j + 2])) << xs[j + 2];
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
