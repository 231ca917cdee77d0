// soty's MLP against FANN 2.2 (double precision, libdoublefann) on the same data, net and
// schedule, measured in one run: training time per sample per epoch, time per forward pass,
// and held-out accuracy of both (counters heldout_accuracy), under the same decision rule.
//
// Data: datasets/train.h5 and datasets/heldout.h5 under SOTY_SOURCE_DIR when both exist,
// else a synthetic 10-variable problem (counter synthetic = 1). Both nets: 10-12-6-2,
// sigmoid slope 1 on every layer (FANN_SIGMOID with steepness 0.5), online backpropagation
// (FANN_TRAIN_INCREMENTAL) with the same learning rate and momentum, linear error function
// (plain MSE), rows shuffled every epoch, inputs normalised by the normaliser fitted on the
// training rows. Counters ending in _per_* are seconds with an SI prefix (n = nanoseconds).
#include <benchmark/benchmark.h>
#include <doublefann.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <vector>

#include "soty/core/random.hpp"
#include "soty/io/dataset.hpp"
#include "soty/nn/metrics.hpp"
#include "soty/nn/trainer.hpp"

namespace {

using soty::nn::RowMatrix;

constexpr int kEpochs = 30;
constexpr double kLearningRate = 0.01;
constexpr double kMomentum = 0.9;

struct Split {
  RowMatrix X;  // raw, shape = [n, 10]
  RowMatrix T;  // shape = [n, 2]
  std::vector<int> y;  // class ids, shape = [n]
};

struct Data {
  Split train;
  Split heldout;
  bool synthetic = false;
  soty::nn::Normalizer norm;
  RowMatrix train_norm;    // normalised with norm
  RowMatrix heldout_norm;  // normalised with norm
};

Split FromDataset(const soty::io::Dataset& d) {
  Split s;
  const Eigen::Index n = static_cast<Eigen::Index>(d.size());
  s.X.resize(n, 10);
  s.T = RowMatrix::Zero(n, 2);
  for (Eigen::Index r = 0; r < n; ++r) {
    for (int i = 0; i < 10; ++i) s.X(r, i) = d.X[r][i];
    const int c = static_cast<int>(d.y[r]);
    s.y.push_back(c);
    if (c > 0) s.T(r, c - 1) = 1.0;
  }
  return s;
}

// The synthetic problem of nn_bench: a nonlinear boundary in 10 standard normal variables.
Split Synthetic(int n, std::uint64_t seed) {
  soty::Rng rng(seed);
  Split s;
  s.X.resize(n, 10);
  s.T = RowMatrix::Zero(n, 2);
  for (int r = 0; r < n; ++r) {
    for (int i = 0; i < 10; ++i) s.X(r, i) = soty::Normal(rng);
    const double v = s.X(r, 0) * s.X(r, 1) + 0.5 * s.X(r, 2) - 0.3 * s.X(r, 3) * s.X(r, 3);
    const int c = v > 0.6 ? 1 : v < -0.6 ? 2 : 0;
    s.y.push_back(c);
    if (c > 0) s.T(r, c - 1) = 1.0;
  }
  return s;
}

const Data& GetData() {
  static const Data data = [] {
    Data d;
    const std::filesystem::path dir = std::filesystem::path(SOTY_SOURCE_DIR) / "datasets";
    if (std::filesystem::exists(dir / "train.h5") && std::filesystem::exists(dir / "heldout.h5")) {
      d.train = FromDataset(soty::io::ReadDataset((dir / "train.h5").string()));
      d.heldout = FromDataset(soty::io::ReadDataset((dir / "heldout.h5").string()));
    } else {
      d.synthetic = true;
      d.train = Synthetic(10000, 1);
      d.heldout = Synthetic(5000, 2);
    }
    d.norm = soty::nn::FitNormalizer(d.train.X, soty::nn::TrainOptions{}.std_floor);
    d.train_norm = soty::nn::Normalize(d.norm, d.train.X);
    d.heldout_norm = soty::nn::Normalize(d.norm, d.heldout.X);
    return d;
  }();
  return data;
}

double Min(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

benchmark::Counter PerItem(double items) {
  return benchmark::Counter(items, benchmark::Counter::kIsIterationInvariantRate |
                                       benchmark::Counter::kInvert);
}

void CommonCounters(benchmark::State& state, const Data& d) {
  state.counters["train_rows"] = static_cast<double>(d.train.X.rows());
  state.counters["heldout_rows"] = static_cast<double>(d.heldout.X.rows());
  state.counters["synthetic"] = d.synthetic ? 1.0 : 0.0;
  state.counters["epochs"] = kEpochs;
}

soty::nn::TrainOptions SotyOptions() {
  soty::nn::TrainOptions o;
  o.learning_rate = kLearningRate;
  o.momentum = kMomentum;
  o.epochs = kEpochs;
  o.batch_size = 1;
  o.loss = soty::nn::Loss::kMse;
  o.validation_fraction = 0.0;  // train on every row, as FANN does
  o.patience = 0;
  o.seed = 1;
  return o;
}

void BM_SotyTrain(benchmark::State& state) {
  const Data& d = GetData();
  double accuracy = 0.0;
  for (auto _ : state) {
    const soty::nn::TrainResult r = soty::nn::Train(d.train.X, d.train.T, d.train.y, SotyOptions());
    state.PauseTiming();
    accuracy = soty::nn::Evaluate(r.model, d.heldout.X, d.heldout.y).accuracy;
    state.ResumeTiming();
  }
  state.counters["per_sample_epoch"] = PerItem(static_cast<double>(d.train.X.rows()) * kEpochs);
  state.counters["heldout_accuracy"] = accuracy;
  CommonCounters(state, d);
}
BENCHMARK(BM_SotyTrain)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", Min);

struct FannDeleter {
  void operator()(fann* a) const { fann_destroy(a); }
  void operator()(fann_train_data* t) const { fann_destroy_train(t); }
};
using FannPtr = std::unique_ptr<fann, FannDeleter>;
using FannDataPtr = std::unique_ptr<fann_train_data, FannDeleter>;

FannPtr MakeFann() {
  FannPtr ann(fann_create_standard(4, 10, 12, 6, 2));
  fann_set_activation_function_hidden(ann.get(), FANN_SIGMOID);
  fann_set_activation_function_output(ann.get(), FANN_SIGMOID);
  fann_set_activation_steepness_hidden(ann.get(), 0.5);  // 1 / (1 + exp(-2 * 0.5 * v))
  fann_set_activation_steepness_output(ann.get(), 0.5);
  fann_set_training_algorithm(ann.get(), FANN_TRAIN_INCREMENTAL);
  fann_set_train_error_function(ann.get(), FANN_ERRORFUNC_LINEAR);
  fann_set_learning_rate(ann.get(), static_cast<float>(kLearningRate));
  fann_set_learning_momentum(ann.get(), static_cast<float>(kMomentum));
  std::srand(1);  // FANN draws its weights and shuffles with rand()
  fann_randomize_weights(ann.get(), -0.3, 0.3);  // about soty's 1 / sqrt(fan_in) on layer 1
  return ann;
}

FannDataPtr FannData(const RowMatrix& X, const RowMatrix& T) {
  FannDataPtr data(fann_create_train(static_cast<unsigned>(X.rows()), 10, 2));
  for (Eigen::Index r = 0; r < X.rows(); ++r) {
    for (int i = 0; i < 10; ++i) data->input[r][i] = X(r, i);
    for (int k = 0; k < 2; ++k) data->output[r][k] = T(r, k);
  }
  return data;
}

double FannAccuracy(fann* ann, const RowMatrix& X, const std::vector<int>& y) {
  long long correct = 0;
  std::vector<double> in(10);
  for (Eigen::Index r = 0; r < X.rows(); ++r) {
    for (int i = 0; i < 10; ++i) in[i] = X(r, i);
    const double* out = fann_run(ann, in.data());
    if (soty::nn::DecideClass(std::span<const double>(out, 2), 0.5) == y[r]) ++correct;
  }
  return static_cast<double>(correct) / static_cast<double>(X.rows());
}

void BM_FannTrain(benchmark::State& state) {
  const Data& d = GetData();
  double accuracy = 0.0;
  for (auto _ : state) {
    FannPtr ann = MakeFann();
    FannDataPtr data = FannData(d.train_norm, d.train.T);
    for (int e = 0; e < kEpochs; ++e) {
      fann_shuffle_train_data(data.get());
      fann_train_epoch(ann.get(), data.get());
    }
    state.PauseTiming();
    accuracy = FannAccuracy(ann.get(), d.heldout_norm, d.heldout.y);
    state.ResumeTiming();
  }
  state.counters["per_sample_epoch"] = PerItem(static_cast<double>(d.train.X.rows()) * kEpochs);
  state.counters["heldout_accuracy"] = accuracy;
  CommonCounters(state, d);
}
BENCHMARK(BM_FannTrain)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", Min);

// One forward pass on normalised inputs (the held-out rows in turn), trained nets.
void BM_SotyForward(benchmark::State& state) {
  const Data& d = GetData();
  soty::nn::TrainOptions o = SotyOptions();
  o.epochs = 3;
  const soty::nn::Mlp net = soty::nn::Train(d.train.X, d.train.T, d.train.y, o).model.net;
  double out[2];
  Eigen::Index r = 0;
  const Eigen::Index n = d.heldout_norm.rows();
  for (auto _ : state) {
    net.Forward(std::span<const double>(d.heldout_norm.row(r).data(), 10), out);
    benchmark::DoNotOptimize(out);
    if (++r == n) r = 0;
  }
  state.counters["per_forward"] = PerItem(1.0);
}
BENCHMARK(BM_SotyForward)->ComputeStatistics("min", Min);

void BM_FannForward(benchmark::State& state) {
  const Data& d = GetData();
  FannPtr ann = MakeFann();
  FannDataPtr data = FannData(d.train_norm, d.train.T);
  for (int e = 0; e < 3; ++e) fann_train_epoch(ann.get(), data.get());
  std::vector<double> in(d.heldout_norm.data(), d.heldout_norm.data() + d.heldout_norm.size());
  Eigen::Index r = 0;
  const Eigen::Index n = d.heldout_norm.rows();
  for (auto _ : state) {
    const double* out = fann_run(ann.get(), in.data() + r * 10);
    benchmark::DoNotOptimize(out[0]);
    if (++r == n) r = 0;
  }
  state.counters["per_forward"] = PerItem(1.0);
}
BENCHMARK(BM_FannForward)->ComputeStatistics("min", Min);

}  // namespace

BENCHMARK_MAIN();
