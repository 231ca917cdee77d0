#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "io_test_util.hpp"
#include "soty/io/dataset.hpp"

namespace soty::io {
namespace {

using soty::test::ExpectDataError;
using testing::RawFile;
using soty::test::ReadFile;
using soty::test::TempDir;

Dataset SampleDataset(std::size_t n) {
  Dataset d;
  d.uuid = "d0d0d0d0-0000-8000-8000-000000000042";
  d.feature_names.assign(kSituationNames.begin(), kSituationNames.end());
  d.sources = {"log-a", "log-b", "log-c"};
  d.notes = "soty-train dataset --none-ratio 1 --seed 3";
  for (std::size_t i = 0; i < n; ++i) {
    SituationVector x;
    for (int j = 0; j < kNumSituationVariables; ++j) {
      x[j] = std::sin(0.37 * static_cast<double>(i) + j) * (j < 2 ? 3.0 : 0.7);
    }
    d.X.push_back(x);
    d.y.push_back(static_cast<LabelClass>(i % 3));
    d.source.push_back(static_cast<std::int32_t>(i % 3));
    d.frame.push_back(static_cast<std::int64_t>(10 * i));
  }
  return d;
}

TEST(DatasetFile, RoundTrip) {
  TempDir dir;
  const Dataset d = SampleDataset(9000);  // more than one chunk
  WriteDataset(dir.Path("d.h5"), d);
  EXPECT_EQ(ReadDataset(dir.Path("d.h5")), d);
}

TEST(DatasetFile, EmptyRoundTrip) {
  TempDir dir;
  const Dataset d = SampleDataset(0);
  WriteDataset(dir.Path("d.h5"), d);
  EXPECT_EQ(ReadDataset(dir.Path("d.h5")), d);
}

TEST(DatasetFile, ContentUuidWhenEmpty) {
  TempDir dir;
  Dataset d = SampleDataset(50);
  d.uuid.clear();
  WriteDataset(dir.Path("a.h5"), d);
  WriteDataset(dir.Path("b.h5"), d);
  const Dataset a = ReadDataset(dir.Path("a.h5"));
  EXPECT_EQ(a.uuid.size(), 36u);
  EXPECT_TRUE(ReadFile(dir.Path("a.h5")) == ReadFile(dir.Path("b.h5")));
  d.frame[3] += 1;
  WriteDataset(dir.Path("c.h5"), d);
  EXPECT_NE(ReadDataset(dir.Path("c.h5")).uuid, a.uuid);
}

TEST(DatasetFile, WriteValidates) {
  TempDir dir;
  const std::string p = dir.Path("d.h5");
  Dataset d = SampleDataset(10);
  d.X[4][2] = std::numeric_limits<double>::infinity();
  ExpectDataError([&] { WriteDataset(p, d); }, p, "/X row 4", "not finite");
  d = SampleDataset(10);
  d.source[2] = 3;
  ExpectDataError([&] { WriteDataset(p, d); }, p, "/source", "outside /sources");
  d = SampleDataset(10);
  d.frame.pop_back();
  ExpectDataError([&] { WriteDataset(p, d); }, p, "/frame");
  d = SampleDataset(10);
  d.feature_names.pop_back();
  ExpectDataError([&] { WriteDataset(p, d); }, p, "/X@feature_names");
}

class DatasetValidation : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = dir_.Path("d.h5");
    WriteDataset(path_, SampleDataset(100));
  }
  void ExpectReadError(const std::string& field, const std::string& fragment = "") {
    ExpectDataError([&] { ReadDataset(path_); }, path_, field, fragment);
  }
  TempDir dir_;
  std::string path_;
};

TEST_F(DatasetValidation, MissingFile) {
  ExpectDataError([&] { ReadDataset(dir_.Path("none.h5")); }, dir_.Path("none.h5"), "",
                  "no such file");
}

TEST_F(DatasetValidation, NotHdf5) {
  soty::test::WriteFile(path_, std::string(4096, '\x7f'));
  ExpectReadError("", "not an HDF5 file");
}

TEST_F(DatasetValidation, Truncated) {
  testing::Truncate(path_, 0.75);
  ExpectReadError("");
}

TEST_F(DatasetValidation, WrongFormat) {
  { RawFile(path_).Object().WriteAttribute("format", "soty.model"); }
  ExpectReadError("/@format", "soty.model");
}

TEST_F(DatasetValidation, WrongVersion) {
  { RawFile(path_).Object().WriteAttribute<std::int32_t>("version", 99); }
  ExpectReadError("/@version", "version 99");
}

TEST_F(DatasetValidation, MissingDataset) {
  { RawFile(path_).Delete("/y"); }
  ExpectReadError("/y", "missing");
}

TEST_F(DatasetValidation, MissingFeatureNames) {
  { RawFile(path_).DeleteAttribute("/X", "feature_names"); }
  ExpectReadError("/X@feature_names", "missing");
}

TEST_F(DatasetValidation, WrongShape) {
  {
    RawFile f(path_);
    f.Delete("/X");
    std::vector<double> v(100 * 9, 0.0);
    f.Object().WriteDataset<double>("X", v, {100, 9});
  }
  ExpectReadError("/X", "wrong shape: [100, 9], expected [*, 10]");
}

TEST_F(DatasetValidation, RowCountsDiffer) {
  {
    RawFile f(path_);
    f.Delete("/frame");
    std::vector<std::int64_t> v(99, 0);
    f.Object().WriteDataset<std::int64_t>("frame", v, {99});
  }
  ExpectReadError("/frame", "wrong shape");
}

TEST_F(DatasetValidation, WrongType) {
  {
    RawFile f(path_);
    f.Delete("/y");
    std::vector<float> v(100, 1.0f);
    f.Object().WriteDataset<float>("y", v, {100});
  }
  ExpectReadError("/y", "wrong type: stored as float32, expected int8");
}

TEST_F(DatasetValidation, IntegerTooWide) {
  {
    RawFile f(path_);
    f.Delete("/source");
    std::vector<std::int64_t> v(100, 0);
    f.Object().WriteDataset<std::int64_t>("source", v, {100});
  }
  ExpectReadError("/source", "wrong type: stored as int64, expected int32");
}

TEST_F(DatasetValidation, NanValue) {
  {
    RawFile f(path_);
    h5::Object d = f.Object().Open("X");
    std::vector<double> v(100 * 10);
    d.ReadAll(H5T_NATIVE_DOUBLE, v.data());
    v[10 * 42 + 7] = std::nan("");
    d.WriteAll(H5T_NATIVE_DOUBLE, v.data());
  }
  ExpectReadError("/X", "not finite");
}

TEST_F(DatasetValidation, BadClass) {
  {
    RawFile f(path_);
    h5::Object d = f.Object().Open("y");
    std::vector<std::int8_t> v(100, 1);
    v[17] = -1;
    d.WriteAll(H5T_NATIVE_INT8, v.data());
  }
  ExpectReadError("/y", "row 17");
}

TEST_F(DatasetValidation, SourceOutOfRange) {
  {
    RawFile f(path_);
    f.Delete("/sources");
    f.Object().WriteStrings("sources", {"log-a"});
  }
  ExpectReadError("/source", "outside /sources");
}

}  // namespace
}  // namespace soty::io
