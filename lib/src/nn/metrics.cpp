// Confusion matrix, accuracy, per-class precision / recall / F1, macro F1.
#include "soty/nn/metrics.hpp"

#include <string>

#include "soty/core/check.hpp"

namespace soty::nn {
namespace {
// prefix + number (built by appending: g++ 12 -O3 warns falsely on "literal" + std::string).
std::string Numbered(const char* prefix, int k) {
  std::string s(prefix);
  s += std::to_string(k);
  return s;
}
}  // namespace

int DecideClass(std::span<const double> outputs, double threshold) {
  SOTY_CHECK(!outputs.empty(), "no outputs to decide from");
  std::size_t best = 0;
  for (std::size_t k = 1; k < outputs.size(); ++k)
    if (outputs[k] > outputs[best]) best = k;
  return outputs[best] >= threshold ? static_cast<int>(best) + 1 : kNoneClass;
}

Metrics ComputeMetrics(std::span<const int> truth, std::span<const int> predicted,
                       const std::vector<std::string>& class_names) {
  SOTY_CHECK(truth.size() == predicted.size(), "truth and predicted differ in length");
  const std::size_t c = class_names.size();
  SOTY_CHECK(c >= 1, "no class names");
  Metrics m;
  m.class_names = class_names;
  m.confusion.assign(c, std::vector<long long>(c, 0));
  long long correct = 0;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const int t = truth[k];
    const int p = predicted[k];
    SOTY_CHECK(t >= 0 && static_cast<std::size_t>(t) < c && p >= 0 &&
                   static_cast<std::size_t>(p) < c,
               "class id outside [0, " + std::to_string(c) + ")");
    ++m.confusion[t][p];
    if (t == p) ++correct;
  }
  m.total = static_cast<long long>(truth.size());
  m.accuracy = m.total > 0 ? static_cast<double>(correct) / static_cast<double>(m.total) : 0.0;
  double f1_sum = 0.0;
  for (std::size_t k = 0; k < c; ++k) {
    ClassMetrics cm;
    cm.name = class_names[k];
    const long long tp = m.confusion[k][k];
    for (std::size_t j = 0; j < c; ++j) {
      cm.support += m.confusion[k][j];
      cm.predicted += m.confusion[j][k];
    }
    cm.precision = cm.predicted > 0 ? static_cast<double>(tp) / static_cast<double>(cm.predicted)
                                    : 0.0;
    cm.recall = cm.support > 0 ? static_cast<double>(tp) / static_cast<double>(cm.support) : 0.0;
    const double pr = cm.precision + cm.recall;
    cm.f1 = pr > 0.0 ? 2.0 * cm.precision * cm.recall / pr : 0.0;
    f1_sum += cm.f1;
    m.classes.push_back(std::move(cm));
  }
  m.macro_f1 = f1_sum / static_cast<double>(c);
  return m;
}

std::vector<std::string> ClassNames(const Model& model) {
  std::vector<std::string> names = {"none"};
  const int m = model.net.num_outputs();
  for (int k = 0; k < m; ++k) {
    if (static_cast<std::size_t>(k) < model.output_names.size())
      names.push_back(model.output_names[k]);
    else
      names.push_back(Numbered("y", k + 1));
  }
  return names;
}

std::vector<int> PredictClasses(const Model& model, const RowMatrix& X) {
  const RowMatrix Y = model.PredictBatch(X);
  std::vector<int> classes(static_cast<std::size_t>(Y.rows()));
  for (Eigen::Index r = 0; r < Y.rows(); ++r)
    classes[r] = DecideClass(std::span<const double>(Y.row(r).data(), Y.cols()),
                             model.threshold);
  return classes;
}

Metrics Evaluate(const Model& model, const RowMatrix& X, std::span<const int> truth) {
  SOTY_CHECK(static_cast<Eigen::Index>(truth.size()) == X.rows(), "truth and X differ in rows");
  const std::vector<int> predicted = PredictClasses(model, X);
  Metrics m = ComputeMetrics(truth, predicted, ClassNames(model));
  m.threshold = model.threshold;
  return m;
}

}  // namespace soty::nn
