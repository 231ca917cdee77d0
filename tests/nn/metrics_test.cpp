// Metrics: confusion matrix, accuracy, precision / recall / F1 on hand-counted examples.
#include "soty/nn/metrics.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace soty::nn {
namespace {

const std::vector<std::string> kNames = {"none", "sweep_ball", "block"};

TEST(Metrics, HandCountedExample) {
  //            truth: 0 0 0 0 1 1 1 2 2 2
  //        predicted: 0 0 1 2 1 1 0 2 2 1
  const std::vector<int> truth = {0, 0, 0, 0, 1, 1, 1, 2, 2, 2};
  const std::vector<int> pred = {0, 0, 1, 2, 1, 1, 0, 2, 2, 1};
  const Metrics m = ComputeMetrics(truth, pred, kNames);
  EXPECT_EQ(m.total, 10);
  EXPECT_EQ(m.confusion, (std::vector<std::vector<long long>>{{2, 1, 1}, {1, 2, 0}, {0, 1, 2}}));
  EXPECT_DOUBLE_EQ(m.accuracy, 0.6);
  ASSERT_EQ(m.classes.size(), 3u);
  EXPECT_EQ(m.classes[0].name, "none");
  EXPECT_EQ(m.classes[0].support, 4);
  EXPECT_EQ(m.classes[0].predicted, 3);
  EXPECT_DOUBLE_EQ(m.classes[0].precision, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(m.classes[0].recall, 0.5);
  EXPECT_DOUBLE_EQ(m.classes[0].f1, 2 * (2.0 / 3) * 0.5 / (2.0 / 3 + 0.5));
  EXPECT_DOUBLE_EQ(m.classes[1].precision, 0.5);
  EXPECT_DOUBLE_EQ(m.classes[1].recall, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(m.classes[2].precision, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(m.classes[2].recall, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(m.classes[2].f1, 2.0 / 3.0);
  const double f0 = 2 * (2.0 / 3) * 0.5 / (2.0 / 3 + 0.5);
  const double f1 = 2 * 0.5 * (2.0 / 3) / (0.5 + 2.0 / 3);
  EXPECT_DOUBLE_EQ(m.macro_f1, (f0 + f1 + 2.0 / 3.0) / 3.0);
}

TEST(Metrics, EmptyClassesGiveZeroNotNaN) {
  const std::vector<int> truth = {0, 0, 1};
  const std::vector<int> pred = {0, 0, 0};
  const Metrics m = ComputeMetrics(truth, pred, kNames);
  EXPECT_EQ(m.classes[1].precision, 0.0);  // never predicted
  EXPECT_EQ(m.classes[1].recall, 0.0);
  EXPECT_EQ(m.classes[2].support, 0);  // never present
  EXPECT_EQ(m.classes[2].f1, 0.0);
  EXPECT_DOUBLE_EQ(m.accuracy, 2.0 / 3.0);
  const Metrics e = ComputeMetrics({}, {}, kNames);
  EXPECT_EQ(e.total, 0);
  EXPECT_EQ(e.accuracy, 0.0);
  EXPECT_EQ(e.macro_f1, 0.0);
}

TEST(Metrics, PerfectPrediction) {
  const std::vector<int> y = {2, 1, 0, 2};
  const Metrics m = ComputeMetrics(y, y, kNames);
  EXPECT_EQ(m.accuracy, 1.0);
  EXPECT_EQ(m.macro_f1, 1.0);
}

TEST(Metrics, DecideClassUsesArgmaxAndThreshold) {
  EXPECT_EQ(DecideClass(std::vector<double>{0.2, 0.3}, 0.5), 0);
  EXPECT_EQ(DecideClass(std::vector<double>{0.7, 0.3}, 0.5), 1);
  EXPECT_EQ(DecideClass(std::vector<double>{0.6, 0.9}, 0.5), 2);
  EXPECT_EQ(DecideClass(std::vector<double>{0.5, 0.1}, 0.5), 1);  // >= threshold
  EXPECT_EQ(DecideClass(std::vector<double>{0.8, 0.8}, 0.5), 1);  // first on ties
  EXPECT_EQ(DecideClass(std::vector<double>{0.1, 0.2, 0.95}, 0.9), 3);
}

TEST(Metrics, EvaluateAppliesTheModel) {
  Model model;
  model.net = Mlp({1, 2}, 1.0);
  Eigen::MatrixXd w(2, 1);
  w << 10, -10;
  model.net.SetWeights(0, w);
  model.norm = {{0.0}, {1.0}};
  model.output_names = {"sweep_ball", "block"};
  model.threshold = 0.9;
  RowMatrix X(4, 1);
  X << 1.0, -1.0, 0.0, 0.5;  // outputs: sweep, block, none (0.5 each), sweep
  const std::vector<int> truth = {1, 2, 0, 2};
  EXPECT_EQ(PredictClasses(model, X), (std::vector<int>{1, 2, 0, 1}));
  const Metrics m = Evaluate(model, X, truth);
  EXPECT_EQ(m.class_names, kNames);
  EXPECT_DOUBLE_EQ(m.accuracy, 0.75);
  EXPECT_EQ(m.confusion[2][1], 1);
  EXPECT_EQ(ClassNames(Model{}), (std::vector<std::string>{"none", "y1", "y2"}));
}

}  // namespace
}  // namespace soty::nn
