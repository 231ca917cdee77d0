#include "soty/train/fit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "soty/core/error.hpp"
#include "soty/core/hash.hpp"
#include "soty/core/version.hpp"
#include "soty/io/files.hpp"
#include "soty/train/dataset.hpp"
#include "soty/view/chart.hpp"

namespace soty::train {

bool FitOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!train.IsValid(why)) return false;
  const auto& l = train.layer_sizes;
  if (l.front() != kNumSituationVariables)
    return fail("`layer_sizes` must start with " + std::to_string(kNumSituationVariables) +
                " (the situation variables), not " + std::to_string(l.front()));
  if (l.back() < 1 || l.back() > kMaxClasses)
    return fail("`layer_sizes` must end with the number of classes (1 to " +
                std::to_string(kMaxClasses) + "), not " + std::to_string(l.back()));
  return true;
}

nn::TrainResult Fit(const io::Dataset& dataset, const FitOptions& options,
                    const std::string& dataset_path) {
  std::string why;
  if (!options.IsValid(&why)) throw UsageError(why);
  const int k = dataset.classes.size();
  if (options.train.layer_sizes.back() != k)
    throw UsageError("`layer_sizes` must end with " + std::to_string(k) +
                     ", one output per class of " + dataset_path + " (" + dataset.classes.Joined() +
                     "), not " + std::to_string(options.train.layer_sizes.back()));
  io::RequireRows(dataset, dataset_path, 2);
  nn::TrainOptions t = options.train;
  t.feature_names = dataset.feature_names;
  t.output_names = dataset.classes.names();
  t.dataset_uuid = dataset.uuid;
  std::vector<int> classes(dataset.size());
  for (std::size_t i = 0; i < dataset.size(); ++i) classes[i] = static_cast<int>(dataset.y[i]);
  nn::TrainResult r = nn::Train(FeatureMatrix(dataset.X), EncodeTargets(dataset.y, k), classes, t);
  r.model.training.soty_version = kVersion;
  if (r.model.uuid.empty()) {
    // Same dataset and options give the same model, so the same UUID.
    std::ostringstream id;
    id << "soty.model/" << dataset.uuid << "/layers=";
    for (int s : t.layer_sizes) id << s << ",";
    char buf[256];
    std::snprintf(buf, sizeof buf, "/a=%.17g/lr=%.17g/m=%.17g/e=%d/b=%d/val=%.17g/p=%d/thr=%.17g",
                  t.slope, t.learning_rate, t.momentum, t.epochs, t.batch_size,
                  t.validation_fraction, t.patience, t.threshold);
    id << buf << "/loss=" << nn::LossName(t.loss) << "/seed=" << t.seed << "/wd=" << t.weight_decay;
    r.model.uuid = NameUuid(id.str());
  }
  return r;
}

std::string CurvePathFor(const std::string& model_path, const std::string& extension) {
  std::filesystem::path base(model_path);
  base.replace_extension();
  return base.string() + ".curve" + extension;
}

namespace {

std::string Csv(double v) {
  if (std::isnan(v)) return "nan";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

}  // namespace

void WriteCurveCsv(const std::string& path, std::span<const nn::EpochRecord> history) {
  std::string f = "epoch,train_loss,val_loss,val_accuracy\n";
  for (const auto& e : history) {
    f += std::to_string(e.epoch) + "," + Csv(e.train_loss) + "," + Csv(e.val_loss) + "," +
         Csv(e.val_accuracy) + "\n";
  }
  io::WriteTextFileAtomically(path, f);
}

void WriteCurvePng(const std::string& path, std::span<const nn::EpochRecord> history,
                   int best_epoch, const std::string& title) {
  const std::size_t n = history.size();
  std::vector<double> ep(n), train_loss(n), val_loss(n), val_acc(n);
  double hi = 0.0;
  bool has_val = false;
  for (std::size_t i = 0; i < n; ++i) {
    ep[i] = history[i].epoch;
    train_loss[i] = history[i].train_loss;
    val_loss[i] = history[i].val_loss;
    val_acc[i] = history[i].val_accuracy;
    if (std::isfinite(train_loss[i])) hi = std::max(hi, train_loss[i]);
    if (std::isfinite(val_loss[i])) {
      hi = std::max(hi, val_loss[i]);
      has_val = true;
    }
  }
  if (!(hi > 0.0)) hi = 1.0;
  view::Chart chart(900, 500, title);
  const double last = n ? ep.back() : 1.0;
  chart.SetX({n ? std::min(1.0, ep.front()) : 0.0, std::max(last, 2.0)}, "epoch");
  const cv::Scalar kTrain(200, 90, 30), kVal(40, 140, 255), kAcc(60, 160, 60), kBest(120, 120, 120);
  chart.SetY({0.0, hi * 1.05}, "loss (mean per row)");
  chart.SetY2({0.0, 1.0}, "validation accuracy", kAcc);
  if (best_epoch >= 1) {
    const double b = best_epoch;
    chart.Band(b - 0.02 * std::max(1.0, last) / 10, b + 0.02 * std::max(1.0, last) / 10, kBest,
               0.6);
  }
  chart.Line(ep, train_loss, kTrain, 2);
  if (has_val) {
    chart.Line(ep, val_loss, kVal, 2);
    chart.Line(ep, val_acc, kAcc, 2, true);
  }
  if (n == 1) {
    chart.Markers(ep, train_loss, kTrain);
    if (has_val) chart.Markers(ep, val_acc, kAcc, true);
  }
  chart.AddLegend("train loss", kTrain);
  if (has_val) {
    chart.AddLegend("validation loss", kVal);
    chart.AddLegend("validation accuracy", kAcc);
  }
  if (best_epoch >= 1) chart.AddLegend("kept epoch " + std::to_string(best_epoch), kBest, true);
  view::WritePng(path, chart.Finish());
}

}  // namespace soty::train
