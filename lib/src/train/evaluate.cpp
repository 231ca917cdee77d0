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

}  // namespace

nn::Metrics ScoreDecisions(std::span<const LabelClass> truth, std::span<const LabelClass> decided,
                           double threshold, const ClassSet& classes) {
  SOTY_CHECK(truth.size() == decided.size(), "truth and decided differ in length");
  // One definition of the metrics for the whole project: nn::ComputeMetrics, whose class ids
  // are LabelClass values (0 none, i + 1 the i-th class of the set).
  std::vector<int> t(truth.size()), d(decided.size());
  for (std::size_t i = 0; i < truth.size(); ++i) {
    t[i] = static_cast<int>(truth[i]);
    d[i] = static_cast<int>(decided[i]);
  }
  std::vector<std::string> names{"none"};
  for (const std::string& n : classes.names()) names.push_back(n);
  nn::Metrics m = nn::ComputeMetrics(t, d, names);
  m.threshold = threshold;
  return m;
}

LabelClass Classify(const nn::Model& model, const rules::OutputMap& outputs,
                    const SituationVector& x) {
  return outputs.ClassOfDecision(model.Decide(x));
}

namespace {

// to[v]: the class in `target` of the model's class value v (by name); a DataError unless the
// model's classes are target's, in any order.
std::vector<LabelClass> ClassesInto(const rules::OutputMap& outputs, const ClassSet& target,
                                    const std::string& model_path, const std::string& target_file) {
  std::vector<LabelClass> to(static_cast<std::size_t>(outputs.classes.size()) + 1,
                             LabelClass::kNone);
  bool same = outputs.classes.size() == target.size();
  for (int i = 0; i < outputs.classes.size() && same; ++i) {
    const auto found = target.Find(outputs.classes.names()[static_cast<std::size_t>(i)]);
    same = found.has_value();
    if (found) to[static_cast<std::size_t>(i) + 1] = *found;
  }
  if (!same)
    throw DataError(model_path, "output_names",
                    "the model's classes (" + outputs.classes.Joined() + ") are not those of " +
                        target_file + " (" + target.Joined() + ")");
  return to;
}

}  // namespace

nn::Metrics Evaluate(const nn::Model& model, const io::Dataset& dataset,
                     const std::string& model_path, const std::string& dataset_path) {
  const rules::OutputMap classes = rules::CheckInterventionModel(model, model_path);
  if (model.feature_names != dataset.feature_names)
    throw DataError(model_path, "feature_names",
                    "the model's features differ from the dataset's (another feature set?)");
  const std::vector<LabelClass> to =
      ClassesInto(classes, dataset.classes, model_path,
                  dataset_path.empty() ? std::string("the dataset") : dataset_path);
  std::vector<LabelClass> decided(dataset.size());
  for (std::size_t i = 0; i < dataset.size(); ++i)
    decided[i] = to[Idx(Classify(model, classes, dataset.X[i]))];
  return ScoreDecisions(dataset.y, decided, model.threshold, dataset.classes);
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
  std::vector<long long> decided(static_cast<std::size_t>(e.classes.size()) + 1, 0);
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
  for (std::size_t c = 0; c < decided.size(); ++c)
    j["decided"][std::string(e.classes.Name(static_cast<LabelClass>(c)))] = decided[c];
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
  // Outputs and decisions in the labels' class set when there are labels (the model's classes
  // must be theirs, in any order), else in the model's.
  e.classes = labels ? labels->classes : classes.classes;
  const std::vector<LabelClass> to = ClassesInto(
      classes, e.classes, "model", labels ? std::string("the labels") : std::string("the model"));
  std::vector<std::size_t> output_of(static_cast<std::size_t>(e.classes.size()));
  for (int i = 0; i < classes.classes.size(); ++i)
    output_of[static_cast<std::size_t>(ClassIndex(to[static_cast<std::size_t>(i) + 1]))] =
        static_cast<std::size_t>(i);
  const auto track = SituationTrack(log, options.home_team, options.situation, log_path);
  e.playable = rules::PlayableFrames(log, options.stoppage);
  const std::size_t n = track.size();
  const int k = e.classes.size();
  e.output.resize(n);
  e.decided.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    ClassOutputs out(k);
    model.Predict(track[i], out.span());
    // Report outputs in the order of e.classes, whatever the model's output order.
    e.output[i] = ClassOutputs(k);
    for (int c = 0; c < k; ++c)
      e.output[i][static_cast<std::size_t>(c)] = out[output_of[static_cast<std::size_t>(c)]];
    e.decided[i] = to[Idx(Classify(model, classes, track[i]))];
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
    e.frames = ScoreDecisions(truth, decided, model.threshold, e.classes);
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

  // BGR colours: sweep_ball and block keep theirs, the other classes by their known index.
  const cv::Scalar kNoneBand(120, 200, 120), kStop(160, 160, 160), kThreshold(30, 30, 200);
  auto colour_of_class = [&](LabelClass c) {
    static const cv::Scalar kByKey[] = {
        {40, 140, 255}, {200, 90, 30}, {60, 170, 60}, {160, 60, 160}, {30, 200, 200}};
    const int key = ClassKeyDigit(e.classes.Name(c));
    return key >= 1 ? kByKey[key - 1] : kNoneBand;
  };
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
          [&](int s) { return colour_of_class(static_cast<LabelClass>(s)); }, 0.25);
  }
  const int k = e.classes.size();
  for (int c = 0; c < k; ++c) {
    std::vector<double> y(n);
    for (std::size_t i = 0; i < n; ++i) y[i] = e.output[i][static_cast<std::size_t>(c)];
    chart.Line(e.time, y, colour_of_class(ClassAt(c)), 1);
  }
  chart.DashedHorizontal(e.threshold, kThreshold);
  for (int c = 0; c < k; ++c)
    chart.AddLegend(std::string(e.classes.Name(ClassAt(c))) + " output",
                    colour_of_class(ClassAt(c)));
  char threshold[40];
  std::snprintf(threshold, sizeof threshold, "threshold %.6g", e.threshold);
  chart.AddLegend(threshold, kThreshold);
  if (e.has_labels) {
    for (int c = 0; c < k; ++c)
      chart.AddLegend("label " + std::string(e.classes.Name(ClassAt(c))),
                      colour_of_class(ClassAt(c)), true);
    chart.AddLegend("label none", kNoneBand, true);
  }
  chart.AddLegend("stoppage", kStop, true);
  view::WritePng(path, chart.Finish());
}

}  // namespace soty::train
