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

// Another class set than the paper's is stored (/@classes), read back, bounds /y's values and
// enters the content UUID; the paper's is not written, so its files keep their bytes.
TEST(DatasetFile, ClassSetRoundTrip) {
  TempDir dir;
  Dataset d = testing::SampleDataset(50);
  d.uuid.clear();
  WriteDataset(dir.Path("paper.h5"), d);
  std::string why;
  d.classes = *ClassSet::Parse("sweep_ball,block,keeper_out", &why);
  d.y[7] = static_cast<LabelClass>(3);
  WriteDataset(dir.Path("three.h5"), d);
  const Dataset back = ReadDataset(dir.Path("three.h5"));
  EXPECT_EQ(back.classes, d.classes);
  EXPECT_EQ(back.y[7], static_cast<LabelClass>(3));
  Dataset same_rows = d;
  same_rows.classes = ClassSet::Paper();
  same_rows.y[7] = LabelClass::kNone;
  d.y[7] = LabelClass::kNone;
  WriteDataset(dir.Path("three0.h5"), d);
  WriteDataset(dir.Path("paper0.h5"), same_rows);
  EXPECT_NE(ReadDataset(dir.Path("three0.h5")).uuid, ReadDataset(dir.Path("paper0.h5")).uuid);
  EXPECT_EQ(ReadDataset(dir.Path("paper0.h5")).classes, ClassSet::Paper());
  // A value beyond the set is refused.
  same_rows.y[7] = static_cast<LabelClass>(3);
  ExpectDataError([&] { WriteDataset(dir.Path("bad.h5"), same_rows); }, dir.Path("bad.h5"), "/y",
                  "class id 3");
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
