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

nn::Model SampleModel(std::vector<int> sizes = {10, 12, 6, 2}) {
  nn::Model m;
  m.uuid = "a0a0a0a0-0000-8000-8000-000000000007";
  m.net = nn::Mlp::Random(sizes, 1.7, 42);
  const auto in = static_cast<std::size_t>(sizes.front());
  for (std::size_t i = 0; i < in; ++i) {
    m.norm.mean.push_back(0.1 * static_cast<double>(i) - 0.3);
    m.norm.scale.push_back(0.5 + 0.25 * static_cast<double>(i));
    m.feature_names.push_back(i < kSituationNames.size() ? std::string(kSituationNames[i])
                                                         : "x" + std::to_string(i));
  }
  for (int o = 0; o < sizes.back(); ++o) {
    m.output_names.push_back(o == 0 ? "sweep_ball" : o == 1 ? "block" : "y" + std::to_string(o));
  }
  m.threshold = 0.42;
  m.training.dataset_uuid = "d0d0d0d0-0000-8000-8000-000000000042";
  m.training.epochs = 123;
  m.training.final_loss = 0.0123;
  m.training.val_accuracy = 0.917;
  m.training.seed = 0xdeadbeefcafeULL;
  m.training.loss = "cross_entropy";
  m.training.learning_rate = 0.05;
  m.training.momentum = 0.9;
  m.training.batch_size = 32;
  m.training.soty_version = "0.1.0";
  return m;
}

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
  const nn::Model m = SampleModel();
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
    const nn::Model m = SampleModel(sizes);
    WriteModel(dir.Path("m.h5"), m);
    ExpectModelsEqual(ReadModel(dir.Path("m.h5")), m);
  }
}

TEST(ModelFile, SameModelSameBytesAndContentUuid) {
  TempDir dir;
  nn::Model m = SampleModel();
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
  nn::Model m = SampleModel();
  m.threshold = 1.0;
  ExpectDataError([&] { WriteModel(p, m); }, p, "/@threshold");
  m = SampleModel();
  m.norm.scale[3] = 0.0;
  ExpectDataError([&] { WriteModel(p, m); }, p, "/normalizer/scale");
  m = SampleModel();
  m.output_names.pop_back();
  ExpectDataError([&] { WriteModel(p, m); }, p, "/@output_names");
  m = SampleModel();
  Eigen::MatrixXd w = m.net.GetWeights(1);
  w(2, 3) = std::nan("");
  m.net.SetWeights(1, w);
  ExpectDataError([&] { WriteModel(p, m); }, p, "/layers/1/weights", "not finite");
}

class ModelValidation : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = dir_.Path("m.h5");
    WriteModel(path_, SampleModel());
  }
  void ExpectReadError(const std::string& field, const std::string& fragment = "") {
    ExpectDataError([&] { ReadModel(path_); }, path_, field, fragment);
  }
  TempDir dir_;
  std::string path_;
};

TEST_F(ModelValidation, MissingFile) {
  ExpectDataError([&] { ReadModel(dir_.Path("none.h5")); }, dir_.Path("none.h5"), "",
                  "no such file");
}

TEST_F(ModelValidation, NotHdf5) {
  soty::test::WriteFile(path_, "#define SOTY_MODEL_H\n");
  ExpectReadError("", "not an HDF5 file");
}

TEST_F(ModelValidation, Truncated) {
  testing::Truncate(path_, 0.5);
  ExpectReadError("");
}

TEST_F(ModelValidation, WrongFormat) {
  { RawFile(path_).Object().WriteAttribute("format", "fann"); }
  ExpectReadError("/@format", "fann");
}

TEST_F(ModelValidation, WrongVersion) {
  { RawFile(path_).Object().WriteAttribute<std::int32_t>("version", 3); }
  ExpectReadError("/@version", "version 3");
}

TEST_F(ModelValidation, LayerSizesDoNotMatchWeights) {
  {
    RawFile f(path_);
    f.Delete("/layer_sizes");
    std::vector<std::int32_t> v = {10, 11, 6, 2};
    f.Object().WriteDataset<std::int32_t>("layer_sizes", v, {4});
  }
  ExpectReadError("/layers/0/weights", "does not match the layer sizes");
}

TEST_F(ModelValidation, FewerLayerSizesThanWeightLayers) {
  {
    RawFile f(path_);
    f.Delete("/layer_sizes");
    std::vector<std::int32_t> v = {10, 12, 6};
    f.Object().WriteDataset<std::int32_t>("layer_sizes", v, {3});
  }
  ExpectReadError("/layers/2", "more weight layers");
}

TEST_F(ModelValidation, BiasOfWrongLength) {
  {
    RawFile f(path_);
    f.Delete("/layers/1/bias");
    std::vector<double> v(5, 0.0);
    f.Object("/layers/1").WriteDataset<double>("bias", v, {5});
  }
  ExpectReadError("/layers/1/bias", "layer 2 has 6 neurons");
}

TEST_F(ModelValidation, MissingWeights) {
  { RawFile(path_).Delete("/layers/2/weights"); }
  ExpectReadError("/layers/2/weights", "missing");
}

TEST_F(ModelValidation, WeightsOfWrongType) {
  {
    RawFile f(path_);
    f.Delete("/layers/0/weights");
    std::vector<std::int32_t> v(12 * 10, 1);
    f.Object("/layers/0").WriteDataset<std::int32_t>("weights", v, {12, 10});
  }
  ExpectReadError("/layers/0/weights", "wrong type");
}

TEST_F(ModelValidation, NanWeight) {
  {
    RawFile f(path_);
    h5::Object d = f.Object().Open("layers/1/weights");
    std::vector<double> v(6 * 12);
    d.ReadAll(H5T_NATIVE_DOUBLE, v.data());
    v[13] = std::numeric_limits<double>::quiet_NaN();
    d.WriteAll(H5T_NATIVE_DOUBLE, v.data());
  }
  ExpectReadError("/layers/1/weights", "element 13 is not finite");
}

TEST_F(ModelValidation, BadThreshold) {
  { RawFile(path_).Object().WriteAttribute("threshold", 1.5); }
  ExpectReadError("/@threshold", "(0, 1)");
}

TEST_F(ModelValidation, BadSlope) {
  { RawFile(path_).Object().WriteAttribute("slope", -1.0); }
  ExpectReadError("/@slope", "positive");
}

TEST_F(ModelValidation, ZeroScale) {
  {
    RawFile f(path_);
    h5::Object d = f.Object().Open("normalizer/scale");
    std::vector<double> v(10, 1.0);
    v[4] = 0.0;
    d.WriteAll(H5T_NATIVE_DOUBLE, v.data());
  }
  ExpectReadError("/normalizer/scale element 4", "positive");
}

TEST_F(ModelValidation, FeatureNamesDoNotMatchInputs) {
  { RawFile(path_).Object().WriteStringsAttribute("feature_names", {"a", "b"}); }
  ExpectReadError("/@feature_names", "2 names for 10 inputs");
}

TEST_F(ModelValidation, MissingTrainingField) {
  { RawFile(path_).DeleteAttribute("/training", "seed"); }
  ExpectReadError("/training@seed", "missing");
}

TEST_F(ModelValidation, UnknownLoss) {
  { RawFile(path_).Object("/training").WriteAttribute("loss", "hinge"); }
  ExpectReadError("/training@loss", "hinge");
}

}  // namespace
}  // namespace soty::io
