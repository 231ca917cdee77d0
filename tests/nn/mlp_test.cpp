// Mlp: forward pass against a plain reference, batched vs single, seeded initialisation,
// accessors, value semantics; Model: normalisation and the decision rule.
#include "soty/nn/mlp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "soty/core/error.hpp"
#include "soty/core/random.hpp"
#include "soty/nn/model.hpp"

namespace soty::nn {
namespace {

// The forward pass written plainly from the accessors, with std::exp.
std::vector<double> NaiveForward(const Mlp& net, const std::vector<double>& x) {
  std::vector<double> a = x;
  for (int l = 0; l < net.num_weight_layers(); ++l) {
    const Eigen::MatrixXd w = net.GetWeights(l);
    const Eigen::VectorXd b = net.GetBias(l);
    std::vector<double> next(static_cast<std::size_t>(w.rows()));
    for (Eigen::Index o = 0; o < w.rows(); ++o) {
      double v = b(o);
      for (Eigen::Index i = 0; i < w.cols(); ++i) v += w(o, i) * a[i];
      next[o] = 1.0 / (1.0 + std::exp(-net.slope() * v));
    }
    a = next;
  }
  return a;
}

RowMatrix RandomRows(int n, int d, std::uint64_t seed, double sd = 1.5) {
  Rng rng(seed);
  RowMatrix X(n, d);
  for (int r = 0; r < n; ++r)
    for (int i = 0; i < d; ++i) X(r, i) = Normal(rng, 0.0, sd);
  return X;
}

std::vector<double> Row(const RowMatrix& X, int r) {
  return std::vector<double>(X.row(r).data(), X.row(r).data() + X.cols());
}

std::vector<double> Forward(const Mlp& net, const std::vector<double>& x) {
  std::vector<double> y(static_cast<std::size_t>(net.num_outputs()));
  net.Forward(x, y);
  return y;
}

bool SameParams(const Mlp& a, const Mlp& b) {
  if (a.layer_sizes() != b.layer_sizes()) return false;
  for (int l = 0; l < a.num_weight_layers(); ++l)
    if (a.GetWeights(l) != b.GetWeights(l) || a.GetBias(l) != b.GetBias(l)) return false;
  return true;
}

class ShapeTest : public ::testing::TestWithParam<std::vector<int>> {};

TEST_P(ShapeTest, ForwardMatchesNaiveReference) {
  const std::vector<int> sizes = GetParam();
  for (double slope : {1.0, 0.7, 2.5}) {
    const Mlp net = Mlp::Random(sizes, slope, 42);
    const RowMatrix X = RandomRows(50, sizes.front(), 7);
    for (int r = 0; r < X.rows(); ++r) {
      const std::vector<double> want = NaiveForward(net, Row(X, r));
      const std::vector<double> got = Forward(net, Row(X, r));
      ASSERT_EQ(got.size(), want.size());
      for (std::size_t k = 0; k < want.size(); ++k) EXPECT_NEAR(got[k], want[k], 1e-12);
    }
  }
}

TEST_P(ShapeTest, ForwardBatchEqualsForward) {
  const std::vector<int> sizes = GetParam();
  const Mlp net = Mlp::Random(sizes, 1.3, 3);
  for (int n : {0, 1, 7, 8, 9, 37}) {
    const RowMatrix X = RandomRows(n, sizes.front(), 11);
    const RowMatrix Y = net.ForwardBatch(X);
    ASSERT_EQ(Y.rows(), n);
    ASSERT_EQ(Y.cols(), sizes.back());
    for (int r = 0; r < n; ++r) {
      const std::vector<double> y = Forward(net, Row(X, r));
      // Default net: the same operations in the same order, so exactly equal. Other shapes
      // share one scalar routine, which g++ may contract to FMA differently per call site.
      for (int k = 0; k < sizes.back(); ++k) {
        if (sizes == std::vector<int>{10, 12, 6, 2})
          EXPECT_EQ(Y(r, k), y[k]) << "row " << r;
        else
          EXPECT_NEAR(Y(r, k), y[k], 1e-15) << "row " << r;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Shapes, ShapeTest,
                         ::testing::Values(std::vector<int>{10, 12, 6, 2},
                                           std::vector<int>{3, 5, 4, 2},
                                           std::vector<int>{2, 1}, std::vector<int>{4, 9, 3},
                                           std::vector<int>{10, 12, 6, 3},
                                           std::vector<int>{7, 30, 20, 10, 5, 1}));

TEST(Mlp, DefaultIsZeroWeightedPaperNet) {
  const Mlp net;
  EXPECT_EQ(net.layer_sizes(), (std::vector<int>{10, 12, 6, 2}));
  EXPECT_EQ(net.num_inputs(), 10);
  EXPECT_EQ(net.num_outputs(), 2);
  EXPECT_EQ(net.num_weight_layers(), 3);
  EXPECT_EQ(net.slope(), 1.0);
  for (int l = 0; l < 3; ++l) {
    EXPECT_TRUE(net.GetWeights(l).isZero(0.0));
    EXPECT_TRUE(net.GetBias(l).isZero(0.0));
  }
  const std::vector<double> y = Forward(net, std::vector<double>(10, 3.0));
  EXPECT_EQ(y[0], 0.5);
  EXPECT_EQ(y[1], 0.5);
}

TEST(Mlp, RejectsBadShapesAndSlopes) {
  EXPECT_THROW(Mlp({10}, 1.0), UsageError);
  EXPECT_THROW(Mlp({10, 0, 2}, 1.0), UsageError);
  EXPECT_THROW(Mlp({10, 12, 2}, 0.0), UsageError);
  EXPECT_THROW(Mlp({10, 12, 2}, -1.0), UsageError);
  EXPECT_THROW(Mlp({10, 12, 2}, std::nan("")), UsageError);
}

TEST(Mlp, RandomIsSeededAndBounded) {
  const Mlp a = Mlp::Random({10, 12, 6, 2}, 1.0, 5);
  const Mlp b = Mlp::Random({10, 12, 6, 2}, 1.0, 5);
  const Mlp c = Mlp::Random({10, 12, 6, 2}, 1.0, 6);
  EXPECT_TRUE(SameParams(a, b));
  EXPECT_FALSE(SameParams(a, c));
  for (int l = 0; l < a.num_weight_layers(); ++l) {
    const double r = 1.0 / std::sqrt(static_cast<double>(a.layer_sizes()[l]));
    EXPECT_LE(a.GetWeights(l).cwiseAbs().maxCoeff(), r);
    EXPECT_LE(a.GetBias(l).cwiseAbs().maxCoeff(), r);
    EXPECT_GT(a.GetWeights(l).cwiseAbs().maxCoeff(), 0.5 * r);  // spread over the range
  }
  // Golden values: the scheme (mt19937_64, 53-bit uniforms, order w then b) is stable.
  Rng rng(5);
  const double first = Uniform(rng, -1.0 / std::sqrt(10.0), 1.0 / std::sqrt(10.0));
  EXPECT_EQ(a.GetWeights(0)(0, 0), first);
}

TEST(Mlp, SetAndGetRoundTrip) {
  Mlp net({3, 4, 2}, 1.0);
  Eigen::MatrixXd w0(4, 3);
  w0 << 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12;
  Eigen::VectorXd b0(4);
  b0 << -1, -2, -3, -4;
  Eigen::MatrixXd w1(2, 4);
  w1 << 0.5, 0.25, -0.5, 1, 2, 3, 4, 5;
  Eigen::VectorXd b1(2);
  b1 << 0.1, 0.2;
  net.SetWeights(0, w0);
  net.SetBias(0, b0);
  net.SetWeights(1, w1);
  net.SetBias(1, b1);
  EXPECT_EQ(net.GetWeights(0), w0);
  EXPECT_EQ(net.GetBias(0), b0);
  EXPECT_EQ(net.GetWeights(1), w1);
  EXPECT_EQ(net.GetBias(1), b1);
  // A hand-worked pass: hidden v = W0 x + b0 with x = (1, 0, -1).
  const std::vector<double> x = {1.0, 0.0, -1.0};
  double h[4];
  for (int o = 0; o < 4; ++o) h[o] = 1.0 / (1.0 + std::exp(-(w0(o, 0) - w0(o, 2) + b0(o))));
  const std::vector<double> y = Forward(net, x);
  for (int k = 0; k < 2; ++k) {
    double v = b1(k);
    for (int o = 0; o < 4; ++o) v += w1(k, o) * h[o];
    EXPECT_NEAR(y[k], 1.0 / (1.0 + std::exp(-v)), 1e-15);
  }
}

TEST(Mlp, SlopeScalesThePreActivation) {
  Mlp a = Mlp::Random({4, 5, 3}, 2.0, 9);
  Mlp b({4, 5, 3}, 1.0);
  for (int l = 0; l < 2; ++l) {
    b.SetWeights(l, 2.0 * a.GetWeights(l));
    b.SetBias(l, 2.0 * a.GetBias(l));
  }
  const RowMatrix X = RandomRows(10, 4, 1);
  const RowMatrix ya = a.ForwardBatch(X);
  const RowMatrix yb = b.ForwardBatch(X);
  EXPECT_LT((ya - yb).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(Mlp, SaturatesWithoutNaN) {
  Mlp net({1, 1}, 1.0);
  net.SetWeights(0, Eigen::MatrixXd::Constant(1, 1, 1.0));
  for (double x : {-1e6, -800.0, -40.0, 40.0, 800.0, 1e6}) {
    const double y = Forward(net, {x})[0];
    EXPECT_TRUE(std::isfinite(y));
    EXPECT_GE(y, 0.0);
    EXPECT_LE(y, 1.0);
    EXPECT_NEAR(y, x > 0 ? 1.0 : 0.0, 1e-15);
  }
}

TEST(Mlp, CopyIsDeepAndMoveKeepsContent) {
  const Mlp original = Mlp::Random({10, 12, 6, 2}, 1.5, 21);
  Mlp copy = original;
  EXPECT_TRUE(SameParams(copy, original));
  EXPECT_EQ(copy.slope(), 1.5);
  copy.SetBias(2, Eigen::VectorXd::Constant(2, 9.0));
  EXPECT_FALSE(SameParams(copy, original));
  EXPECT_NE(original.GetBias(2)(0), 9.0);

  Mlp assigned({2, 1}, 1.0);
  assigned = original;
  EXPECT_TRUE(SameParams(assigned, original));
  EXPECT_EQ(assigned.layer_sizes(), original.layer_sizes());
  // Forward works on a copy of a different shape (views are rebuilt, not copied pointers).
  const std::vector<double> x(10, 0.3);
  EXPECT_EQ(Forward(assigned, x), Forward(original, x));

  Mlp moved = std::move(copy);
  EXPECT_EQ(moved.GetBias(2)(0), 9.0);
  Mlp move_assigned;
  move_assigned = std::move(moved);
  EXPECT_EQ(move_assigned.GetBias(2)(1), 9.0);
  EXPECT_EQ(move_assigned.slope(), 1.5);
}

Model MakeModel() {
  Model m;
  m.net = Mlp({2, 2}, 1.0);
  // Output 0 follows input 0, output 1 follows input 1 (weights 10, no bias).
  Eigen::MatrixXd w(2, 2);
  w << 10, 0, 0, 10;
  m.net.SetWeights(0, w);
  m.norm.mean = {1.0, -2.0};
  m.norm.scale = {2.0, 0.5};
  m.output_names = {"sweep_ball", "block"};
  m.threshold = 0.6;
  return m;
}

TEST(Model, PredictNormalisesThenForwards) {
  const Model m = MakeModel();
  const std::vector<double> raw = {2.0, -2.25};  // normalised: 0.5, -0.5
  std::vector<double> y(2);
  m.Predict(raw, y);
  EXPECT_NEAR(y[0], 1.0 / (1.0 + std::exp(-5.0)), 1e-15);
  EXPECT_NEAR(y[1], 1.0 / (1.0 + std::exp(5.0)), 1e-15);
  RowMatrix X(1, 2);
  X << 2.0, -2.25;
  const RowMatrix Y = m.PredictBatch(X);
  EXPECT_EQ(Y(0, 0), y[0]);
  EXPECT_EQ(Y(0, 1), y[1]);
}

TEST(Model, DecideIsArgmaxAboveThreshold) {
  const Model m = MakeModel();  // threshold 0.6
  // Both low: none.
  EXPECT_EQ(m.Decide(std::vector<double>{1.0 - 2.0, -2.0 - 0.5}), -1);
  // Output 0 high.
  EXPECT_EQ(m.Decide(std::vector<double>{1.0 + 2.0, -2.0}), 0);
  // Output 1 higher than output 0, both above threshold.
  EXPECT_EQ(m.Decide(std::vector<double>{1.0 + 0.2, -2.0 + 0.5}), 1);
  // Largest output just below the threshold: sigmoid(v) = 0.59 -> none; 0.61 -> decides.
  const double v_low = std::log(0.59 / 0.41) / 10.0;   // normalised input giving 0.59
  const double v_high = std::log(0.61 / 0.39) / 10.0;  // giving 0.61
  EXPECT_EQ(m.Decide(std::vector<double>{1.0 + 2.0 * v_low, -2.0 - 0.5}), -1);
  EXPECT_EQ(m.Decide(std::vector<double>{1.0 + 2.0 * v_high, -2.0 - 0.5}), 0);
}

}  // namespace
}  // namespace soty::nn
