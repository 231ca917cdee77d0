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


TEST(DatasetFile, RoundTrip) {
  TempDir dir;
  const Dataset d = testing::SampleDataset(9000);  // more than one chunk
  WriteDataset(dir.Path("d.h5"), d);
  EXPECT_EQ(ReadDataset(dir.Path("d.h5")), d);
}

TEST(DatasetFile, EmptyRoundTrip) {
  TempDir dir;
  const Dataset d = testing::SampleDataset(0);
  WriteDataset(dir.Path("d.h5"), d);
  EXPECT_EQ(ReadDataset(dir.Path("d.h5")), d);
}

TEST(DatasetFile, ContentUuidWhenEmpty) {
  TempDir dir;
  Dataset d = testing::SampleDataset(50);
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
  Dataset d = testing::SampleDataset(10);
  d.X[4][2] = std::numeric_limits<double>::infinity();
  ExpectDataError([&] { WriteDataset(p, d); }, p, "/X row 4", "not finite");
  d = testing::SampleDataset(10);
  d.source[2] = 3;
  ExpectDataError([&] { WriteDataset(p, d); }, p, "/source", "outside /sources");
  d = testing::SampleDataset(10);
  d.frame.pop_back();
  ExpectDataError([&] { WriteDataset(p, d); }, p, "/frame");
  d = testing::SampleDataset(10);
  d.feature_names.pop_back();
  ExpectDataError([&] { WriteDataset(p, d); }, p, "/X@feature_names");
}


}  // namespace
}  // namespace soty::io
