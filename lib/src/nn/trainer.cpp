// Training by error backpropagation: split, normalise, seeded SGD with momentum, validation,
// early stopping with restore of the best weights. See trainer.hpp and docs/nn.md.
#include "soty/nn/trainer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <string>
#include <utility>

#include "nn/mlp_impl.hpp"
#include "soty/core/check.hpp"
#include "soty/core/error.hpp"
#include "soty/core/hash.hpp"
#include "soty/core/log.hpp"
#include "soty/core/random.hpp"
#include "soty/core/version.hpp"
#include "soty/nn/metrics.hpp"

namespace soty::nn {
namespace {

detail::LossKind Kind(Loss loss) {
  return loss == Loss::kMse ? detail::LossKind::kMse : detail::LossKind::kCrossEntropy;
}

// prefix + number (built by appending: g++ 12 -O3 warns falsely on "literal" + std::string).
std::string Numbered(const char* prefix, int k) {
  std::string s(prefix);
  s += std::to_string(k);
  return s;
}

bool Fail(std::string* why, std::string message) {
  if (why != nullptr) *why = std::move(message);
  return false;
}

void Shuffle(std::vector<std::int64_t>& v, Rng& rng) {
  for (std::size_t i = v.size(); i > 1; --i) {
    const std::size_t j = static_cast<std::size_t>(UniformIndex(rng, i));
    std::swap(v[i - 1], v[j]);
  }
}

// Rows `rows` of M, in that order.
RowMatrix Gather(const RowMatrix& M, const std::vector<std::int64_t>& rows) {
  RowMatrix out(static_cast<Eigen::Index>(rows.size()), M.cols());
  for (std::size_t k = 0; k < rows.size(); ++k) out.row(static_cast<Eigen::Index>(k)) = M.row(rows[k]);
  return out;
}

std::string Format(const char* fmt, double a, double b) {
  char buf[96];
  std::snprintf(buf, sizeof buf, fmt, a, b);
  return buf;
}

void CheckData(const RowMatrix& X, const RowMatrix& T, std::span<const int> classes,
               const TrainOptions& o) {
  const Eigen::Index in = o.layer_sizes.front();
  const Eigen::Index out = o.layer_sizes.back();
  if (X.rows() < 1) throw DataError("", "X", "no rows to train on");
  if (X.cols() != in)
    throw DataError("", "X", "has " + std::to_string(X.cols()) + " columns, the net takes " +
                                 std::to_string(in) + " inputs");
  if (T.cols() != out)
    throw DataError("", "T", "has " + std::to_string(T.cols()) + " columns, the net has " +
                                 std::to_string(out) + " outputs");
  if (T.rows() != X.rows())
    throw DataError("", "T", "has " + std::to_string(T.rows()) + " rows, X has " +
                                 std::to_string(X.rows()));
  if (!X.allFinite()) throw DataError("", "X", "holds NaN or infinite values");
  if (!T.allFinite() || (T.array() < 0.0).any() || (T.array() > 1.0).any())
    throw DataError("", "T", "targets must be finite and in [0, 1]");
  if (!classes.empty()) {
    if (static_cast<Eigen::Index>(classes.size()) != X.rows())
      throw DataError("", "classes", "has " + std::to_string(classes.size()) +
                                         " entries, X has " + std::to_string(X.rows()) + " rows");
    for (int c : classes)
      if (c < 0 || c > out)
        throw DataError("", "classes", "class id " + std::to_string(c) + " outside [0, " +
                                           std::to_string(out) + "]");
  }
}

double Accuracy(const RowMatrix& Y, const std::vector<int>& truth, double threshold) {
  long long correct = 0;
  for (Eigen::Index r = 0; r < Y.rows(); ++r)
    if (DecideClass(std::span<const double>(Y.row(r).data(), Y.cols()), threshold) == truth[r])
      ++correct;
  return static_cast<double>(correct) / static_cast<double>(Y.rows());
}

}  // namespace

std::string_view LossName(Loss loss) { return loss == Loss::kMse ? "mse" : "cross_entropy"; }

std::optional<Loss> LossFromName(std::string_view name) {
  if (name == "mse") return Loss::kMse;
  if (name == "cross_entropy") return Loss::kCrossEntropy;
  return std::nullopt;
}

bool TrainOptions::IsValid(std::string* why) const {
  if (!opt::CheckAll(*this, why)) return false;
  if (!feature_names.empty() &&
      feature_names.size() != static_cast<std::size_t>(layer_sizes.front()))
    return Fail(why, "feature_names: " + std::to_string(feature_names.size()) +
                         " names for " + std::to_string(layer_sizes.front()) + " inputs");
  if (!output_names.empty() && output_names.size() != static_cast<std::size_t>(layer_sizes.back()))
    return Fail(why, "output_names: " + std::to_string(output_names.size()) + " names for " +
                         std::to_string(layer_sizes.back()) + " outputs");
  return true;
}

Normalizer FitNormalizer(const RowMatrix& X, double std_floor) {
  SOTY_CHECK(X.rows() >= 1 && std_floor > 0.0, "FitNormalizer needs rows and a positive std_floor");
  Normalizer norm;
  const double n = static_cast<double>(X.rows());
  for (Eigen::Index i = 0; i < X.cols(); ++i) {
    double mean = 0.0;
    for (Eigen::Index r = 0; r < X.rows(); ++r) mean += X(r, i);
    mean /= n;
    double var = 0.0;
    for (Eigen::Index r = 0; r < X.rows(); ++r) var += (X(r, i) - mean) * (X(r, i) - mean);
    var /= n;
    norm.mean.push_back(mean);
    norm.scale.push_back(std::max(std::sqrt(var), std_floor));
  }
  return norm;
}

RowMatrix Normalize(const Normalizer& norm, const RowMatrix& X) {
  SOTY_CHECK(static_cast<Eigen::Index>(norm.mean.size()) == X.cols() &&
                 norm.scale.size() == norm.mean.size(),
             "the normalizer has " + std::to_string(norm.mean.size()) + " columns, X " +
                 std::to_string(X.cols()));
  RowMatrix out(X.rows(), X.cols());
  for (Eigen::Index r = 0; r < X.rows(); ++r)
    for (Eigen::Index i = 0; i < X.cols(); ++i)
      out(r, i) = (X(r, i) - norm.mean[i]) / norm.scale[i];
  return out;
}

std::vector<int> ClassesFromTargets(const RowMatrix& T, double threshold) {
  std::vector<int> classes(static_cast<std::size_t>(T.rows()));
  for (Eigen::Index r = 0; r < T.rows(); ++r)
    classes[r] = DecideClass(std::span<const double>(T.row(r).data(), T.cols()), threshold);
  return classes;
}

double LossAndGradient(const Mlp& net, const RowMatrix& X, const RowMatrix& T, Loss loss,
                       Gradients* grad) {
  SOTY_CHECK(X.cols() == net.num_inputs() && T.cols() == net.num_outputs(),
             "X or T does not match the net's inputs or outputs");
  SOTY_CHECK(X.rows() == T.rows() && X.rows() >= 1, "X and T need the same rows, at least one");
  const detail::MlpAccess::Impl& m = detail::MlpAccess::Of(net);
  const detail::NetView view = m.View();
  const double n = static_cast<double>(X.rows());
  if (grad == nullptr) return detail::SumLoss(view, X.data(), T.data(), X.rows(), Kind(loss)) / n;
  std::vector<double> g(m.params.size(), 0.0);
  const double total =
      detail::AccumulateGradient(view, X.data(), T.data(), X.rows(), Kind(loss), g.data());
  grad->weights.clear();
  grad->biases.clear();
  for (int l = 0; l < net.num_weight_layers(); ++l) {
    const int in = m.sizes[l];
    const int out = m.sizes[l + 1];
    Eigen::MatrixXd w(out, in);
    for (int o = 0; o < out; ++o)
      for (int i = 0; i < in; ++i) w(o, i) = g[m.w_off[l] + i * m.stride[l] + o] / n;
    Eigen::VectorXd b(out);
    for (int o = 0; o < out; ++o) b(o) = g[m.b_off[l] + o] / n;
    grad->weights.push_back(std::move(w));
    grad->biases.push_back(std::move(b));
  }
  return total / n;
}

namespace {

// Training that ends with the same outputs for every row (saturated sigmoids after too large a
// step) has learnt nothing, though its loss is finite: stop with a message, not a model.
void RequireNotCollapsed(const Mlp& net, const RowMatrix& X, const RowMatrix& T, int epoch) {
  constexpr double kSpread = 1e-6;  // output range below which a model counts as constant
  const auto spread = [](const RowMatrix& M) {
    double s = 0.0;
    for (Eigen::Index c = 0; c < M.cols(); ++c)
      s = std::max(s, M.col(c).maxCoeff() - M.col(c).minCoeff());
    return s;
  };
  if (X.rows() < 2 || !(spread(T) > 0.0)) return;
  const RowMatrix Y = net.ForwardBatch(X);
  if (spread(Y) < kSpread) {
    throw ComputationError(
        "training collapsed to a constant model (every row gives the same outputs; kept epoch " +
        std::to_string(epoch) + "): the steps were too large; lower the learning rate (`learning_rate`) or "
        "the momentum (`momentum`)");
  }
}

}  // namespace

TrainResult Train(const RowMatrix& X, const RowMatrix& T, std::span<const int> classes,
                  const TrainOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw UsageError(why);
  CheckData(X, T, classes, options);
  const std::vector<int> truth = classes.empty()
                                     ? ClassesFromTargets(T, options.threshold)
                                     : std::vector<int>(classes.begin(), classes.end());

  // Split once, seeded; both parts keep the original row order.
  Rng rng(Mix64(options.seed ^ 0x7472616e2d73706cULL));
  const std::int64_t n = X.rows();
  std::vector<std::int64_t> perm(static_cast<std::size_t>(n));
  std::iota(perm.begin(), perm.end(), 0);
  Shuffle(perm, rng);
  std::int64_t n_val = static_cast<std::int64_t>(std::floor(options.validation_fraction *
                                                            static_cast<double>(n)));
  n_val = std::min(n_val, n - 1);
  std::vector<std::int64_t> val_rows(perm.begin(), perm.begin() + n_val);
  std::vector<std::int64_t> train_rows(perm.begin() + n_val, perm.end());
  std::sort(val_rows.begin(), val_rows.end());
  std::sort(train_rows.begin(), train_rows.end());

  const RowMatrix X_train_raw = Gather(X, train_rows);
  const Normalizer norm = FitNormalizer(X_train_raw, options.std_floor);
  const RowMatrix X_train = Normalize(norm, X_train_raw);
  const RowMatrix T_train = Gather(T, train_rows);
  const RowMatrix X_val = Normalize(norm, Gather(X, val_rows));
  const RowMatrix T_val = Gather(T, val_rows);
  std::vector<int> truth_val, truth_train;
  for (std::int64_t r : val_rows) truth_val.push_back(truth[r]);
  for (std::int64_t r : train_rows) truth_train.push_back(truth[r]);

  Mlp net = Mlp::Random(options.layer_sizes, options.slope, options.seed);
  detail::MlpAccess::Impl& m = detail::MlpAccess::Of(net);
  std::vector<double> velocity(m.params.size(), 0.0);
  std::vector<double> grad(m.params.size(), 0.0);
  std::vector<double> best_params = m.params;

  const std::int64_t n_train = static_cast<std::int64_t>(train_rows.size());
  std::vector<std::int64_t> order(static_cast<std::size_t>(n_train));
  std::iota(order.begin(), order.end(), 0);
  // Each epoch copies the rows into its visiting order, so the kernel reads them
  // sequentially (a shuffled walk over a table bigger than L2 costs more than the copy).
  const std::vector<std::int64_t> sequential = order;
  RowMatrix X_epoch(X_train.rows(), X_train.cols());
  RowMatrix T_epoch(T_train.rows(), T_train.cols());

  detail::EpochArgs args;
  args.X = X_epoch.data();
  args.T = T_epoch.data();
  args.order = sequential.data();
  args.n = n_train;
  args.batch_size = options.batch_size;
  args.learning_rate = options.learning_rate;
  args.momentum = options.momentum;
  args.weight_decay = options.weight_decay;
  args.loss = Kind(options.loss);

  TrainResult result;
  result.num_train = n_train;
  result.num_val = n_val;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  double best_loss = std::numeric_limits<double>::infinity();
  int since_best = 0;
  for (int epoch = 1; epoch <= options.epochs; ++epoch) {
    Shuffle(order, rng);
    for (std::int64_t k = 0; k < n_train; ++k) {
      X_epoch.row(k) = X_train.row(order[k]);
      T_epoch.row(k) = T_train.row(order[k]);
    }
    const detail::NetView view = m.View();
    EpochRecord rec;
    rec.epoch = epoch;
    rec.train_loss = detail::TrainEpoch(view, velocity.data(), grad.data(), args) /
                     static_cast<double>(n_train);
    if (!std::isfinite(rec.train_loss) || !std::isfinite(m.params[0]))
      throw ComputationError("training diverged at epoch " + std::to_string(epoch) +
                             " (the loss is not finite); lower the learning rate (`learning_rate`) or the "
                             "momentum (`momentum`)");
    rec.val_loss = nan;
    rec.val_accuracy = nan;
    if (n_val > 0) {
      rec.val_loss =
          detail::SumLoss(view, X_val.data(), T_val.data(), n_val, Kind(options.loss)) /
          static_cast<double>(n_val);
      rec.val_accuracy = Accuracy(net.ForwardBatch(X_val), truth_val, options.threshold);
    }
    result.history.push_back(rec);
    const bool improved = n_val == 0 || rec.val_loss < best_loss;
    if (improved) {
      best_loss = n_val == 0 ? rec.train_loss : rec.val_loss;
      best_params = m.params;
      result.best_epoch = epoch;
      since_best = 0;
    } else {
      ++since_best;
    }
    const std::string detail =
        Format(n_val > 0 ? "loss %.5g val_acc %.4f" : "loss %.5g", rec.train_loss,
               rec.val_accuracy);
    const bool stop = options.patience > 0 && n_val > 0 && since_best >= options.patience;
    ReportProgress({"train", epoch, stop ? epoch : options.epochs, detail});
    if (stop) {
      result.stopped_early = true;
      break;
    }
  }
  m.params = best_params;
  RequireNotCollapsed(net, X_train, T_train, result.best_epoch);

  Model& model = result.model;
  const EpochRecord& best = result.history[static_cast<std::size_t>(result.best_epoch - 1)];
  model.net = std::move(net);
  model.norm = norm;
  model.threshold = options.threshold;
  model.feature_names = options.feature_names;
  if (model.feature_names.empty())
    for (int i = 0; i < options.layer_sizes.front(); ++i)
      model.feature_names.push_back(Numbered("x", i + 1));
  model.output_names = options.output_names;
  if (model.output_names.empty()) {
    if (options.layer_sizes.back() == 2)
      model.output_names = {"sweep_ball", "block"};
    else
      for (int k = 0; k < options.layer_sizes.back(); ++k)
        model.output_names.push_back(Numbered("y", k + 1));
  }
  TrainingInfo& info = model.training;
  info.dataset_uuid = options.dataset_uuid;
  info.epochs = static_cast<int>(result.history.size());
  info.final_loss = best.train_loss;
  info.val_accuracy =
      n_val > 0 ? best.val_accuracy
                : Accuracy(model.net.ForwardBatch(X_train), truth_train, options.threshold);
  info.seed = options.seed;
  info.loss = std::string(LossName(options.loss));
  info.learning_rate = options.learning_rate;
  info.momentum = options.momentum;
  info.batch_size = options.batch_size;
  info.soty_version = kVersion;
  const auto& p = detail::MlpAccess::Of(model.net).params;
  const std::uint64_t h = Hasher().Values<double>(p).value();
  model.uuid = NameUuid("soty.model/dataset=" + options.dataset_uuid +
                        "/seed=" + std::to_string(options.seed) + "/params=" + std::to_string(h));
  return result;
}

}  // namespace soty::nn
