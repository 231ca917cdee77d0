#include "soty/io/model_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "io_test_util.hpp"
#include "soty/features/situation.hpp"

namespace soty::io {
namespace {

using soty::test::ExpectDataError;
using testing::RawFile;
using soty::test::ReadFile;
using soty::test::TempDir;


void ExpectModelsEqual(const nn::Model& a, const nn::Model& b) {
  EXPECT_EQ(a.uuid, b.uuid);
  ASSERT_EQ(a.net.layer_sizes(), b.net.layer_sizes());
  EXPECT_EQ(a.net.slope(), b.net.slope());
  for (int l = 0; l < a.net.num_weight_layers(); ++l) {
    EXPECT_EQ(a.net.GetWeights(l), b.net.GetWeights(l)) << "layer " << l;
    EXPECT_EQ(a.net.GetBias(l), b.net.GetBias(l)) << "layer " << l;
  }
  EXPECT_EQ(a.norm.mean, b.norm.mean);
  EXPECT_EQ(a.norm.scale, b.norm.scale);
  EXPECT_EQ(a.feature_names, b.feature_names);
  EXPECT_EQ(a.output_names, b.output_names);
  EXPECT_EQ(a.threshold, b.threshold);
  const nn::TrainingInfo &s = a.training, &t = b.training;
  EXPECT_EQ(s.dataset_uuid, t.dataset_uuid);
  EXPECT_EQ(s.epochs, t.epochs);
  EXPECT_EQ(s.final_loss, t.final_loss);
  EXPECT_EQ(s.val_accuracy, t.val_accuracy);
  EXPECT_EQ(s.seed, t.seed);
  EXPECT_EQ(s.loss, t.loss);
  EXPECT_EQ(s.learning_rate, t.learning_rate);
  EXPECT_EQ(s.momentum, t.momentum);
  EXPECT_EQ(s.batch_size, t.batch_size);
  EXPECT_EQ(s.soty_version, t.soty_version);
}

TEST(ModelFile, RoundTrip) {
  TempDir dir;
  const nn::Model m = testing::SampleModel();
  WriteModel(dir.Path("m.h5"), m);
  const nn::Model back = ReadModel(dir.Path("m.h5"));
  ExpectModelsEqual(back, m);
  // Identical outputs, bit for bit.
  std::vector<double> raw(10), out_a(2), out_b(2);
  for (int r = 0; r < 20; ++r) {
    for (int i = 0; i < 10; ++i) raw[i] = std::sin(r * 1.3 + i);
    m.Predict(raw, out_a);
    back.Predict(raw, out_b);
    EXPECT_EQ(out_a, out_b);
  }
}

TEST(ModelFile, OtherLayerSizesRoundTrip) {
  TempDir dir;
  for (const std::vector<int>& sizes : std::vector<std::vector<int>>{{3, 1}, {4, 7, 5, 3, 2}}) {
    const nn::Model m = testing::SampleModel(sizes);
    WriteModel(dir.Path("m.h5"), m);
    ExpectModelsEqual(ReadModel(dir.Path("m.h5")), m);
  }
}

TEST(ModelFile, SameModelSameBytesAndContentUuid) {
  TempDir dir;
  nn::Model m = testing::SampleModel();
  m.uuid.clear();
  WriteModel(dir.Path("a.h5"), m);
  WriteModel(dir.Path("b.h5"), m);
  EXPECT_TRUE(ReadFile(dir.Path("a.h5")) == ReadFile(dir.Path("b.h5")));
  const std::string uuid = ReadModel(dir.Path("a.h5")).uuid;
  EXPECT_EQ(uuid.size(), 36u);
  m.threshold = 0.5;
  WriteModel(dir.Path("c.h5"), m);
  EXPECT_NE(ReadModel(dir.Path("c.h5")).uuid, uuid);
}

TEST(ModelFile, WriteValidates) {
  TempDir dir;
  const std::string p = dir.Path("m.h5");
  nn::Model m = testing::SampleModel();
  m.threshold = 1.0;
  ExpectDataError([&] { WriteModel(p, m); }, p, "/@threshold");
  m = testing::SampleModel();
  m.norm.scale[3] = 0.0;
  ExpectDataError([&] { WriteModel(p, m); }, p, "/normalizer/scale");
  m = testing::SampleModel();
  m.output_names.pop_back();
  ExpectDataError([&] { WriteModel(p, m); }, p, "/@output_names");
  m = testing::SampleModel();
  Eigen::MatrixXd w = m.net.GetWeights(1);
  w(2, 3) = std::nan("");
  m.net.SetWeights(1, w);
  ExpectDataError([&] { WriteModel(p, m); }, p, "/layers/1/weights", "not finite");
}


}  // namespace
}  // namespace soty::io
