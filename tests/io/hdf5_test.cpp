#include "io/hdf5.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <thread>

#include "io_test_util.hpp"
#include "soty/io/gamelog.hpp"

namespace soty::io {
namespace {

using soty::test::ExpectDataError;
using soty::test::ReadFile;
using soty::test::TempDir;

TEST(Hdf5, HandleClosesAndMoves) {
  h5::DataspaceHandle a(H5Screate(H5S_SCALAR));
  ASSERT_TRUE(a.valid());
  const hid_t id = a.get();
  EXPECT_GT(H5Iis_valid(id), 0);
  h5::DataspaceHandle b(std::move(a));
  EXPECT_FALSE(a.valid());
  EXPECT_EQ(b.get(), id);
  b.reset();
  h5::SilenceErrors();
  EXPECT_LE(H5Iis_valid(id), 0);
  H5Eclear2(H5E_DEFAULT);
}

TEST(Hdf5, AttributesRoundTrip) {
  TempDir dir;
  const std::string p = dir.Path("a.h5");
  {
    h5::File f = h5::File::Create(p);
    const h5::Object& r = f.root();
    r.WriteAttribute("d", 1.25);
    r.WriteAttribute<std::int8_t>("i8", -7);
    r.WriteAttribute<std::int32_t>("i32", -70000);
    r.WriteAttribute<std::int64_t>("i64", std::numeric_limits<std::int64_t>::min());
    r.WriteAttribute<std::uint64_t>("u64", std::numeric_limits<std::uint64_t>::max());
    r.WriteAttribute("s", "héllo");
    r.WriteAttribute("empty", "");
    r.WriteStringsAttribute("list", {"a", "", "ccc"});
    r.WriteStringsAttribute("none", {});
    const double arr[3] = {1, 2, 3};
    r.WriteArrayAttribute<double>("arr", arr);
    r.WriteAttribute("d", 2.5);  // replaces
    f.Close();
  }
  const h5::File f = h5::File::OpenRead(p);
  const h5::Object& r = f.root();
  EXPECT_EQ(r.ReadAttribute<double>("d"), 2.5);
  EXPECT_EQ(r.ReadAttribute<std::int8_t>("i8"), -7);
  EXPECT_EQ(r.ReadAttribute<std::int32_t>("i8"), -7);  // a narrower integer widens
  EXPECT_EQ(r.ReadAttribute<std::int32_t>("i32"), -70000);
  EXPECT_EQ(r.ReadAttribute<std::int64_t>("i64"), std::numeric_limits<std::int64_t>::min());
  EXPECT_EQ(r.ReadAttribute<std::uint64_t>("u64"), std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(r.ReadStringAttribute("s"), "héllo");
  EXPECT_EQ(r.ReadStringAttribute("empty"), "");
  EXPECT_EQ(r.ReadStringsAttribute("list"), (std::vector<std::string>{"a", "", "ccc"}));
  EXPECT_TRUE(r.ReadStringsAttribute("none").empty());
  EXPECT_EQ(r.ReadArrayAttribute<double>("arr"), (std::vector<double>{1, 2, 3}));
  EXPECT_TRUE(r.HasAttribute("s"));
  EXPECT_FALSE(r.HasAttribute("nope"));
  ExpectDataError([&] { r.ReadAttribute<double>("nope"); }, p, "/@nope", "missing");
  ExpectDataError([&] { r.ReadAttribute<std::int32_t>("i64"); }, p, "/@i64",
                  "stored as int64, expected int32");
  ExpectDataError([&] { r.ReadAttribute<std::int64_t>("u64"); }, p, "/@u64", "uint64");
  ExpectDataError([&] { r.ReadAttribute<std::int32_t>("d"); }, p, "/@d", "float64");
  ExpectDataError([&] { r.ReadStringAttribute("d"); }, p, "/@d", "expected string");
  ExpectDataError([&] { r.ReadAttribute<double>("arr"); }, p, "/@arr", "3 values, expected 1");
  ExpectDataError([&] { r.ReadStringAttribute("list"); }, p, "/@list", "3 strings");
}

// Fixed-length strings (numpy bytes_, other tools) read as well as variable-length ones.
TEST(Hdf5, ReadsFixedLengthStrings) {
  TempDir dir;
  const std::string p = dir.Path("a.h5");
  {
    h5::File f = h5::File::Create(p);
    h5::DatatypeHandle t(H5Tcopy(H5T_C_S1));
    H5Tset_size(t.get(), 8);
    H5Tset_strpad(t.get(), H5T_STR_NULLPAD);
    h5::DataspaceHandle scalar(H5Screate(H5S_SCALAR));
    h5::AttributeHandle a(
        H5Acreate2(f.root().id(), "fixed", t.get(), scalar.get(), H5P_DEFAULT, H5P_DEFAULT));
    char buf[8] = {'s', 'o', 't', 'y', 0, 0, 0, 0};
    H5Awrite(a.get(), t.get(), buf);
    const hsize_t n = 2;
    h5::DataspaceHandle two(H5Screate_simple(1, &n, nullptr));
    h5::Object d = f.root().CreateDataset("names", t.get(), std::span<const hsize_t>(&n, 1));
    char rows[16] = {'a', 'b', 0, 0, 0, 0, 0, 0, 'c', 'd', 'e', 'f', 'g', 'h', 'i', 'j'};
    d.WriteAll(t.get(), rows);
  }
  const h5::File f = h5::File::OpenRead(p);
  EXPECT_EQ(f.root().ReadStringAttribute("fixed"), "soty");
  EXPECT_EQ(f.root().ReadStrings("names"), (std::vector<std::string>{"ab", "cdefghij"}));
}

TEST(Hdf5, DatasetsAndShapes) {
  TempDir dir;
  const std::string p = dir.Path("a.h5");
  {
    h5::File f = h5::File::Create(p);
    const std::vector<double> m = {1, 2, 3, 4, 5, 6};
    f.root().WriteDataset<double>("m", m, {2, 3});
    h5::Object g = f.root().CreateGroup("g");
    const std::vector<std::int32_t> v = {7, 8};
    g.CreateGroup("h").WriteDataset<std::int32_t>("v", v, {2});
    g.WriteStrings("s", {"x", "yy"});
    f.Close();
  }
  const h5::File f = h5::File::OpenRead(p);
  const h5::Object& r = f.root();
  std::vector<hsize_t> dims;
  EXPECT_EQ(r.ReadDataset<double>("m", {2, 3}, &dims), (std::vector<double>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(dims, (std::vector<hsize_t>{2, 3}));
  EXPECT_EQ(r.ReadDataset<double>("m", {-1, 3}).size(), 6u);
  EXPECT_TRUE(r.Has("g/h/v"));
  EXPECT_FALSE(r.Has("g/x/v"));
  EXPECT_FALSE(r.Has("nothing"));
  EXPECT_EQ(r.Open("g").Open("h").ReadDataset<std::int32_t>("v", {2}),
            (std::vector<std::int32_t>{7, 8}));
  EXPECT_EQ(r.ReadDataset<std::int64_t>("g/h/v", {-1}), (std::vector<std::int64_t>{7, 8}));
  EXPECT_EQ(r.Open("g").ReadStrings("s", 2), (std::vector<std::string>{"x", "yy"}));
  ExpectDataError([&] { r.ReadDataset<double>("m", {3, -1}); }, p, "/m",
                  "wrong shape: [2, 3], expected [3, *]");
  ExpectDataError([&] { r.ReadDataset<double>("m", {6}); }, p, "/m", "wrong shape");
  ExpectDataError([&] { r.ReadDataset<std::int8_t>("g/h/v", {-1}); }, p, "/g/h/v",
                  "stored as int32, expected int8");
  ExpectDataError([&] { r.Open("g").Open("q"); }, p, "/g/q", "missing");
  ExpectDataError([&] { r.Open("g").ReadStrings("s", 3); }, p, "/g/s", "wrong shape");
}

TEST(Hdf5, ErrorsCarryHdf5Detail) {
  TempDir dir;
  const std::string p = dir.Path("a.h5");
  { h5::File::Create(p).Close(); }
  testing::Truncate(p, 0.5);
  try {
    h5::File::OpenRead(p);
    ADD_FAILURE() << "opened a truncated file";
  } catch (const DataError& e) {
    EXPECT_EQ(e.file(), p);
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  ExpectDataError([&] { h5::File::Create(dir.Path("missing/dir/a.h5")); },
                  dir.Path("missing/dir/a.h5"), "", "cannot create");
  ExpectDataError([&] { h5::File::OpenRead(dir.dir().string()); }, dir.dir().string(), "",
                  "is a folder");
}

// soty-play records games from several threads at once: each log must come out exactly as
// if written alone.
TEST(Hdf5, ParallelWritersGiveTheSameBytes) {
  TempDir dir;
  const GameLog log = testing::SampleLog(4000);
  testing::WriteLog(dir.Path("serial.h5"), log);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      testing::WriteLog(dir.Path("t" + std::to_string(t) + ".h5"), log);
      (void)ReadGameLog(dir.Path("serial.h5"));
    });
  }
  for (std::thread& t : threads) t.join();
  const std::string ref = ReadFile(dir.Path("serial.h5"));
  for (int t = 0; t < 4; ++t) {
    EXPECT_TRUE(ReadFile(dir.Path("t" + std::to_string(t) + ".h5")) == ref) << t;
  }
}

}  // namespace
}  // namespace soty::io
