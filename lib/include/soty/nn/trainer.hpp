#pragma once
// Training the intervention MLP by error backpropagation (see docs/nn.md).
//
// Algorithm: the rows are split once, by a seeded shuffle, into a training and a validation
// part; the input Normalizer is fitted on the training part only. Each epoch visits the
// training rows in a fresh seeded order, in batches of batch_size rows (1 = online SGD), and
// after each batch applies classical momentum:
//   g = mean over the batch of dLoss/dw  (+ weight_decay * w for weights, not biases)
//   v = momentum * v - learning_rate * g;   w = w + v
// After each epoch the validation loss and accuracy are measured; with patience > 0 training
// stops after `patience` epochs without a lower validation loss, and the weights of the
// epoch with the lowest validation loss are restored. Everything is deterministic for a seed.
//
// Losses, per row, with y = the net's outputs and t = the targets (both in [0, 1]):
//   mse:           sum_k 0.5 * (y_k - t_k)^2
//   cross_entropy: sum_k -(t_k ln y_k + (1 - t_k) ln(1 - y_k))   (independent sigmoid outputs)
// A reported loss is the mean of that over rows.
//
// Class ids (used for accuracy): 0 none, k >= 1 for output k - 1 (see metrics.hpp).
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "soty/core/options.hpp"
#include "soty/nn/mlp.hpp"
#include "soty/nn/model.hpp"

namespace soty::nn {

enum class Loss { kMse, kCrossEntropy };
/// "mse" or "cross_entropy".
std::string_view LossName(Loss loss);
std::optional<Loss> LossFromName(std::string_view name);

struct TrainOptions {
  std::vector<int> layer_sizes = {10, 12, 6, 2};  ///< neurons per layer, input first
  double slope = 1.0;              ///< sigmoid slope a (dimensionless), > 0
  double learning_rate = 0.01;     ///< step size on the mean batch gradient, > 0
  double momentum = 0.9;           ///< classical momentum, in [0, 1)
  int epochs = 200;                ///< maximum number of passes over the training rows, >= 1
  int batch_size = 1;              ///< rows per update; 1 = online SGD
  Loss loss = Loss::kMse;
  double validation_fraction = 0.2;  ///< share of rows held out for validation, in [0, 1)
  int patience = 20;               ///< epochs without a lower val loss before stopping; 0 = off
  double weight_decay = 0.0;       ///< L2 coefficient on weights (not biases), >= 0
  std::uint64_t seed = 1;          ///< weight initialisation, split and shuffling
  double std_floor = 1e-3;         ///< least normaliser scale, raw input units (m, rad, m/s)
  double threshold = 0.5;          ///< decision threshold for accuracy and the model, in (0, 1)
  /// Names stored in the model. Empty: "x1".."xN" and, for 2 outputs, sweep_ball, block
  /// (else "y1".."yM"). Otherwise shape = [layer_sizes.front()] and [layer_sizes.back()].
  std::vector<std::string> feature_names;
  std::vector<std::string> output_names;
  std::string dataset_uuid;        ///< provenance, copied into the model

  /// False (with a reason in *why, if given) for any value outside its documented range.
  bool IsValid(std::string* why) const;
};

/// One epoch of the training curve.
struct EpochRecord {
  int epoch = 0;              ///< 1-based
  double train_loss = 0.0;    ///< mean loss over the training rows, measured during the epoch
  double val_loss = 0.0;      ///< mean loss over validation rows after the epoch; NaN if none
  double val_accuracy = 0.0;  ///< fraction in [0, 1] under the decision rule; NaN if none
};

struct TrainResult {
  Model model;                       ///< best weights, normaliser, names, threshold, info
  std::vector<EpochRecord> history;  ///< one entry per epoch run
  int best_epoch = 0;                ///< 1-based epoch whose weights the model holds
  bool stopped_early = false;        ///< true when patience ended the run
  long long num_train = 0;           ///< rows used for training
  long long num_val = 0;             ///< rows used for validation
};

/// Trains a fresh, seeded net. X: shape = [n, layer_sizes.front()], raw inputs.
/// T: shape = [n, layer_sizes.back()], targets in [0, 1]. classes: shape = [n] true class ids
/// (0 none, k for output k-1) for the accuracy, or empty to derive them from T with
/// ClassesFromTargets. Throws UsageError on invalid options, DataError("", "X"/"T"/"classes",
/// ...) on shapes that do not match, non-finite values or targets outside [0, 1];
/// ComputationError when training diverges: the loss is not finite, or the kept model gives
/// the same outputs for every training row although the targets differ.
/// Reports progress per epoch (task "train", detail "loss L val_acc A").
TrainResult Train(const RowMatrix& X, const RowMatrix& T, std::span<const int> classes,
                  const TrainOptions& options);

/// Mean and standard deviation per column of X (shape = [n, d], n >= 1); scale is the std
/// raised to at least std_floor (> 0).
Normalizer FitNormalizer(const RowMatrix& X, double std_floor);
/// (X - mean) / scale, row by row. X: shape = [n, norm.mean.size()].
RowMatrix Normalize(const Normalizer& norm, const RowMatrix& X);

/// True class ids from targets: 0 when every target is below threshold, else 1 + argmax.
/// T: shape = [n, m]; returns shape = [n].
std::vector<int> ClassesFromTargets(const RowMatrix& T, double threshold = 0.5);

/// Gradient of a loss with the layout of Mlp::GetWeights / GetBias.
struct Gradients {
  std::vector<Eigen::MatrixXd> weights;  ///< per weight-layer, shape = [out, in]
  std::vector<Eigen::VectorXd> biases;   ///< per weight-layer, shape = [out]
};
/// Mean loss of net over rows X (shape = [n, in], already normalised) against T
/// (shape = [n, out]); with grad != nullptr also its exact gradient, computed by the same
/// backpropagation kernel the trainer uses (weight decay not included).
double LossAndGradient(const Mlp& net, const RowMatrix& X, const RowMatrix& T, Loss loss,
                       Gradients* grad);

}  // namespace soty::nn

namespace soty {

/// The trainer's options (no hash: a model records its options itself). The upper bounds keep
/// a typing slip from training for hours or diverging: far beyond any setting that trains.
template <>
struct opt::Table<nn::TrainOptions> {
  using S = nn::TrainOptions;
  static constexpr std::array kEntries = {
      opt::Custom<S>("layer_sizes", "Neurons per layer, input first", nullptr,
                     [](const S& t, std::string* why) {
                       auto fail = [why](const std::string& m) {
                         if (why) *why = m;
                         return false;
                       };
                       if (t.layer_sizes.size() < 2)
                         return fail("`layer_sizes` needs at least an input and an output layer");
                       for (int s : t.layer_sizes)
                         if (s < 1 || s > 10000)
                           return fail("`layer_sizes`: every layer needs 1 to 10000 neurons, not " +
                                       std::to_string(s));
                       return true;
                     }),
      opt::Real(&S::slope, "slope", "", opt::OpenLo(0, 100), "Sigmoid slope a"),
      opt::Real(&S::learning_rate, "learning_rate", "", opt::OpenLo(0, 1e6), "Learning rate"),
      opt::Real(&S::momentum, "momentum", "", opt::OpenHi(0, 1), "Momentum"),
      opt::Int(&S::epochs, "epochs", "", opt::Closed(1, 1000000), "Maximum epochs"),
      opt::Int(&S::batch_size, "batch_size", "", opt::Closed(1, 100000000),
               "Rows per update (1 = online SGD)"),
      opt::Custom<S>("loss", "mse or cross_entropy", nullptr,
                     [](const S& t, std::string* why) {
                       if (t.loss == nn::Loss::kMse || t.loss == nn::Loss::kCrossEntropy)
                         return true;
                       if (why) *why = "`loss` must be mse or cross_entropy";
                       return false;
                     }),
      opt::Real(&S::validation_fraction, "validation_fraction", "", opt::OpenHi(0, 1),
                "Share of rows held out"),
      opt::Int(&S::patience, "patience", "", opt::Closed(0, 1000000),
               "Epochs without a better val loss (0 = no early stop)"),
      opt::Real(&S::weight_decay, "weight_decay", "", opt::Closed(0, 1),
                "L2 coefficient on weights"),
      opt::Seed(&S::seed, "seed", "Seed of initialisation, split and shuffling"),
      opt::Real(&S::std_floor, "std_floor", "", opt::OpenLo(0, 1000),
                "Least normaliser scale, raw input units"),
      opt::Real(&S::threshold, "threshold", "", opt::Open(0, 1),
                "Intervention threshold stored in the model"),
      opt::Custom<S>("feature_names", "Input names (filled in by soty::train::Fit)", nullptr),
      opt::Custom<S>("output_names", "Output names (filled in by soty::train::Fit)", nullptr),
      opt::Text(&S::dataset_uuid, "dataset_uuid", "Provenance, copied into the model").NoHash(),
  };
};
static_assert(opt::Covers<nn::TrainOptions>());

}  // namespace soty
