// Trainer: exact gradients (finite differences on every parameter), the update rule, learning
// a nonlinear problem, determinism, early stopping, validation of options and data.
#include "soty/nn/trainer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <ostream>
#include <string>
#include <vector>

#include "nn/mlp_impl.hpp"
#include "soty/core/error.hpp"
#include "soty/core/log.hpp"
#include "soty/core/random.hpp"
#include "soty/nn/metrics.hpp"

namespace soty::nn {
namespace {

RowMatrix RandomRows(int n, int d, std::uint64_t seed, double sd = 1.0) {
  Rng rng(seed);
  RowMatrix X(n, d);
  for (int r = 0; r < n; ++r)
    for (int i = 0; i < d; ++i) X(r, i) = Normal(rng, 0.0, sd);
  return X;
}

RowMatrix RandomTargets(int n, int m, std::uint64_t seed) {
  Rng rng(seed);
  RowMatrix T(n, m);
  for (int r = 0; r < n; ++r)
    for (int k = 0; k < m; ++k) T(r, k) = Uniform01(rng);
  return T;
}

// Sixth-order central difference of the loss in one parameter: truncation O(h^6), rounding
// about eps * loss / h, small enough to resolve gradients down to ~1e-8 within 1e-6.
template <class Set>
double NumericDerivative(Mlp net, const RowMatrix& X, const RowMatrix& T, Loss loss,
                         double value, Set set) {
  const double h = 1e-2 * std::max(1.0, std::fabs(value));
  auto f = [&](double v) {
    set(net, v);
    return LossAndGradient(net, X, T, loss, nullptr);
  };
  const double d1 = f(value + h) - f(value - h);
  const double d2 = f(value + 2 * h) - f(value - 2 * h);
  const double d3 = f(value + 3 * h) - f(value - 3 * h);
  return (45.0 * d1 - 9.0 * d2 + d3) / (60.0 * h);
}

double RelativeError(double a, double b) {
  return std::fabs(a - b) / std::max({std::fabs(a), std::fabs(b), 1e-10});
}

struct GradCase {
  std::vector<int> sizes;
  double slope;
  Loss loss;
};

void PrintTo(const GradCase& c, std::ostream* os) {
  for (std::size_t l = 0; l < c.sizes.size(); ++l) *os << (l ? "-" : "") << c.sizes[l];
  *os << " slope " << c.slope << " " << LossName(c.loss);
}

class GradientCheck : public ::testing::TestWithParam<GradCase> {};

TEST_P(GradientCheck, EveryWeightAndBiasMatchesFiniteDifferences) {
  const GradCase c = GetParam();
  const Mlp net = Mlp::Random(c.sizes, c.slope, 17);
  const RowMatrix X = RandomRows(9, c.sizes.front(), 3);
  RowMatrix T = RandomTargets(9, c.sizes.back(), 4);
  T.row(0).setZero();  // a "none" row
  T(1, 0) = 1.0;
  Gradients g;
  const double loss = LossAndGradient(net, X, T, c.loss, &g);
  EXPECT_NEAR(loss, LossAndGradient(net, X, T, c.loss, nullptr), 1e-15 * loss);
  ASSERT_EQ(static_cast<int>(g.weights.size()), net.num_weight_layers());
  double worst = 0.0;
  int checked = 0;
  for (int l = 0; l < net.num_weight_layers(); ++l) {
    const Eigen::MatrixXd w = net.GetWeights(l);
    ASSERT_EQ(g.weights[l].rows(), w.rows());
    ASSERT_EQ(g.weights[l].cols(), w.cols());
    for (Eigen::Index o = 0; o < w.rows(); ++o) {
      for (Eigen::Index i = 0; i < w.cols(); ++i) {
        const double fd = NumericDerivative(net, X, T, c.loss, w(o, i), [&](Mlp& n, double v) {
          Eigen::MatrixXd m = w;
          m(o, i) = v;
          n.SetWeights(l, m);
        });
        const double err = RelativeError(fd, g.weights[l](o, i));
        worst = std::max(worst, err);
        EXPECT_LT(err, 1e-6) << "layer " << l << " w(" << o << "," << i << ") analytic "
                             << g.weights[l](o, i) << " numeric " << fd;
        ++checked;
      }
      const Eigen::VectorXd b = net.GetBias(l);
      const double fd = NumericDerivative(net, X, T, c.loss, b(o), [&](Mlp& n, double v) {
        Eigen::VectorXd m = b;
        m(o) = v;
        n.SetBias(l, m);
      });
      const double err = RelativeError(fd, g.biases[l](o));
      worst = std::max(worst, err);
      EXPECT_LT(err, 1e-6) << "layer " << l << " b(" << o << ")";
      ++checked;
    }
  }
  int params = 0;
  for (std::size_t l = 0; l + 1 < c.sizes.size(); ++l) params += (c.sizes[l] + 1) * c.sizes[l + 1];
  EXPECT_EQ(checked, params);
  RecordProperty("worst_relative_error", std::to_string(worst));
  std::printf("worst relative error %.3g over %d parameters\n", worst, checked);
}

INSTANTIATE_TEST_SUITE_P(
    Nets, GradientCheck,
    ::testing::Values(GradCase{{10, 12, 6, 2}, 1.0, Loss::kMse},
                      GradCase{{10, 12, 6, 2}, 1.0, Loss::kCrossEntropy},
                      GradCase{{10, 12, 6, 2}, 2.0, Loss::kMse},
                      GradCase{{10, 12, 6, 2}, 0.5, Loss::kCrossEntropy},
                      // A class set of three (e.g. sweep_ball, block, keeper_out): 10-12-6-3.
                      GradCase{{10, 12, 6, 3}, 1.0, Loss::kMse},
                      GradCase{{10, 12, 6, 3}, 1.0, Loss::kCrossEntropy},
                      GradCase{{3, 7, 5, 4, 3}, 1.5, Loss::kMse},
                      GradCase{{3, 7, 5, 4, 3}, 1.5, Loss::kCrossEntropy},
                      GradCase{{4, 1}, 1.0, Loss::kMse},
                      GradCase{{4, 1}, 1.0, Loss::kCrossEntropy}));

// Flat copy of all parameters.
std::vector<double> Params(const Mlp& net) {
  std::vector<double> p;
  for (int l = 0; l < net.num_weight_layers(); ++l) {
    const Eigen::MatrixXd w = net.GetWeights(l);
    p.insert(p.end(), w.data(), w.data() + w.size());
    const Eigen::VectorXd b = net.GetBias(l);
    p.insert(p.end(), b.data(), b.data() + b.size());
  }
  return p;
}

// w <- w + v with v <- mu v - lr (g + decay w) (decay on weights only), in the Params order.
void Step(Mlp& net, const Gradients& g, std::vector<Eigen::MatrixXd>& vw,
          std::vector<Eigen::VectorXd>& vb, double lr, double mu, double decay) {
  for (int l = 0; l < net.num_weight_layers(); ++l) {
    Eigen::MatrixXd w = net.GetWeights(l);
    Eigen::VectorXd b = net.GetBias(l);
    vw[l] = mu * vw[l] - lr * (g.weights[l] + decay * w);
    vb[l] = mu * vb[l] - lr * g.biases[l];
    net.SetWeights(l, w + vw[l]);
    net.SetBias(l, b + vb[l]);
  }
}

void ExpectClose(const std::vector<double>& a, const std::vector<double>& b, double tol) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_NEAR(a[k], b[k], tol) << "param " << k;
}

TEST(Trainer, FullBatchEpochIsOneGradientStepWithDecay) {
  for (const std::vector<int>& sizes : {std::vector<int>{10, 12, 6, 2}, std::vector<int>{3, 4, 2}}) {
    const RowMatrix X = RandomRows(20, sizes.front(), 8, 3.0);
    const RowMatrix T = RandomTargets(20, sizes.back(), 9);
    TrainOptions o;
    o.layer_sizes = sizes;
    o.epochs = 1;
    o.batch_size = 20;
    o.validation_fraction = 0.0;
    o.patience = 0;
    o.learning_rate = 0.3;
    o.momentum = 0.5;
    o.weight_decay = 0.01;
    o.seed = 77;
    const TrainResult r = Train(X, T, {}, o);

    Mlp want = Mlp::Random(sizes, 1.0, 77);
    const RowMatrix Xn = Normalize(FitNormalizer(X, o.std_floor), X);
    Gradients g;
    LossAndGradient(want, Xn, T, Loss::kMse, &g);
    std::vector<Eigen::MatrixXd> vw;
    std::vector<Eigen::VectorXd> vb;
    for (int l = 0; l < want.num_weight_layers(); ++l) {
      vw.push_back(Eigen::MatrixXd::Zero(g.weights[l].rows(), g.weights[l].cols()));
      vb.push_back(Eigen::VectorXd::Zero(g.biases[l].size()));
    }
    Step(want, g, vw, vb, o.learning_rate, o.momentum, o.weight_decay);
    ExpectClose(Params(r.model.net), Params(want), 1e-13);
  }
}

TEST(Trainer, OnlineEpochIsSequentialMomentumSteps) {
  // Two rows: the epoch visits them in one of two orders; one must match exactly.
  const std::vector<int> sizes = {10, 12, 6, 2};
  const RowMatrix X = RandomRows(2, 10, 5, 2.0);
  const RowMatrix T = RandomTargets(2, 2, 6);
  TrainOptions o;
  o.epochs = 1;
  o.batch_size = 1;
  o.validation_fraction = 0.0;
  o.patience = 0;
  o.learning_rate = 0.2;
  o.momentum = 0.9;
  o.loss = Loss::kCrossEntropy;
  o.seed = 3;
  const TrainResult r = Train(X, T, {}, o);
  const RowMatrix Xn = Normalize(FitNormalizer(X, o.std_floor), X);
  double best = 1e9;
  for (int first : {0, 1}) {
    Mlp net = Mlp::Random(sizes, 1.0, 3);
    std::vector<Eigen::MatrixXd> vw;
    std::vector<Eigen::VectorXd> vb;
    for (int l = 0; l < 3; ++l) {
      vw.push_back(Eigen::MatrixXd::Zero(sizes[l + 1], sizes[l]));
      vb.push_back(Eigen::VectorXd::Zero(sizes[l + 1]));
    }
    for (int row : {first, 1 - first}) {
      Gradients g;
      LossAndGradient(net, Xn.row(row), T.row(row), Loss::kCrossEntropy, &g);
      Step(net, g, vw, vb, o.learning_rate, o.momentum, 0.0);
    }
    const std::vector<double> a = Params(net), b = Params(r.model.net);
    double diff = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k) diff = std::max(diff, std::fabs(a[k] - b[k]));
    best = std::min(best, diff);
  }
  EXPECT_LT(best, 1e-13);
}

// Loss and gradient written plainly, row after row, from the accessors with std::exp: the
// reference for the kernels, which sum a batch's rows in lanes of 8 for the default net.
double NaiveLossAndGradient(const Mlp& net, const RowMatrix& X, const RowMatrix& T, Loss loss,
                            Gradients* g) {
  const int L = net.num_weight_layers();
  const double a = net.slope();
  g->weights.clear();
  g->biases.clear();
  for (int l = 0; l < L; ++l) {
    g->weights.push_back(Eigen::MatrixXd::Zero(net.GetWeights(l).rows(), net.GetWeights(l).cols()));
    g->biases.push_back(Eigen::VectorXd::Zero(net.GetBias(l).size()));
  }
  double total = 0.0;
  for (Eigen::Index r = 0; r < X.rows(); ++r) {
    std::vector<Eigen::VectorXd> y = {X.row(r).transpose()};
    Eigen::VectorXd v;
    for (int l = 0; l < L; ++l) {
      v = net.GetWeights(l) * y.back() + net.GetBias(l);
      y.push_back((1.0 / (1.0 + (-a * v).array().exp())).matrix());
    }
    const Eigen::VectorXd t = T.row(r).transpose();
    const Eigen::VectorXd& out = y.back();
    Eigen::VectorXd d(out.size());
    for (Eigen::Index k = 0; k < out.size(); ++k) {
      if (loss == Loss::kMse) {
        total += 0.5 * (out(k) - t(k)) * (out(k) - t(k));
        d(k) = (out(k) - t(k)) * a * out(k) * (1.0 - out(k));
      } else {
        total += -(t(k) * std::log(out(k)) + (1.0 - t(k)) * std::log(1.0 - out(k)));
        d(k) = a * (out(k) - t(k));
      }
    }
    for (int l = L - 1; l >= 0; --l) {
      g->weights[l] += d * y[l].transpose();
      g->biases[l] += d;
      if (l > 0)
        d = ((net.GetWeights(l).transpose() * d).array() * a * y[l].array() *
             (1.0 - y[l].array()))
                .matrix();
    }
  }
  const double n = static_cast<double>(X.rows());
  for (int l = 0; l < L; ++l) {
    g->weights[l] /= n;
    g->biases[l] /= n;
  }
  return total / n;
}

TEST(Trainer, BatchGradientMatchesRowByRowReference) {
  // 1, 7, 8, 9 and 37 rows: a partial lane group, one full, full plus partial, several.
  for (const std::vector<int>& sizes : {std::vector<int>{10, 12, 6, 2}, std::vector<int>{3, 5, 2}}) {
    const Mlp net = Mlp::Random(sizes, 1.3, 21);
    for (int n : {1, 7, 8, 9, 37}) {
      const RowMatrix X = RandomRows(n, sizes.front(), 30 + n, 1.5);
      RowMatrix T = RandomTargets(n, sizes.back(), 40 + n);
      T.row(0).setZero();
      for (Loss loss : {Loss::kMse, Loss::kCrossEntropy}) {
        Gradients got, want;
        const double l_got = LossAndGradient(net, X, T, loss, &got);
        const double l_want = NaiveLossAndGradient(net, X, T, loss, &want);
        // Bound: the sums run in another order (lanes, then a tree); std::exp against the
        // kernels' exp (< 3 ulp); gradients here are O(0.1), so 1e-13 absolute is ~1e3 ulp.
        EXPECT_NEAR(l_got, l_want, 1e-13 * std::max(1.0, l_want)) << n << " rows";
        for (int l = 0; l < net.num_weight_layers(); ++l) {
          EXPECT_LT((got.weights[l] - want.weights[l]).cwiseAbs().maxCoeff(), 1e-13)
              << n << " rows, layer " << l << " " << LossName(loss);
          EXPECT_LT((got.biases[l] - want.biases[l]).cwiseAbs().maxCoeff(), 1e-13)
              << n << " rows, layer " << l << " " << LossName(loss);
        }
      }
    }
  }
}

TEST(Trainer, MiniBatchEpochIsOneMomentumStepPerBatch) {
  // 21 rows in a given order, batches of 8, 8 and 5, against per-batch LossAndGradient steps.
  for (const std::vector<int>& sizes : {std::vector<int>{10, 12, 6, 2}, std::vector<int>{3, 4, 2}}) {
    const int n = 21;
    const RowMatrix X = RandomRows(n, sizes.front(), 12, 1.5);
    const RowMatrix T = RandomTargets(n, sizes.back(), 13);
    const std::vector<std::int64_t> order = {4,  17, 0, 9,  12, 3,  20, 1,  8, 15, 6,
                                             11, 2,  19, 5, 14, 7,  18, 10, 16, 13};
    const double lr = 0.3, mu = 0.7, decay = 0.02;
    Mlp got = Mlp::Random(sizes, 1.0, 5);
    Mlp want = got;
    std::vector<double> vel(detail::MlpAccess::Of(got).params.size(), 0.0), grad(vel.size(), 0.0);
    detail::EpochArgs args;
    args.X = X.data();
    args.T = T.data();
    args.order = order.data();
    args.n = n;
    args.batch_size = 8;
    args.learning_rate = lr;
    args.momentum = mu;
    args.weight_decay = decay;
    args.loss = detail::LossKind::kMse;
    const double loss = detail::TrainEpoch(detail::MlpAccess::Of(got).View(), vel.data(), grad.data(), args);

    std::vector<Eigen::MatrixXd> vw;
    std::vector<Eigen::VectorXd> vb;
    for (int l = 0; l < want.num_weight_layers(); ++l) {
      vw.push_back(Eigen::MatrixXd::Zero(sizes[l + 1], sizes[l]));
      vb.push_back(Eigen::VectorXd::Zero(sizes[l + 1]));
    }
    double want_loss = 0.0;
    for (int start = 0; start < n; start += 8) {
      const int rows = std::min(8, n - start);
      RowMatrix Xb(rows, X.cols()), Tb(rows, T.cols());
      for (int k = 0; k < rows; ++k) {
        Xb.row(k) = X.row(order[start + k]);
        Tb.row(k) = T.row(order[start + k]);
      }
      Gradients g;
      want_loss += rows * LossAndGradient(want, Xb, Tb, Loss::kMse, &g);
      Step(want, g, vw, vb, lr, mu, decay);
    }
    EXPECT_NEAR(loss, want_loss, 1e-12 * want_loss);
    ExpectClose(Params(got), Params(want), 1e-13);
  }
}

// Three classes on concentric rings in 2D, with gaps between them: inside r < 0.35 class 1,
// 0.5 < r < 0.75 class 2, 0.9 < r < 1.2 none (both targets 0).
void Rings(int n, std::uint64_t seed, RowMatrix* X, RowMatrix* T, std::vector<int>* y) {
  Rng rng(seed);
  *X = RowMatrix(n, 2);
  *T = RowMatrix::Zero(n, 2);
  y->assign(static_cast<std::size_t>(n), 0);
  const double bands[3][2] = {{0.0, 0.35}, {0.5, 0.75}, {0.9, 1.2}};
  for (int r = 0; r < n; ++r) {
    const int c = static_cast<int>(UniformIndex(rng, 3));
    const double rad = Uniform(rng, bands[c][0], bands[c][1]);
    const double phi = Uniform(rng, -std::numbers::pi, std::numbers::pi);
    (*X)(r, 0) = rad * std::cos(phi);
    (*X)(r, 1) = rad * std::sin(phi);
    const int cls = c == 2 ? 0 : c + 1;
    (*y)[r] = cls;
    if (cls > 0) (*T)(r, cls - 1) = 1.0;
  }
}

TEST(Trainer, LearnsConcentricRingsOnlineAndMiniBatch) {
  RowMatrix X, T, Xt, Tt;
  std::vector<int> y, yt;
  Rings(3000, 1, &X, &T, &y);
  Rings(2000, 2, &Xt, &Tt, &yt);
  for (int batch : {1, 16}) {
    for (Loss loss : {Loss::kMse, Loss::kCrossEntropy}) {
      TrainOptions o;
      o.layer_sizes = {2, 12, 6, 2};
      o.batch_size = batch;
      o.learning_rate = batch == 1 ? 0.05 : 0.5;
      o.loss = loss;
      o.epochs = 150;
      o.patience = 30;
      o.seed = 11;
      const TrainResult r = Train(X, T, y, o);
      const Metrics m = Evaluate(r.model, Xt, yt);
      EXPECT_GT(m.accuracy, 0.95) << "batch " << batch << " loss " << LossName(loss);
      EXPECT_GT(r.model.training.val_accuracy, 0.95);
      EXPECT_EQ(r.num_train + r.num_val, 3000);
      EXPECT_EQ(r.num_val, 600);
    }
  }
}

// The default 10-input shape on a nonlinear 10-variable problem.
void TenVariables(int n, std::uint64_t seed, RowMatrix* X, RowMatrix* T) {
  *X = RandomRows(n, 10, seed);
  *T = RowMatrix::Zero(n, 2);
  for (int r = 0; r < n; ++r) {
    const auto x = X->row(r);
    const double s = x(0) * x(1) + 0.5 * x(2) - 0.3 * x(3) * x(3);
    if (s > 0.6) (*T)(r, 0) = 1.0;
    else if (s < -0.6) (*T)(r, 1) = 1.0;
    (*X)(r, 4) = 3.0 + 1e-5 * x(4);  // a nearly constant column (std below the floor)
  }
}

TEST(Trainer, LearnsTenVariableProblemWithTheDefaultNet) {
  RowMatrix X, T, Xt, Tt;
  TenVariables(4000, 1, &X, &T);
  TenVariables(2000, 2, &Xt, &Tt);
  TrainOptions o;  // the defaults: online SGD, lr 0.01, momentum 0.9, MSE
  o.epochs = 200;
  const TrainResult r = Train(X, T, {}, o);
  const Metrics m = Evaluate(r.model, Xt, ClassesFromTargets(Tt));
  EXPECT_GT(m.accuracy, 0.93);
  EXPECT_EQ(r.model.norm.scale[4], o.std_floor);
  EXPECT_EQ(r.model.feature_names.size(), 10u);
  EXPECT_EQ(r.model.output_names, (std::vector<std::string>{"sweep_ball", "block"}));
}

TEST(Trainer, SameSeedSameBitsDifferentSeedDifferentWeights) {
  RowMatrix X, T;
  TenVariables(500, 3, &X, &T);
  for (int batch : {1, 32}) {
    TrainOptions o;
    o.epochs = 10;
    o.batch_size = batch;
    o.learning_rate = batch == 1 ? 0.05 : 0.5;
    o.seed = 123;
    const TrainResult a = Train(X, T, {}, o);
    const TrainResult b = Train(X, T, {}, o);
    o.seed = 124;
    const TrainResult c = Train(X, T, {}, o);
    EXPECT_EQ(Params(a.model.net), Params(b.model.net));  // bit for bit
    EXPECT_NE(Params(a.model.net), Params(c.model.net));
    EXPECT_EQ(a.model.uuid, b.model.uuid);
    EXPECT_NE(a.model.uuid, c.model.uuid);
    ASSERT_EQ(a.history.size(), b.history.size());
    for (std::size_t k = 0; k < a.history.size(); ++k)
      EXPECT_EQ(a.history[k].train_loss, b.history[k].train_loss);
  }
}

TEST(Trainer, EarlyStoppingRestoresTheBestEpoch) {
  // Random labels: the validation loss soon rises while the training loss falls.
  const RowMatrix X = RandomRows(300, 10, 4);
  RowMatrix T = RowMatrix::Zero(300, 2);
  Rng rng(5);
  for (int r = 0; r < 300; ++r) T(r, static_cast<Eigen::Index>(UniformIndex(rng, 2))) = 1.0;
  TrainOptions o;
  o.layer_sizes = {10, 40, 20, 2};
  o.learning_rate = 0.2;
  o.epochs = 400;
  o.patience = 8;
  o.seed = 9;
  const TrainResult r = Train(X, T, {}, o);
  ASSERT_TRUE(r.stopped_early);
  EXPECT_EQ(static_cast<int>(r.history.size()), r.best_epoch + o.patience);
  double min_val = 1e9;
  for (const EpochRecord& e : r.history) min_val = std::min(min_val, e.val_loss);
  EXPECT_EQ(r.history[r.best_epoch - 1].val_loss, min_val);
  EXPECT_LT(r.history.back().train_loss, r.history[r.best_epoch - 1].train_loss);
  EXPECT_EQ(r.model.training.epochs, static_cast<int>(r.history.size()));
  // The kept weights are those after best_epoch epochs: rerun exactly that long.
  TrainOptions o2 = o;
  o2.epochs = r.best_epoch;
  o2.patience = 0;
  const TrainResult again = Train(X, T, {}, o2);
  EXPECT_FALSE(again.stopped_early);
  EXPECT_EQ(Params(again.model.net), Params(r.model.net));
}

TEST(Trainer, ReportsProgressEveryEpoch) {
  std::vector<std::string> details;
  std::vector<long long> done;
  SetProgressSink([&](const ProgressEvent& e) {
    EXPECT_EQ(e.task, "train");
    details.emplace_back(e.detail);
    done.push_back(e.done);
  });
  RowMatrix X, T;
  TenVariables(100, 1, &X, &T);
  TrainOptions o;
  o.epochs = 5;
  o.patience = 0;
  const TrainResult r = Train(X, T, {}, o);
  o.validation_fraction = 0.0;
  const TrainResult nv = Train(X, T, {}, o);
  SetProgressSink(nullptr);
  ASSERT_EQ(details.size(), 10u);
  EXPECT_EQ(done, (std::vector<long long>{1, 2, 3, 4, 5, 1, 2, 3, 4, 5}));
  EXPECT_EQ(details[0].rfind("loss ", 0), 0u);
  EXPECT_NE(details[0].find(" val_acc "), std::string::npos);
  EXPECT_EQ(details[5].find("val_acc"), std::string::npos);
  EXPECT_TRUE(std::isnan(nv.history[0].val_loss));
  EXPECT_EQ(nv.num_val, 0);
  EXPECT_EQ(nv.best_epoch, 5);
  // With no validation rows the normaliser sees every row.
  const Normalizer all = FitNormalizer(X, o.std_floor);
  EXPECT_EQ(nv.model.norm.mean, all.mean);
  EXPECT_EQ(nv.model.norm.scale, all.scale);
  EXPECT_NE(r.model.norm.mean, all.mean);  // fitted on the training split only
}

TEST(TrainOptions, DefaultsAreValidAndBadValuesAreRejected) {
  std::string why;
  EXPECT_TRUE(TrainOptions{}.IsValid(&why)) << why;
  EXPECT_TRUE(TrainOptions{}.IsValid(nullptr));
  auto bad = [](auto mutate, const char* field) {
    TrainOptions o;
    mutate(o);
    std::string w;
    EXPECT_FALSE(o.IsValid(&w)) << field;
    EXPECT_NE(w.find(field), std::string::npos) << w;
    EXPECT_FALSE(o.IsValid(nullptr));
  };
  bad([](TrainOptions& o) { o.layer_sizes = {10}; }, "layer_sizes");
  bad([](TrainOptions& o) { o.layer_sizes = {10, 0, 2}; }, "layer_sizes");
  bad([](TrainOptions& o) { o.slope = 0.0; }, "slope");
  bad([](TrainOptions& o) { o.learning_rate = 0.0; }, "learning_rate");
  bad([](TrainOptions& o) { o.learning_rate = std::nan(""); }, "learning_rate");
  bad([](TrainOptions& o) { o.momentum = 1.0; }, "momentum");
  bad([](TrainOptions& o) { o.momentum = -0.1; }, "momentum");
  bad([](TrainOptions& o) { o.epochs = 0; }, "epochs");
  bad([](TrainOptions& o) { o.batch_size = 0; }, "batch_size");
  bad([](TrainOptions& o) { o.validation_fraction = 1.0; }, "validation_fraction");
  bad([](TrainOptions& o) { o.validation_fraction = -0.1; }, "validation_fraction");
  bad([](TrainOptions& o) { o.patience = -1; }, "patience");
  bad([](TrainOptions& o) { o.weight_decay = -1e-3; }, "weight_decay");
  bad([](TrainOptions& o) { o.std_floor = 0.0; }, "std_floor");
  bad([](TrainOptions& o) { o.threshold = 1.0; }, "threshold");
  bad([](TrainOptions& o) { o.threshold = 0.0; }, "threshold");
  bad([](TrainOptions& o) { o.feature_names = {"a"}; }, "feature_names");
  bad([](TrainOptions& o) { o.output_names = {"a", "b", "c"}; }, "output_names");
  bad([](TrainOptions& o) { o.loss = static_cast<Loss>(7); }, "loss");
}

TEST(Trainer, RejectsBadOptionsAndData) {
  RowMatrix X, T;
  TenVariables(50, 1, &X, &T);
  TrainOptions o;
  o.epochs = 1;
  TrainOptions bad = o;
  bad.momentum = 2.0;
  EXPECT_THROW(Train(X, T, {}, bad), UsageError);
  auto data_error = [&](const RowMatrix& x, const RowMatrix& t, std::vector<int> cls,
                        const std::string& field) {
    try {
      Train(x, t, cls, o);
      ADD_FAILURE() << "no error for " << field;
    } catch (const DataError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
    }
  };
  data_error(X.leftCols(9), T, {}, "X");
  data_error(X, T.leftCols(1), {}, "T");
  data_error(X.topRows(40), T, {}, "T");
  data_error(RowMatrix(0, 10), RowMatrix(0, 2), {}, "X");
  RowMatrix Xn = X;
  Xn(3, 3) = std::nan("");
  data_error(Xn, T, {}, "X");
  RowMatrix Tn = T;
  Tn(2, 1) = 1.5;
  data_error(X, Tn, {}, "T");
  data_error(X, T, std::vector<int>(49, 0), "classes");
  data_error(X, T, std::vector<int>(50, 3), "classes");
}

TEST(Trainer, LossNamesRoundTrip) {
  EXPECT_EQ(LossName(Loss::kMse), "mse");
  EXPECT_EQ(LossName(Loss::kCrossEntropy), "cross_entropy");
  EXPECT_EQ(LossFromName("mse"), Loss::kMse);
  EXPECT_EQ(LossFromName("cross_entropy"), Loss::kCrossEntropy);
  EXPECT_FALSE(LossFromName("hinge").has_value());
}

TEST(Trainer, ClassesFromTargets) {
  RowMatrix T(4, 2);
  T << 0, 0, 1, 0, 0.2, 0.9, 0.49, 0.3;
  EXPECT_EQ(ClassesFromTargets(T), (std::vector<int>{0, 1, 2, 0}));
  EXPECT_EQ(ClassesFromTargets(T, 0.25), (std::vector<int>{0, 1, 2, 1}));
}

}  // namespace
}  // namespace soty::nn
