// Retraining from the shipped data: soty::train::Fit on datasets/train.h5 with the documented
// options (every soty-train fit default, seed 1; see models/README.md) reaches the documented
// held-out accuracy on datasets/heldout.h5, within a stated margin.
#include <string>

#include <gtest/gtest.h>

#include "soty/io/dataset.hpp"
#include "soty/io/model_file.hpp"
#include "soty/train/evaluate.hpp"
#include "soty/train/fit.hpp"

namespace {

const std::string kRoot = SOTY_SOURCE_DIR;

// models/README.md: models/default.h5 scores 0.956550 on the held-out rows. A retrain in
// another build type (other compiler flags, sanitizers) may round differently and take
// another path through SGD; it must still land within this margin.
constexpr double kHeldoutAccuracy = 0.956550;
constexpr double kMargin = 0.02;

TEST(Retrain, ReachesTheDocumentedHeldoutAccuracy) {
  const soty::io::Dataset train = soty::io::ReadDataset(kRoot + "/datasets/train.h5");
  const soty::io::Dataset heldout = soty::io::ReadDataset(kRoot + "/datasets/heldout.h5");

  soty::train::FitOptions options;  // the documented options: the defaults, seed 1
  options.train.seed = 1;
  std::string why;
  ASSERT_TRUE(options.IsValid(&why)) << why;

  const soty::nn::TrainResult r = soty::train::Fit(train, options);
  ASSERT_GT(r.best_epoch, 0);
  EXPECT_EQ(r.model.training.dataset_uuid, train.uuid);

  const soty::train::Evaluation e = soty::train::Evaluate(r.model, heldout);
  EXPECT_NEAR(e.accuracy, kHeldoutAccuracy, kMargin);
  for (const auto& c : e.classes)
    if (c.support > 0) {
      EXPECT_GT(c.recall, 0.5);
    }

  // The same seed and options as the shipped model: both land on the same held-out figure.
  const soty::nn::Model shipped = soty::io::ReadModel(kRoot + "/models/default.h5");
  const soty::train::Evaluation s = soty::train::Evaluate(shipped, heldout);
  EXPECT_NEAR(e.accuracy, s.accuracy, kMargin);
}

}  // namespace
