#include "soty/train/evaluate.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "soty/core/error.hpp"
#include "soty/nn/metrics.hpp"
#include "soty/train/dataset.hpp"
#include "train/chart.hpp"

namespace soty::train {
namespace {

std::size_t Idx(LabelClass c) {
  return static_cast<std::size_t>(static_cast<int>(c));
}

constexpr std::array<LabelClass, kNumClasses> kClasses = {LabelClass::kNone, LabelClass::kSweepBall,
                                                          LabelClass::kBlock};

std::string Num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

Evaluation ScoreDecisions(std::span<const LabelClass> truth, std::span<const LabelClass> decided,
                          double threshold) {
  assert(truth.size() == decided.size());
  // One definition of the metrics for the whole project: nn::ComputeMetrics, whose class ids
  // are LabelClass values (0 none, 1 sweep_ball, 2 block).
  std::vector<int> t(truth.size()), d(decided.size());
  for (std::size_t i = 0; i < truth.size(); ++i) {
    t[i] = static_cast<int>(truth[i]);
    d[i] = static_cast<int>(decided[i]);
  }
  std::vector<std::string> names;
  for (LabelClass c : kClasses) names.emplace_back(LabelClassName(c));
  const nn::Metrics m = nn::ComputeMetrics(t, d, names);
  Evaluation e;
  e.threshold = threshold;
  e.rows = m.total;
  e.accuracy = m.accuracy;
  e.macro_f1 = m.macro_f1;
  for (std::size_t c = 0; c < kNumClasses; ++c) {
    e.classes[c].precision = m.classes[c].precision;
    e.classes[c].recall = m.classes[c].recall;
    e.classes[c].f1 = m.classes[c].f1;
    e.classes[c].support = m.classes[c].support;
    for (std::size_t k = 0; k < kNumClasses; ++k) e.confusion[c][k] = m.confusion[c][k];
  }
  return e;
}

LabelClass Classify(const nn::Model& model, const rules::OutputMap& outputs,
                    const SituationVector& x) {
  return outputs.ClassOfDecision(model.Decide(x));
}

Evaluation Evaluate(const nn::Model& model, const io::Dataset& dataset,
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

std::string FormatEvaluation(const Evaluation& e) {
  std::ostringstream s;
  char buf[160];
  std::snprintf(buf, sizeof buf, "rows %lld, threshold %.3g\naccuracy %.4f, macro F1 %.4f\n\n",
                static_cast<long long>(e.rows), e.threshold, e.accuracy, e.macro_f1);
  s << buf;
  std::snprintf(buf, sizeof buf, "%-12s %9s %9s %9s %9s\n", "class", "precision", "recall", "F1",
                "support");
  s << buf;
  for (LabelClass c : kClasses) {
    const ClassMetrics& m = e.classes[Idx(c)];
    std::snprintf(buf, sizeof buf, "%-12s %9.4f %9.4f %9.4f %9lld\n",
                  std::string(LabelClassName(c)).c_str(), m.precision, m.recall, m.f1,
                  static_cast<long long>(m.support));
    s << buf;
  }
  s << "\nconfusion (rows: true class, columns: decided class)\n";
  std::snprintf(buf, sizeof buf, "%-12s %11s %11s %11s\n", "", "none", "sweep_ball", "block");
  s << buf;
  for (LabelClass t : kClasses) {
    std::snprintf(buf, sizeof buf, "%-12s %11lld %11lld %11lld\n",
                  std::string(LabelClassName(t)).c_str(),
                  static_cast<long long>(e.confusion[Idx(t)][0]),
                  static_cast<long long>(e.confusion[Idx(t)][1]),
                  static_cast<long long>(e.confusion[Idx(t)][2]));
    s << buf;
  }
  return s.str();
}

std::string EvaluationToJson(const Evaluation& e) {
  std::ostringstream s;
  s << "{\"rows\": " << e.rows << ", \"threshold\": " << Num(e.threshold)
    << ", \"accuracy\": " << Num(e.accuracy) << ", \"macro_f1\": " << Num(e.macro_f1)
    << ", \"classes\": {";
  for (std::size_t c = 0; c < kNumClasses; ++c) {
    const ClassMetrics& m = e.classes[c];
    s << (c ? ", " : "") << "\"" << LabelClassName(kClasses[c])
      << "\": {\"precision\": " << Num(m.precision) << ", \"recall\": " << Num(m.recall)
      << ", \"f1\": " << Num(m.f1) << ", \"support\": " << m.support << "}";
  }
  s << "}, \"confusion\": {\"labels\": [\"none\", \"sweep_ball\", \"block\"], \"matrix\": [";
  for (std::size_t t = 0; t < kNumClasses; ++t) {
    s << (t ? ", " : "") << "[";
    for (std::size_t p = 0; p < kNumClasses; ++p) s << (p ? ", " : "") << e.confusion[t][p];
    s << "]";
  }
  s << "]}}";
  return s.str();
}

std::string LogEvaluationToJson(const LogEvaluation& e) {
  std::array<long long, kNumClasses> decided{};
  long long playable = 0;
  for (std::size_t i = 0; i < e.decided.size(); ++i) {
    if (!e.playable[i]) continue;
    ++playable;
    ++decided[Idx(e.decided[i])];
  }
  std::ostringstream s;
  s << "{\"frames\": " << e.time.size() << ", \"playable_frames\": " << playable
    << ", \"decided\": {\"none\": " << decided[0] << ", \"sweep_ball\": " << decided[1]
    << ", \"block\": " << decided[2] << "}, \"has_labels\": " << (e.has_labels ? "true" : "false");
  if (e.has_labels) {
    const std::string metrics = EvaluationToJson(e.frames);
    s << ", " << metrics.substr(1);  // splice the metrics object's fields in
  } else {
    s << "}";
  }
  return s.str();
}

bool LogEvaluationOptions::IsValid(std::string* why) const {
  DatasetOptions d;
  d.home_team = home_team;
  d.situation = situation;
  d.stoppage = stoppage;
  return d.IsValid(why);
}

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
  using detail::Chart;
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
  chart.AddLegend("threshold " + Num(e.threshold), kThreshold);
  if (e.has_labels) {
    chart.AddLegend("label sweep_ball", kSweep, true);
    chart.AddLegend("label block", kBlock, true);
    chart.AddLegend("label none", kNoneBand, true);
  }
  chart.AddLegend("stoppage", kStop, true);
  detail::WritePng(path, chart.Finish());
}

}  // namespace soty::train
