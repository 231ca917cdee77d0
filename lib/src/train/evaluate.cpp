#include "soty/train/evaluate.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "soty/core/check.hpp"
#include "soty/core/error.hpp"
#include "soty/nn/metrics.hpp"
#include "soty/stats/json.hpp"
#include "soty/train/dataset.hpp"
#include "soty/view/chart.hpp"

namespace soty::train {
namespace {

std::size_t Idx(LabelClass c) {
  return static_cast<std::size_t>(static_cast<int>(c));
}

constexpr std::array<LabelClass, 3> kClasses = {LabelClass::kNone, LabelClass::kSweepBall,
                                                          LabelClass::kBlock};

}  // namespace

nn::Metrics ScoreDecisions(std::span<const LabelClass> truth,
                           std::span<const LabelClass> decided, double threshold) {
  SOTY_CHECK(truth.size() == decided.size(), "truth and decided differ in length");
  // One definition of the metrics for the whole project: nn::ComputeMetrics, whose class ids
  // are LabelClass values (0 none, 1 sweep_ball, 2 block).
  std::vector<int> t(truth.size()), d(decided.size());
  for (std::size_t i = 0; i < truth.size(); ++i) {
    t[i] = static_cast<int>(truth[i]);
    d[i] = static_cast<int>(decided[i]);
  }
  std::vector<std::string> names;
  for (LabelClass c : kClasses) names.emplace_back(LabelClassName(c));
  nn::Metrics m = nn::ComputeMetrics(t, d, names);
  m.threshold = threshold;
  return m;
}

LabelClass Classify(const nn::Model& model, const rules::OutputMap& outputs,
                    const SituationVector& x) {
  return outputs.ClassOfDecision(model.Decide(x));
}

nn::Metrics Evaluate(const nn::Model& model, const io::Dataset& dataset,
                    const std::string& model_path) {
  const rules::OutputMap classes = rules::CheckInterventionModel(model, model_path);
  if (model.feature_names != dataset.feature_names)
    throw DataError(model_path, "feature_names",
                    "the model's features differ from the dataset's (another feature set?)");
  std::vector<LabelClass> decided(dataset.size());
  for (std::size_t i = 0; i < dataset.size(); ++i)
    decided[i] = Classify(model, classes, dataset.X[i]);
  return ScoreDecisions(dataset.y, decided, model.threshold);
}

std::string FormatEvaluation(const nn::Metrics& e) {
  std::ostringstream s;
  char buf[160];
  std::snprintf(buf, sizeof buf, "rows %lld, threshold %.3g\naccuracy %.4f, macro F1 %.4f\n\n",
                e.total, e.threshold, e.accuracy, e.macro_f1);
  s << buf;
  std::snprintf(buf, sizeof buf, "%-12s %9s %9s %9s %9s\n", "class", "precision", "recall", "F1",
                "support");
  s << buf;
  for (const nn::ClassMetrics& m : e.classes) {
    std::snprintf(buf, sizeof buf, "%-12s %9.4f %9.4f %9.4f %9lld\n", m.name.c_str(), m.precision,
                  m.recall, m.f1, m.support);
    s << buf;
  }
  s << "\nconfusion (rows: true class, columns: decided class)\n";
  std::snprintf(buf, sizeof buf, "%-12s", "");
  s << buf;
  for (const std::string& name : e.class_names) {
    std::snprintf(buf, sizeof buf, " %11s", name.c_str());
    s << buf;
  }
  s << "\n";
  for (std::size_t t = 0; t < e.confusion.size(); ++t) {
    std::snprintf(buf, sizeof buf, "%-12s", e.class_names[t].c_str());
    s << buf;
    for (long long count : e.confusion[t]) {
      std::snprintf(buf, sizeof buf, " %11lld", count);
      s << buf;
    }
    s << "\n";
  }
  return s.str();
}

namespace {

stats::Json MetricsJson(const nn::Metrics& e) {
  stats::Json j;
  j["rows"] = e.total;
  j["threshold"] = e.threshold;
  j["accuracy"] = e.accuracy;
  j["macro_f1"] = e.macro_f1;
  j["classes"] = stats::Json::object();
  for (const nn::ClassMetrics& m : e.classes) {
    j["classes"][m.name] = {{"precision", m.precision},
                            {"recall", m.recall},
                            {"f1", m.f1},
                            {"support", m.support}};
  }
  j["confusion"] = {{"labels", e.class_names}, {"matrix", e.confusion}};
  return j;
}

}  // namespace

std::string EvaluationToJson(const nn::Metrics& e) { return stats::JsonLine(MetricsJson(e)); }

std::string LogEvaluationToJson(const LogEvaluation& e) {
  std::array<long long, kClasses.size()> decided{};
  long long playable = 0;
  for (std::size_t i = 0; i < e.decided.size(); ++i) {
    if (!e.playable[i]) continue;
    ++playable;
    ++decided[Idx(e.decided[i])];
  }
  stats::Json j;
  j["frames"] = e.time.size();
  j["playable_frames"] = playable;
  j["decided"] = stats::Json::object();
  for (LabelClass c : kClasses) j["decided"][std::string(LabelClassName(c))] = decided[Idx(c)];
  j["has_labels"] = e.has_labels;
  if (e.has_labels) j.update(MetricsJson(e.frames));  // the metrics' fields follow
  return stats::JsonLine(j);
}

bool LogEvaluationOptions::IsValid(std::string* why) const { return opt::CheckAll(*this, why); }

LogEvaluation EvaluateLog(const nn::Model& model, const io::GameLog& log,
                          const io::LabelSet* labels, const LogEvaluationOptions& options,
                          const std::string& log_path) {
  std::string why;
  if (!options.IsValid(&why)) throw UsageError(why);
  const rules::OutputMap classes = rules::CheckInterventionModel(model, "model");
  LogEvaluation e;
  e.threshold = model.threshold;
  e.time = log.time;
  const auto track = SituationTrack(log, options.home_team, options.situation, log_path);
  e.playable = rules::PlayableFrames(log, options.stoppage);
  const std::size_t n = track.size();
  e.output.resize(n);
  e.decided.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::array<double, 2> out{};
    model.Predict(track[i], out);
    // Report outputs as (sweep_ball, block) whatever the model's output order.
    e.output[i] = {out[static_cast<std::size_t>(classes.sweep_ball)],
                   out[static_cast<std::size_t>(classes.block)]};
    e.decided[i] = Classify(model, classes, track[i]);
  }
  if (labels) {
    if (labels->log_uuid != log.header.uuid)
      throw DataError(log_path, "labels",
                      "labels were made for log " + labels->log_uuid + ", not " + log.header.uuid);
    e.has_labels = true;
    io::LabelsPerFrame(*labels, log.num_frames(), &e.label, &e.labelled);
    std::vector<LabelClass> truth, decided;
    for (std::size_t i = 0; i < n; ++i) {
      if (!e.playable[i]) continue;
      truth.push_back(e.label[i]);
      decided.push_back(e.decided[i]);
    }
    e.frames = ScoreDecisions(truth, decided, model.threshold);
  }
  return e;
}

void WriteLogPlot(const std::string& path, const LogEvaluation& e, const std::string& title) {
  using view::Chart;
  const std::size_t n = e.time.size();
  const double t0 = n ? e.time.front() : 0.0;
  const double t1 = n ? e.time.back() : 1.0;
  const int width = static_cast<int>(std::clamp<double>(200.0 + 12.0 * (t1 - t0), 1200.0, 4000.0));
  Chart chart(width, 420, title);
  chart.SetX({t0, t1 > t0 ? t1 : t0 + 1.0}, "time [s]");
  chart.SetY({0.0, 1.0}, "output level");

  // BGR colours.
  const cv::Scalar kSweep(40, 140, 255), kBlock(200, 90, 30), kNoneBand(120, 200, 120),
      kStop(160, 160, 160), kThreshold(30, 30, 200);
  const double half = n > 1 ? 0.5 * (t1 - t0) / static_cast<double>(n - 1) : 0.5;
  // Runs of equal state become one band each.
  auto bands = [&](auto state_of, auto colour_of, double alpha) {
    std::size_t i = 0;
    while (i < n) {
      const int s = state_of(i);
      std::size_t j = i;
      while (j + 1 < n && state_of(j + 1) == s) ++j;
      if (s >= 0) chart.Band(e.time[i] - half, e.time[j] + half, colour_of(s), alpha);
      i = j + 1;
    }
  };
  bands([&](std::size_t i) { return e.playable[i] ? -1 : 0; }, [&](int) { return kStop; }, 0.35);
  if (e.has_labels) {
    bands([&](std::size_t i) { return e.labelled[i] ? static_cast<int>(e.label[i]) : -1; },
          [&](int s) {
            return s == static_cast<int>(LabelClass::kSweepBall) ? kSweep
                   : s == static_cast<int>(LabelClass::kBlock)   ? kBlock
                                                                 : kNoneBand;
          },
          0.25);
  }
  std::vector<double> sweep(n), block(n);
  for (std::size_t i = 0; i < n; ++i) {
    sweep[i] = e.output[i][0];
    block[i] = e.output[i][1];
  }
  chart.Line(e.time, sweep, kSweep, 1);
  chart.Line(e.time, block, kBlock, 1);
  chart.DashedHorizontal(e.threshold, kThreshold);
  chart.AddLegend("sweep_ball output", kSweep);
  chart.AddLegend("block output", kBlock);
  char threshold[40];
  std::snprintf(threshold, sizeof threshold, "threshold %.6g", e.threshold);
  chart.AddLegend(threshold, kThreshold);
  if (e.has_labels) {
    chart.AddLegend("label sweep_ball", kSweep, true);
    chart.AddLegend("label block", kBlock, true);
    chart.AddLegend("label none", kNoneBand, true);
  }
  chart.AddLegend("stoppage", kStop, true);
  view::WritePng(path, chart.Finish());
}

}  // namespace soty::train
