// The shipped model against the shipped data: models/default.h5, read through soty::io, gives
// the stored reference outputs (models/default.reference.csv, written by an independent numpy
// forward pass in scripts/make-datasets.sh) on every row of datasets/heldout.h5 within 1e-6,
// and its held-out accuracy is the figure documented in models/README.md.
#include <array>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "soty/features/labels.hpp"
#include "soty/io/dataset.hpp"
#include "soty/io/model_file.hpp"
#include "soty/nn/metrics.hpp"
#include "soty/nn/model.hpp"
#include "soty/train/evaluate.hpp"

namespace {

const std::string kRoot = SOTY_SOURCE_DIR;
const std::string kModel = kRoot + "/models/default.h5";
const std::string kTrain = kRoot + "/datasets/train.h5";
const std::string kHeldout = kRoot + "/datasets/heldout.h5";
const std::string kReference = kRoot + "/models/default.reference.csv";

// Documented in models/README.md: accuracy of models/default.h5 on datasets/heldout.h5 at the
// model's threshold (4464 + 3880 + 374 of 9114 rows). The model is fixed, so only rounding of
// the last bits could move a row across the threshold: the margin is a handful of rows.
constexpr double kHeldoutAccuracy = 0.956550;
constexpr double kAccuracyMargin = 0.0005;
constexpr long long kHeldoutRows = 9114;

struct Reference {
  std::vector<int> label;
  std::vector<std::array<double, 2>> out;  // sweep_ball, block
};

Reference ReadReference(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  Reference r;
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "row,label,sweep_ball,block") << path;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::istringstream s(line);
    std::string row, label, a, b;
    std::getline(s, row, ',');
    std::getline(s, label, ',');
    std::getline(s, a, ',');
    std::getline(s, b, ',');
    EXPECT_EQ(std::stoll(row), static_cast<long long>(r.label.size())) << path << ": " << line;
    r.label.push_back(std::stoi(label));
    r.out.push_back({std::stod(a), std::stod(b)});
  }
  return r;
}

TEST(DefaultModel, ReproducesReferenceOutputsOnHeldoutRows) {
  const soty::nn::Model model = soty::io::ReadModel(kModel);
  const soty::io::Dataset heldout = soty::io::ReadDataset(kHeldout);
  const Reference ref = ReadReference(kReference);
  ASSERT_EQ(static_cast<long long>(heldout.size()), kHeldoutRows);
  ASSERT_EQ(ref.label.size(), heldout.size());
  ASSERT_EQ(model.net.num_inputs(), 10);
  ASSERT_EQ(model.net.num_outputs(), 2);
  ASSERT_EQ(model.output_names, (std::vector<std::string>{"sweep_ball", "block"}));

  double worst = 0.0;
  std::size_t bad = 0;
  std::array<double, 2> out{};
  for (std::size_t i = 0; i < heldout.size(); ++i) {
    ASSERT_EQ(ref.label[i], static_cast<int>(heldout.y[i])) << "row " << i;
    model.Predict(heldout.X[i], out);
    for (std::size_t k = 0; k < 2; ++k) {
      const double d = std::abs(out[k] - ref.out[i][k]);
      worst = std::max(worst, d);
      if (!(d <= 1e-6) && bad++ < 5) ADD_FAILURE() << "row " << i << " output " << k << ": "
                                                   << out[k] << " vs reference " << ref.out[i][k];
    }
  }
  EXPECT_EQ(bad, 0u);
  EXPECT_LE(worst, 1e-6);

  // The batched path gives the same outputs.
  soty::nn::RowMatrix X(static_cast<Eigen::Index>(heldout.size()), 10);
  for (std::size_t i = 0; i < heldout.size(); ++i)
    for (std::size_t j = 0; j < 10; ++j)
      X(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = heldout.X[i][j];
  const soty::nn::RowMatrix Y = model.PredictBatch(X);
  ASSERT_EQ(Y.rows(), X.rows());
  for (Eigen::Index i = 0; i < Y.rows(); ++i)
    for (Eigen::Index k = 0; k < 2; ++k)
      ASSERT_NEAR(Y(i, k), ref.out[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)],
                  1e-6)
          << "row " << i;
}

TEST(DefaultModel, HeldoutAccuracyIsTheDocumentedFigure) {
  const soty::nn::Model model = soty::io::ReadModel(kModel);
  const soty::io::Dataset heldout = soty::io::ReadDataset(kHeldout);
  ASSERT_EQ(static_cast<long long>(heldout.size()), kHeldoutRows);

  // Model::Decide row by row, against the labels.
  long long right = 0;
  for (std::size_t i = 0; i < heldout.size(); ++i)
    if (model.Decide(heldout.X[i]) + 1 == static_cast<int>(heldout.y[i])) ++right;
  const double accuracy = static_cast<double>(right) / static_cast<double>(heldout.size());
  EXPECT_NEAR(accuracy, kHeldoutAccuracy, kAccuracyMargin) << right << " of " << heldout.size();

  // soty-train evaluate's path gives the same figure.
  const soty::train::Evaluation e = soty::train::Evaluate(model, heldout, kModel);
  EXPECT_EQ(e.rows, kHeldoutRows);
  EXPECT_DOUBLE_EQ(e.accuracy, accuracy);
  // Every class present in the held-out games is found, not only the majority one.
  for (const auto& c : e.classes)
    if (c.support > 0) {
      EXPECT_GT(c.recall, 0.5);
    }
}

TEST(DefaultModel, WasTrainedOnTheShippedTrainingSet) {
  const soty::nn::Model model = soty::io::ReadModel(kModel);
  const soty::io::Dataset train = soty::io::ReadDataset(kTrain);
  const soty::io::Dataset heldout = soty::io::ReadDataset(kHeldout);
  EXPECT_EQ(model.training.dataset_uuid, train.uuid);
  EXPECT_EQ(model.training.seed, 1u);
  // Held out means no game in common.
  for (const std::string& s : heldout.sources)
    for (const std::string& t : train.sources) EXPECT_NE(s, t);
}

}  // namespace
