// Fitting: option validation, learning a rule from a dataset, determinism,
// the training curve files.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "common/test_util.hpp"
#include "soty/core/error.hpp"
#include "soty/core/random.hpp"
#include "soty/train/dataset.hpp"
#include "soty/train/evaluate.hpp"
#include "soty/train/fit.hpp"

namespace soty::train {
namespace {

namespace fs = std::filesystem;

// Raw rows in SI ranges; the class follows a rule on three variables: block when the ball is
// near O and O's line through the ball meets the home goal near its centre, else sweep_ball
// when the ball is near the home goal, else none.
io::Dataset RuleDataset(std::uint64_t seed, int n) {
  Rng rng(seed);
  io::Dataset ds;
  ds.uuid = "rule-dataset-" + std::to_string(seed);
  ds.feature_names.assign(kSituationNames.begin(), kSituationNames.end());
  ds.sources = {"synthetic"};
  for (int i = 0; i < n; ++i) {
    SituationVector x{};
    x[kThetaBR] = Uniform(rng, 0.0, 3.14);
    x[kThetaBO] = Uniform(rng, 0.0, 3.14);
    x[kDBR] = Uniform(rng, 0.0, 1.2);
    x[kDBO] = Uniform(rng, 0.0, 1.2);
    x[kDBRG] = Uniform(rng, 0.0, 1.3);
    x[kDIRG] = Uniform(rng, 0.0, 1.0);
    x[kDBOG] = Uniform(rng, 0.0, 1.3);
    x[kDIOG] = Uniform(rng, 0.0, 1.0);
    x[kVB] = Uniform(rng, 0.0, 1.5);
    x[kVO] = Uniform(rng, 0.0, 0.8);
    LabelClass y = LabelClass::kNone;
    if (x[kDBO] < 0.4 && x[kDIRG] < 0.4)
      y = LabelClass::kBlock;
    else if (x[kDBRG] < 0.5)
      y = LabelClass::kSweepBall;
    ds.X.push_back(x);
    ds.y.push_back(y);
    ds.source.push_back(0);
    ds.frame.push_back(i);
  }
  return ds;
}

TEST(TrainFit, OptionsValidation) {
  FitOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  // The library names the options (the app writes its flags: soty-train fit --lr).
  auto bad = [](auto change, const std::string& flag) {
    FitOptions f;
    change(f);
    std::string w;
    EXPECT_FALSE(f.IsValid(&w)) << flag;
    EXPECT_NE(w.find(flag), std::string::npos) << w;
    EXPECT_THROW(Fit(RuleDataset(1, 10), f), UsageError) << flag;
  };
  bad([](FitOptions& f) { f.train.layer_sizes = {9, 12, 2}; }, "`layer_sizes`");
  bad([](FitOptions& f) { f.train.layer_sizes = {10, 12, 6}; }, "`layer_sizes`");  // > 5 classes
  {
    // Three outputs are valid options, but not for a dataset of the paper's two classes.
    FitOptions three;
    three.train.layer_sizes = {10, 12, 3};
    EXPECT_TRUE(three.IsValid(&why)) << why;
    try {
      Fit(RuleDataset(1, 10), three);
      ADD_FAILURE() << "no UsageError";
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find("`layer_sizes` must end with 2"), std::string::npos)
          << e.what();
    }
  }
  bad([](FitOptions& f) { f.train.layer_sizes = {10, 0, 2}; }, "`layer_sizes`");
  bad([](FitOptions& f) { f.train.epochs = 0; }, "`epochs`");
  bad([](FitOptions& f) { f.train.epochs = -3; }, "`epochs`");
  bad([](FitOptions& f) { f.train.learning_rate = 0.0; }, "`learning_rate`");
  bad([](FitOptions& f) { f.train.learning_rate = -0.1; }, "`learning_rate`");
  bad([](FitOptions& f) { f.train.momentum = 1.0; }, "`momentum`");
  bad([](FitOptions& f) { f.train.batch_size = 0; }, "`batch_size`");
  bad([](FitOptions& f) { f.train.validation_fraction = 1.0; }, "`validation_fraction`");
  bad([](FitOptions& f) { f.train.patience = -1; }, "`patience`");
  bad([](FitOptions& f) { f.train.threshold = 1.0; }, "`threshold`");
  bad([](FitOptions& f) { f.train.slope = 0.0; }, "`slope`");
  EXPECT_THROW(Fit(io::Dataset{}, FitOptions{}), DataError);
}

// Issue 10: an empty or one-class dataset names its file; training that diverges or collapses
// to a constant says so and what to try.
TEST(TrainFit, RefusesUnlearnableDataAndDivergence) {
  try {
    Fit(io::Dataset{}, FitOptions{}, "d.h5");
    FAIL();
  } catch (const DataError& e) {
    EXPECT_EQ(std::string(e.what()), "d.h5: /y: the dataset has no rows");
  }
  io::Dataset none = RuleDataset(3, 200);
  for (auto& c : none.y) c = LabelClass::kNone;
  try {
    Fit(none, FitOptions{}, "none.h5");
    FAIL();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("none.h5: /y: every row is none"), std::string::npos);
  }
  FitOptions wild;
  wild.train.learning_rate = 1e6;
  wild.train.epochs = 30;
  try {
    Fit(RuleDataset(5, 400), wild, "d.h5");
    FAIL() << "lr 1e6 trained a model";
  } catch (const ComputationError& e) {
    const std::string w = e.what();
    EXPECT_TRUE(w.find("diverged") != std::string::npos || w.find("collapsed") != std::string::npos)
        << w;
    EXPECT_NE(w.find("`learning_rate`"), std::string::npos) << w;
  }
}

TEST(TrainFit, LearnsARuleAndGeneralisesToFreshRows) {
  FitOptions o;
  o.train.epochs = 80;
  o.train.learning_rate = 0.05;
  o.train.patience = 15;
  o.train.seed = 3;
  const io::Dataset train = RuleDataset(11, 3000);
  const nn::TrainResult r = Fit(train, o);
  ASSERT_FALSE(r.history.empty());
  EXPECT_EQ(r.model.output_names, (std::vector<std::string>{"sweep_ball", "block"}));
  EXPECT_EQ(r.model.feature_names, train.feature_names);
  EXPECT_EQ(r.model.training.dataset_uuid, train.uuid);
  EXPECT_FALSE(r.model.uuid.empty());
  EXPECT_EQ(r.num_train + r.num_val, 3000);
  EXPECT_GT(r.history[static_cast<std::size_t>(r.best_epoch - 1)].val_accuracy, 0.9);
  const nn::Metrics held_out = Evaluate(r.model, RuleDataset(12, 2000), "");
  EXPECT_GT(held_out.accuracy, 0.9) << FormatEvaluation(held_out);
  EXPECT_GT(held_out.classes[static_cast<int>(LabelClass::kBlock)].recall, 0.7);
  EXPECT_GT(held_out.classes[static_cast<int>(LabelClass::kSweepBall)].recall, 0.7);

  // Same data and seed: the same bits.
  const nn::TrainResult again = Fit(train, o);
  for (int l = 0; l < r.model.net.num_weight_layers(); ++l) {
    EXPECT_EQ(r.model.net.GetWeights(l), again.model.net.GetWeights(l));
    EXPECT_EQ(r.model.net.GetBias(l), again.model.net.GetBias(l));
  }
  EXPECT_EQ(r.model.uuid, again.model.uuid);
}

TEST(TrainFit, TargetsReachTheTrainerAsEncoded) {
  // All rows none: every target is 0, so the outputs are driven below the threshold. (Fit
  // itself refuses a one-class dataset, so the encoding goes to nn::Train directly.)
  io::Dataset ds = RuleDataset(5, 400);
  for (auto& y : ds.y) y = LabelClass::kNone;
  EXPECT_THROW(Fit(ds, FitOptions{}), DataError);
  FitOptions o;
  o.train.epochs = 30;
  o.train.learning_rate = 0.05;
  const nn::TrainResult r =
      nn::Train(FeatureMatrix(ds.X), EncodeTargets(ds.y), {}, o.train);
  std::array<double, 2> out{};
  r.model.Predict(ds.X[0], out);
  EXPECT_LT(out[0], 0.2);
  EXPECT_LT(out[1], 0.2);
}

TEST(TrainFit, CurveFiles) {
  EXPECT_EQ(CurvePathFor("models/a.h5", ".csv"), "models/a.curve.csv");
  EXPECT_EQ(CurvePathFor("dir.v2/model", ".png"), "dir.v2/model.curve.png");

  FitOptions o;
  o.train.epochs = 12;
  o.train.patience = 0;
  const nn::TrainResult r = Fit(RuleDataset(2, 300), o);
  ASSERT_EQ(r.history.size(), 12u);
  const test::TempDir tmp;
  const fs::path& dir = tmp.dir();
  const std::string csv = (dir / "m.curve.csv").string(), png = (dir / "m.curve.png").string();
  WriteCurveCsv(csv, r.history);
  WriteCurvePng(png, r.history, r.best_epoch, "curve");
  std::ifstream f(csv);
  std::string line;
  std::getline(f, line);
  EXPECT_EQ(line, "epoch,train_loss,val_loss,val_accuracy");
  int rows = 0;
  while (std::getline(f, line)) {
    ++rows;
    std::stringstream ss(line);
    std::string cell;
    std::getline(ss, cell, ',');
    EXPECT_EQ(std::stoi(cell), rows);
    std::getline(ss, cell, ',');
    EXPECT_NEAR(std::stod(cell), r.history[static_cast<std::size_t>(rows - 1)].train_loss, 1e-8);
  }
  EXPECT_EQ(rows, 12);
  const cv::Mat img = cv::imread(png);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 900);
  EXPECT_EQ(img.rows, 500);

  // No validation part: NaN written as "nan", the plot still drawn.
  o.train.validation_fraction = 0.0;
  const nn::TrainResult nv = Fit(RuleDataset(2, 100), o);
  WriteCurveCsv(csv, nv.history);
  WriteCurvePng(png, nv.history, nv.best_epoch, "no validation");
  std::ifstream g(csv);
  std::getline(g, line);
  std::getline(g, line);
  EXPECT_NE(line.find("nan"), std::string::npos) << line;
  EXPECT_FALSE(cv::imread(png).empty());
  EXPECT_THROW(WriteCurveCsv("/nonexistent/dir/c.csv", r.history), DataError);
  EXPECT_THROW(WriteCurvePng("/nonexistent/dir/c.png", r.history, 1, ""), DataError);
}

}  // namespace
}  // namespace soty::train
