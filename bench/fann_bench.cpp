// soty's MLP against FANN 2.2 (double precision, libdoublefann) on the same data, net and
// schedule, measured in one run: training time per sample per epoch, time per forward pass,
// and held-out accuracy of both (counters heldout_accuracy*), under the same decision rule.
//
// Data: datasets/train.h5 and datasets/heldout.h5 under SOTY_SOURCE_DIR when both exist,
// else a synthetic 10-variable problem (counter synthetic = 1). Both nets: 10-12-6-2,
// sigmoid slope 1 on every layer (FANN_SIGMOID with steepness 0.5), online backpropagation
// (FANN_TRAIN_INCREMENTAL: the same update w += -lr * grad + momentum * previous step) with
// the same learning rate and momentum, linear error function (plain MSE), the same 30 epochs
// over every training row (no validation split), rows shuffled every epoch, inputs normalised
// by the normaliser fitted on the training rows, and the same initial weights: FANN's are
// copied from soty's seeded initialisation. Each iteration trains one net per seed 1..kSeeds
// with each library and reports the mean (and lowest, highest) held-out accuracy.
// BM_SotyTrain/batch:1 is that comparison; BM_SotyTrain/batch:32 is soty's mini-batch
// schedule (learning rate 0.3, otherwise the same), which FANN does not have (its batch
// training is one step per epoch), reported beside it with its own accuracy.
// What still differs, by design of the two libraries: the visiting order (soty's seeded
// shuffle, FANN's rand()), and FANN's "flat-spot" floor on the sigmoid derivative (FANN 2.2
// fann_activation_derived clips y to [0.01, 0.99] before y (1 - y); soty uses the exact
// gradient, checked by finite differences).
// Counters ending in _per_* are seconds with an SI prefix (n = nanoseconds).
#include <benchmark/benchmark.h>
#include <doublefann.h>

#include <algorithm>
#include <cmath>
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
// Each benchmark iteration trains one net per seed (1..kSeeds) and reports the mean, lowest
// and highest held-out accuracy: one seed's accuracy differs from another's by more than the
// two libraries differ, so a single run cannot tell whether they are equally accurate.
constexpr int kSeeds = 5;
constexpr double kLearningRate = 0.01;
constexpr double kMomentum = 0.9;
constexpr double kMiniBatchLearningRate = 0.3;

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

// batch 1: online, the schedule FANN runs. batch > 1 (not FANN's schedule, reported beside
// it): mini-batches with learning rate 0.3, nn_bench's setting, the other settings the same.
soty::nn::TrainOptions SotyOptions(std::uint64_t seed, int batch = 1) {
  soty::nn::TrainOptions o;
  o.learning_rate = kLearningRate;
  o.momentum = kMomentum;
  o.epochs = kEpochs;
  o.batch_size = batch;
  if (batch > 1) o.learning_rate = kMiniBatchLearningRate;
  o.loss = soty::nn::Loss::kMse;
  o.validation_fraction = 0.0;  // train on every row, as FANN does
  o.patience = 0;
  o.seed = seed;
  return o;
}

struct Accuracies {
  double sum = 0.0;
  double lo = 1.0;
  double hi = 0.0;
  void Add(double a) {
    sum += a;
    lo = std::min(lo, a);
    hi = std::max(hi, a);
  }
};

void AccuracyCounters(benchmark::State& state, const Accuracies& acc) {
  state.counters["heldout_accuracy"] = acc.sum / kSeeds;
  state.counters["heldout_accuracy_lo"] = acc.lo;
  state.counters["heldout_accuracy_hi"] = acc.hi;
  state.counters["seeds"] = kSeeds;
}

void BM_SotyTrain(benchmark::State& state) {
  const Data& d = GetData();
  Accuracies acc;
  for (auto _ : state) {
    acc = {};
    for (int seed = 1; seed <= kSeeds; ++seed) {
      const soty::nn::TrainResult r =
          soty::nn::Train(d.train.X, d.train.T, d.train.y,
                          SotyOptions(seed, static_cast<int>(state.range(0))));
      state.PauseTiming();
      acc.Add(soty::nn::Evaluate(r.model, d.heldout.X, d.heldout.y).accuracy);
      state.ResumeTiming();
    }
  }
  state.counters["per_sample_epoch"] =
      PerItem(static_cast<double>(d.train.X.rows()) * kEpochs * kSeeds);
  AccuracyCounters(state, acc);
  CommonCounters(state, d);
}
BENCHMARK(BM_SotyTrain)
    ->ArgName("batch")
    ->Arg(1)
    ->Arg(32)
    ->Unit(benchmark::kMillisecond)
    ->ComputeStatistics("min", Min);

struct FannDeleter {
  void operator()(fann* a) const { fann_destroy(a); }
  void operator()(fann_train_data* t) const { fann_destroy_train(t); }
};
using FannPtr = std::unique_ptr<fann, FannDeleter>;
using FannDataPtr = std::unique_ptr<fann_train_data, FannDeleter>;

// A FANN net with exactly the weights and biases of `init` (for training: soty's seeded
// initialisation, Mlp::Random, which Train() starts from), so the two differ only in the
// training code, the visiting order and FANN's derivative floor (see the file comment).
FannPtr MakeFann(const soty::nn::Mlp& init, std::uint64_t seed) {
  FannPtr ann(fann_create_standard(4, 10, 12, 6, 2));
  fann_set_activation_function_hidden(ann.get(), FANN_SIGMOID);
  fann_set_activation_function_output(ann.get(), FANN_SIGMOID);
  fann_set_activation_steepness_hidden(ann.get(), 0.5);  // 1 / (1 + exp(-2 * 0.5 * v))
  fann_set_activation_steepness_output(ann.get(), 0.5);
  fann_set_training_algorithm(ann.get(), FANN_TRAIN_INCREMENTAL);
  fann_set_train_error_function(ann.get(), FANN_ERRORFUNC_LINEAR);
  fann_set_learning_rate(ann.get(), static_cast<float>(kLearningRate));
  fann_set_learning_momentum(ann.get(), static_cast<float>(kMomentum));
  std::srand(static_cast<unsigned>(seed));  // fann_shuffle_train_data draws with rand()
  // In a standard FANN net every layer ends with a bias neuron (no inputs), and each other
  // neuron's connections run over the previous layer's neurons in order, its bias last.
  fann_layer* layer = ann->first_layer + 1;
  for (int l = 0; l < init.num_weight_layers(); ++l, ++layer) {
    const Eigen::MatrixXd w = init.GetWeights(l);
    const Eigen::VectorXd b = init.GetBias(l);
    int o = 0;
    for (fann_neuron* neuron = layer->first_neuron; neuron != layer->last_neuron; ++neuron) {
      if (neuron->first_con == neuron->last_con) continue;  // the bias neuron
      if (o >= w.rows() || neuron->last_con - neuron->first_con != w.cols() + 1) std::abort();
      for (Eigen::Index i = 0; i < w.cols(); ++i) ann->weights[neuron->first_con + i] = w(o, i);
      ann->weights[neuron->first_con + w.cols()] = b(o);
      ++o;
    }
    if (o != w.rows()) std::abort();
  }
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
  Accuracies acc;
  for (auto _ : state) {
    acc = {};
    for (int seed = 1; seed <= kSeeds; ++seed) {
      const auto s = static_cast<std::uint64_t>(seed);
      FannPtr ann = MakeFann(soty::nn::Mlp::Random({10, 12, 6, 2}, 1.0, s), s);
      FannDataPtr data = FannData(d.train_norm, d.train.T);
      for (int e = 0; e < kEpochs; ++e) {
        fann_shuffle_train_data(data.get());
        fann_train_epoch(ann.get(), data.get());
      }
      state.PauseTiming();
      acc.Add(FannAccuracy(ann.get(), d.heldout_norm, d.heldout.y));
      state.ResumeTiming();
    }
  }
  state.counters["per_sample_epoch"] =
      PerItem(static_cast<double>(d.train.X.rows()) * kEpochs * kSeeds);
  AccuracyCounters(state, acc);
  CommonCounters(state, d);
}
BENCHMARK(BM_FannTrain)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", Min);

// One forward pass on normalised inputs (the held-out rows in turn), both libraries running
// the same net: soty's after 3 epochs, its weights copied into FANN. Counter
// max_output_difference: the largest difference between the two libraries' outputs over the
// held-out rows (they compute the same function; exp implementations differ in the last bits).
const soty::nn::Mlp& ForwardNet() {
  static const soty::nn::Mlp net = [] {
    const Data& d = GetData();
    soty::nn::TrainOptions o = SotyOptions(1);
    o.epochs = 3;
    return soty::nn::Train(d.train.X, d.train.T, d.train.y, o).model.net;
  }();
  return net;
}

void BM_SotyForward(benchmark::State& state) {
  const Data& d = GetData();
  const soty::nn::Mlp& net = ForwardNet();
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
  const soty::nn::Mlp& net = ForwardNet();
  FannPtr ann = MakeFann(net, 1);
  std::vector<double> in(d.heldout_norm.data(), d.heldout_norm.data() + d.heldout_norm.size());
  const Eigen::Index n = d.heldout_norm.rows();
  double diff = 0.0;
  for (Eigen::Index r = 0; r < n; ++r) {
    double want[2];
    net.Forward(std::span<const double>(in.data() + r * 10, 10), want);
    const double* got = fann_run(ann.get(), in.data() + r * 10);
    for (int k = 0; k < 2; ++k) diff = std::max(diff, std::fabs(got[k] - want[k]));
  }
  Eigen::Index r = 0;
  for (auto _ : state) {
    const double* out = fann_run(ann.get(), in.data() + r * 10);
    benchmark::DoNotOptimize(out[0]);
    if (++r == n) r = 0;
  }
  state.counters["per_forward"] = PerItem(1.0);
  state.counters["max_output_difference"] = diff;
}
BENCHMARK(BM_FannForward)->ComputeStatistics("min", Min);

}  // namespace

BENCHMARK_MAIN();
