#pragma once
// Evaluating an intervention model (soty-train evaluate): metrics over none and each class of
// the set (none / sweep_ball / block for the paper's) at the model's threshold, and the paper's
// replay check (the model applied to every frame of a stored game). See docs/training.md.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "soty/features/labels.hpp"
#include "soty/features/situation.hpp"
#include "soty/io/dataset.hpp"
#include "soty/io/gamelog.hpp"
#include "soty/io/labels.hpp"
#include "soty/nn/metrics.hpp"
#include "soty/nn/model.hpp"
#include "soty/rules/outputs.hpp"
#include "soty/rules/stoppages.hpp"

namespace soty::train {

// The metrics are nn::Metrics (soty/nn/metrics.hpp) over none and the classes of a set
// (ids = LabelClass values), with the model's threshold.

/// Metrics from true and decided classes, both shape = [N] (nn::ComputeMetrics over none and
/// the classes of `classes`), with `threshold` recorded.
nn::Metrics ScoreDecisions(std::span<const LabelClass> truth, std::span<const LabelClass> decided,
                           double threshold, const ClassSet& classes = {});

/// The model's decision on one row of raw situation variables, as a class of the model's set.
LabelClass Classify(const nn::Model& model, const rules::OutputMap& outputs,
                    const SituationVector& x);

/// The model on every row of the dataset, per class of the dataset's set. Throws DataError
/// (naming `model_path`) when the model does not take the dataset's features or its classes
/// are not the dataset's (in any order; `dataset_path` names the dataset in the message).
nn::Metrics Evaluate(const nn::Model& model, const io::Dataset& dataset,
                     const std::string& model_path = "", const std::string& dataset_path = "");

/// A readable table: accuracy, per-class precision/recall/F1/support, the confusion matrix.
std::string FormatEvaluation(const nn::Metrics& e);
/// One JSON object: {"rows" (Metrics::total), "threshold", "accuracy", "macro_f1",
/// "classes": {"none": {"precision", "recall", "f1", "support"}, "sweep_ball": ..., "block": ...
/// (one per class of the set)}, "confusion": {"labels": ["none","sweep_ball","block"],
/// "matrix": [[...],[...],[...]]}}
/// with matrix rows the true class and columns the predicted one.
std::string EvaluationToJson(const nn::Metrics& e);

/// The replay check on one stored game.
struct LogEvaluation {
  std::vector<double> time;  ///< shape = [N], seconds
  /// The classes of output, decided and label: the labels' set with labels, else the model's.
  ClassSet classes;
  std::vector<ClassOutputs> output;  ///< shape = [N, k], model outputs in the order of classes
  std::vector<LabelClass> decided;   ///< shape = [N], the model's decision per frame
  std::vector<bool> playable;                 ///< shape = [N], see rules::PlayableFrames
  bool has_labels = false;
  std::vector<LabelClass> label;  ///< shape = [N] when has_labels; none where unlabelled
  std::vector<bool> labelled;     ///< shape = [N] when has_labels
  /// When has_labels: metrics over the playable frames (unlabelled frames count as none).
  nn::Metrics frames;
  double threshold = 0.5;  ///< output level
};

struct LogEvaluationOptions {
  int home_team = 0;              ///< team index whose robot is R
  SituationParams situation;      ///< must match the dataset's (the defaults do)
  rules::StoppageParams stoppage;  ///< what counts as a stoppage (rules::PlayableFrames)
  bool IsValid(std::string* why) const;
};

/// Applies the model to every frame of `log`; `labels` may be null. Throws DataError (also
/// when the model's classes are not the labels').
LogEvaluation EvaluateLog(const nn::Model& model, const io::GameLog& log,
                          const io::LabelSet* labels, const LogEvaluationOptions& options,
                          const std::string& log_path = "");

/// One JSON object: {"frames", "playable_frames", "decided": {"none", "sweep_ball", "block"}
/// (decisions over the playable frames, one per class of e.classes), "has_labels"} and, when
/// has_labels, every field of EvaluationToJson(e.frames) as well.
std::string LogEvaluationToJson(const LogEvaluation& e);

/// Draws each class's output over time against the labels (coloured bands per class and
/// explicit none), stoppages shaded, the threshold as a dashed line; axes in seconds and
/// output level. Writes a PNG. Throws DataError if the file cannot be written.
void WriteLogPlot(const std::string& path, const LogEvaluation& e, const std::string& title);

}  // namespace soty::train

namespace soty {

template <>
struct opt::Table<train::LogEvaluationOptions> {
  using S = train::LogEvaluationOptions;
  static constexpr std::array kEntries = {
      opt::Int(&S::home_team, "home_team", "", opt::Closed(0, 1), "Team whose robot is R"),
      opt::Sub<&S::situation>("situation", "Must match the dataset's (the defaults do)"),
      opt::Sub<&S::stoppage>("stoppage", "What counts as a stoppage"),
  };
};
static_assert(opt::Covers<train::LogEvaluationOptions>());

}  // namespace soty
