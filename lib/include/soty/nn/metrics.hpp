#pragma once
// Classification metrics for the intervention module (and any C-class problem).
//
// Class ids: 0 is "none" (no intervention), k >= 1 is output k - 1 of the net; for the
// default model 0 none, 1 sweep_ball, 2 block, the same numbering as soty::LabelClass.
// A prediction is DecideClass(outputs, threshold) = Model::Decide(...) + 1.
//
// Definitions, for class c: precision = TP / (TP + FP), recall = TP / (TP + FN),
// F1 = 2 P R / (P + R); each is 0 when its denominator is 0 (no such predictions / rows).
// Macro F1 is the plain mean of F1 over all classes listed in class_names.
#include <span>
#include <string>
#include <vector>

#include "soty/nn/mlp.hpp"
#include "soty/nn/model.hpp"

namespace soty::nn {

inline constexpr int kNoneClass = 0;

/// 0 when the largest output is below threshold, else 1 + the index of the largest output
/// (the first one on ties). outputs: shape = [m].
int DecideClass(std::span<const double> outputs, double threshold);

struct ClassMetrics {
  std::string name;
  long long support = 0;    ///< rows whose true class is this one
  long long predicted = 0;  ///< rows predicted as this class
  double precision = 0.0;   ///< fraction in [0, 1]
  double recall = 0.0;      ///< fraction in [0, 1]
  double f1 = 0.0;          ///< fraction in [0, 1]
};

/// The one metrics type of the project: nn::Evaluate gives it for raw inputs, and
/// soty-train evaluate (train::Evaluate, train::ScoreDecisions) for datasets and logs.
struct Metrics {
  std::vector<std::string> class_names;         ///< shape = [C]
  std::vector<std::vector<long long>> confusion;  ///< [true][predicted], shape = [C, C]
  long long total = 0;                          ///< rows counted
  double accuracy = 0.0;                        ///< fraction in [0, 1]; 0 when total == 0
  std::vector<ClassMetrics> classes;            ///< shape = [C]
  double macro_f1 = 0.0;                        ///< fraction in [0, 1]
  /// The decision threshold the predictions were made at (output level): the model's in
  /// Evaluate and train::ScoreDecisions; 0 from ComputeMetrics, which sees no outputs.
  double threshold = 0.0;
};

/// truth, predicted: shape = [n], ids in [0, class_names.size()). Asserts on ids out of range
/// and on different lengths (programmer errors: validate data before).
Metrics ComputeMetrics(std::span<const int> truth, std::span<const int> predicted,
                       const std::vector<std::string>& class_names);

/// {"none", model.output_names...}; output names default to "y1".."yM" when missing.
std::vector<std::string> ClassNames(const Model& model);

/// Predicted class ids for raw inputs X (shape = [n, num_inputs]) under model.threshold.
std::vector<int> PredictClasses(const Model& model, const RowMatrix& X);

/// Metrics of the model on raw inputs X (shape = [n, num_inputs]) against true class ids
/// (shape = [n]) with ClassNames(model).
Metrics Evaluate(const Model& model, const RowMatrix& X, std::span<const int> truth);

}  // namespace soty::nn
