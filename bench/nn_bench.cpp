// Speed of the intervention MLP (10-12-6-2, sigmoid, double precision): one forward pass, a
// batched forward pass over 18,000 rows (a 5-minute log at 60 Hz), and training throughput on
// 10,000 rows, online SGD and mini-batches of 32. Counters ending in _per_* are printed in
// seconds with an SI prefix (n = nanoseconds). Run: build/bin/nn_bench (see docs/nn.md).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

#include "soty/core/random.hpp"
#include "soty/nn/mlp.hpp"
#include "soty/nn/trainer.hpp"

namespace {

using soty::nn::RowMatrix;

RowMatrix Rows(int n, std::uint64_t seed) {
  soty::Rng rng(seed);
  RowMatrix X(n, 10);
  for (int r = 0; r < n; ++r)
    for (int i = 0; i < 10; ++i) X(r, i) = soty::Normal(rng);
  return X;
}

// A 10-variable problem with a nonlinear boundary; targets as in the datasets (one-hot or
// both 0 for none).
RowMatrix Targets(const RowMatrix& X) {
  RowMatrix T = RowMatrix::Zero(X.rows(), 2);
  for (Eigen::Index r = 0; r < X.rows(); ++r) {
    const double s = X(r, 0) * X(r, 1) + 0.5 * X(r, 2) - 0.3 * X(r, 3) * X(r, 3);
    if (s > 0.6) T(r, 0) = 1.0;
    else if (s < -0.6) T(r, 1) = 1.0;
  }
  return T;
}

// The machine is shared: with --benchmark_repetitions=N the minimum over repetitions is the
// figure least disturbed by other processes (reported next to mean and median).
double Min(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

benchmark::Counter PerItem(double items) {
  return benchmark::Counter(items, benchmark::Counter::kIsIterationInvariantRate |
                                       benchmark::Counter::kInvert);
}

void BM_Forward(benchmark::State& state) {
  const soty::nn::Mlp net = soty::nn::Mlp::Random({10, 12, 6, 2}, 1.0, 1);
  const RowMatrix X = Rows(1024, 2);
  double out[2];
  int r = 0;
  for (auto _ : state) {
    net.Forward(std::span<const double>(X.row(r).data(), 10), out);
    benchmark::DoNotOptimize(out);
    r = (r + 1) & 1023;
  }
  state.counters["per_forward"] = PerItem(1.0);
}
BENCHMARK(BM_Forward)->ComputeStatistics("min", Min);

void BM_ForwardBatch(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const soty::nn::Mlp net = soty::nn::Mlp::Random({10, 12, 6, 2}, 1.0, 1);
  const RowMatrix X = Rows(n, 3);
  for (auto _ : state) {
    RowMatrix Y = net.ForwardBatch(X);
    benchmark::DoNotOptimize(Y.data());
  }
  state.counters["per_row"] = PerItem(n);
}
BENCHMARK(BM_ForwardBatch)->Arg(18000)->ComputeStatistics("min", Min);

// Train() end to end (split, normalisation, initialisation, epochs) with no validation split,
// so every row is trained on in every epoch.
void BM_Train(benchmark::State& state) {
  const int n = 10000;
  const int epochs = 20;
  const RowMatrix X = Rows(n, 4);
  const RowMatrix T = Targets(X);
  soty::nn::TrainOptions o;
  o.batch_size = static_cast<int>(state.range(0));
  o.learning_rate = o.batch_size == 1 ? 0.01 : 0.3;
  o.loss = state.range(1) == 0 ? soty::nn::Loss::kMse : soty::nn::Loss::kCrossEntropy;
  o.epochs = epochs;
  o.validation_fraction = 0.0;
  o.patience = 0;
  for (auto _ : state) {
    soty::nn::TrainResult r = soty::nn::Train(X, T, {}, o);
    benchmark::DoNotOptimize(r.model.training.final_loss);
  }
  state.counters["per_sample_epoch"] = PerItem(static_cast<double>(n) * epochs);
}
BENCHMARK(BM_Train)
    ->ArgNames({"batch", "xent"})
    ->Args({1, 0})
    ->Args({32, 0})
    ->Args({1, 1})
    ->Args({32, 1})
    ->Unit(benchmark::kMillisecond)
    ->ComputeStatistics("min", Min);

}  // namespace

BENCHMARK_MAIN();
