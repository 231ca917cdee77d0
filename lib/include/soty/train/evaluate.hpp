#pragma once
// Evaluating an intervention model (soty-train evaluate): three-class metrics over
// none / sweep_ball / block at the model's threshold, and the paper's replay check (the model
// applied to every frame of a stored game). See docs/training.md.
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

// The metrics are nn::Metrics (soty/nn/metrics.hpp) over the classes none, sweep_ball, block
// (ids = LabelClass values), with the model's threshold.

/// Metrics from true and decided classes, both shape = [N] (nn::ComputeMetrics over none,
/// sweep_ball, block), with `threshold` recorded.
nn::Metrics ScoreDecisions(std::span<const LabelClass> truth, std::span<const LabelClass> decided,
                          double threshold);

/// The model's decision on one row of raw situation variables, as a class.
LabelClass Classify(const nn::Model& model, const rules::OutputMap& outputs,
                    const SituationVector& x);

/// The model on every row of the dataset. Throws DataError (naming `model_path`) when the
/// model does not take the dataset's features.
nn::Metrics Evaluate(const nn::Model& model, const io::Dataset& dataset,
                    const std::string& model_path = "");

/// A readable table: accuracy, per-class precision/recall/F1/support, the confusion matrix.
std::string FormatEvaluation(const nn::Metrics& e);
/// One JSON object: {"rows" (Metrics::total), "threshold", "accuracy", "macro_f1",
/// "classes": {"none": {"precision", "recall", "f1", "support"}, "sweep_ball": ..., "block": ...},
/// "confusion": {"labels": ["none","sweep_ball","block"], "matrix": [[...],[...],[...]]}}
/// with matrix rows the true class and columns the predicted one.
std::string EvaluationToJson(const nn::Metrics& e);

/// The replay check on one stored game.
struct LogEvaluation {
  std::vector<double> time;                   ///< shape = [N], seconds
  std::vector<std::array<double, 2>> output;  ///< shape = [N, 2], model outputs (sweep, block)
  std::vector<LabelClass> decided;            ///< shape = [N], the model's decision per frame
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

/// Applies the model to every frame of `log`; `labels` may be null. Throws DataError.
LogEvaluation EvaluateLog(const nn::Model& model, const io::GameLog& log,
                          const io::LabelSet* labels, const LogEvaluationOptions& options,
                          const std::string& log_path = "");

/// One JSON object: {"frames", "playable_frames", "decided": {"none", "sweep_ball", "block"}
/// (decisions over the playable frames), "has_labels"} and, when has_labels, every field of
/// EvaluationToJson(e.frames) as well.
std::string LogEvaluationToJson(const LogEvaluation& e);

/// Draws the two outputs over time against the labels (coloured bands: sweep_ball, block,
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
