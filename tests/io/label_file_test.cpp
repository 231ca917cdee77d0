#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <thread>

#include "io_test_util.hpp"
#include "soty/io/labels.hpp"

namespace soty::io {
namespace {

using soty::test::ExpectDataError;
using testing::RawFile;
using soty::test::TempDir;

LabelSet SampleLabels() {
  LabelSet l;
  l.uuid = "11111111-2222-8333-8444-555555555555";
  l.log_uuid = "8e9a1b2c-0000-8000-8000-000000000001";
  l.log_num_frames = 1000;
  l.intervals = {{0, 10, LabelClass::kBlock, "ana", 1.7e9},
                 {11, 11, LabelClass::kSweepBall, "teacher", 1.7e9 + 0.25},
                 {40, 99, LabelClass::kNone, "Zoë", 1.7e9 + 3},
                 {500, 999, LabelClass::kBlock, "ana", 1.7e9 + 4}};
  return l;
}

TEST(Labels, PathFor) {
  EXPECT_EQ(LabelsPathFor("games/g1.h5"), "games/g1.labels.h5");
  EXPECT_EQ(LabelsPathFor("/a/b.c.h5"), "/a/b.c.labels.h5");
  EXPECT_EQ(LabelsPathFor("g1"), "g1.labels.h5");
  EXPECT_EQ(LabelsPathFor("x.hdf5"), "x.hdf5.labels.h5");
}

TEST(Labels, RoundTrip) {
  TempDir dir;
  const LabelSet l = SampleLabels();
  WriteLabels(dir.Path("g.labels.h5"), l);
  EXPECT_EQ(ReadLabels(dir.Path("g.labels.h5")), l);
  EXPECT_EQ(ReadLabels(dir.Path("g.labels.h5"), l.log_uuid), l);
}

TEST(Labels, EmptyRoundTrip) {
  TempDir dir;
  LabelSet l = SampleLabels();
  l.intervals.clear();
  l.log_num_frames = 0;
  WriteLabels(dir.Path("g.labels.h5"), l);
  EXPECT_EQ(ReadLabels(dir.Path("g.labels.h5")), l);
}

TEST(Labels, GeneratesUuidWhenEmpty) {
  TempDir dir;
  LabelSet l = SampleLabels();
  l.uuid.clear();
  WriteLabels(dir.Path("g.labels.h5"), l);
  const LabelSet back = ReadLabels(dir.Path("g.labels.h5"));
  EXPECT_EQ(back.uuid.size(), 36u);
  l.uuid = back.uuid;
  EXPECT_EQ(back, l);
}

TEST(Labels, KeepsPreviousVersionAsBackup) {
  TempDir dir;
  const std::string p = dir.Path("g.labels.h5");
  LabelSet v1 = SampleLabels();
  WriteLabels(p, v1);
  EXPECT_FALSE(std::filesystem::exists(p + ".bak"));
  LabelSet v2 = v1;
  v2.intervals.pop_back();
  WriteLabels(p, v2);
  EXPECT_EQ(ReadLabels(p), v2);
  EXPECT_EQ(ReadLabels(p + ".bak"), v1);
  LabelSet v3 = v2;
  v3.intervals.erase(v3.intervals.begin());
  WriteLabels(p, v3);
  EXPECT_EQ(ReadLabels(p), v3);
  EXPECT_EQ(ReadLabels(p + ".bak"), v2);
  EXPECT_FALSE(std::filesystem::exists(p + ".tmp"));
}

TEST(Labels, FailedWriteLeavesFileUntouched) {
  TempDir dir;
  const std::string p = dir.Path("g.labels.h5");
  const LabelSet good = SampleLabels();
  WriteLabels(p, good);
  LabelSet bad = good;
  bad.intervals[1].start_frame = 5;  // overlaps the first
  ExpectDataError([&] { WriteLabels(p, bad); }, p, "/start_frame", "overlaps");
  EXPECT_EQ(ReadLabels(p), good);
  EXPECT_FALSE(std::filesystem::exists(p + ".tmp"));
  // A folder that does not exist: nothing is written anywhere.
  ExpectDataError([&] { WriteLabels(dir.Path("nope/g.labels.h5"), good); },
                  dir.Path("nope/g.labels.h5"), "");
}

TEST(Labels, WriteValidates) {
  TempDir dir;
  const std::string p = dir.Path("g.labels.h5");
  LabelSet l = SampleLabels();
  std::swap(l.intervals[0], l.intervals[2]);
  ExpectDataError([&] { WriteLabels(p, l); }, p, "/start_frame", "sorted");
  l = SampleLabels();
  l.intervals.back().end_frame = 1000;
  ExpectDataError([&] { WriteLabels(p, l); }, p, "/end_frame", "outside the log");
  l = SampleLabels();
  l.intervals[0].end_frame = -1;
  ExpectDataError([&] { WriteLabels(p, l); }, p, "/end_frame");
  l = SampleLabels();
  l.intervals[0].cls = static_cast<LabelClass>(7);
  ExpectDataError([&] { WriteLabels(p, l); }, p, "/class", "class id 7");
  l = SampleLabels();
  l.intervals[0].edited_at = std::nan("");
  ExpectDataError([&] { WriteLabels(p, l); }, p, "/edited_at");
  l = SampleLabels();
  l.log_uuid.clear();
  ExpectDataError([&] { WriteLabels(p, l); }, p, "/@log_uuid");
  EXPECT_FALSE(std::filesystem::exists(p));
}

TEST(Labels, PerFrame) {
  LabelSet l = SampleLabels();
  std::vector<LabelClass> cls;
  std::vector<bool> labelled;
  LabelsPerFrame(l, 1000, &cls, &labelled);
  ASSERT_EQ(cls.size(), 1000u);
  ASSERT_EQ(labelled.size(), 1000u);
  EXPECT_EQ(cls[0], LabelClass::kBlock);
  EXPECT_EQ(cls[10], LabelClass::kBlock);
  EXPECT_EQ(cls[11], LabelClass::kSweepBall);
  EXPECT_EQ(cls[12], LabelClass::kNone);
  EXPECT_FALSE(labelled[12]);
  EXPECT_EQ(cls[40], LabelClass::kNone);
  EXPECT_TRUE(labelled[40]);  // explicit none
  EXPECT_TRUE(labelled[99]);
  EXPECT_FALSE(labelled[100]);
  EXPECT_EQ(cls[999], LabelClass::kBlock);
  // Fewer frames than the labels cover: clipped, never out of range.
  LabelsPerFrame(l, 20, &cls, &labelled);
  EXPECT_EQ(cls.size(), 20u);
  EXPECT_EQ(std::count(labelled.begin(), labelled.end(), true), 12);
  LabelsPerFrame(l, 0, &cls, nullptr);
  EXPECT_TRUE(cls.empty());
}

// A child rewrites the labels as fast as it can and is killed with SIGKILL at some moment;
// the file left behind must always be a complete, valid version.
TEST(Labels, KillDuringSavesNeverLosesTheFile) {
  TempDir dir;
  const std::string p = dir.Path("g.labels.h5");
  LabelSet base = SampleLabels();
  base.intervals.clear();
  WriteLabels(p, base);
  for (int round = 0; round < 3; ++round) {
    int ready[2];
    ASSERT_EQ(pipe(ready), 0);
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      close(ready[0]);
      LabelSet l = base;
      for (std::int64_t i = 0;; ++i) {
        l.intervals.push_back({2 * (i % 400), 2 * (i % 400), LabelClass::kBlock, "ana", 1.0});
        if (i % 400 == 399) l.intervals.clear();
        try {
          WriteLabels(p, l);
        } catch (...) {
          _exit(3);
        }
        if (i == 0 && write(ready[1], "x", 1) != 1) _exit(4);
      }
    }
    close(ready[1]);
    char byte = 0;
    ASSERT_EQ(read(ready[0], &byte, 1), 1);  // the first save is done
    close(ready[0]);
    // Then kill it at some moment of a later save (a save takes tens of ms: three fsyncs).
    std::this_thread::sleep_for(std::chrono::milliseconds(5 + 23 * round));
    ASSERT_EQ(kill(pid, SIGKILL), 0);
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFSIGNALED(status)) << "the writer stopped by itself";
    const LabelSet back = ReadLabels(p, base.log_uuid);
    EXPECT_EQ(back.log_num_frames, base.log_num_frames);
    // A backup exists, and it is a complete version too.
    ASSERT_TRUE(std::filesystem::exists(p + ".bak"));
    EXPECT_NO_THROW(ReadLabels(p + ".bak", base.log_uuid));
  }
}

// --- validation on read ----------------------------------------------------------------------

class LabelsValidation : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = dir_.Path("g.labels.h5");
    WriteLabels(path_, SampleLabels());
  }
  void ExpectReadError(const std::string& field, const std::string& fragment = "") {
    ExpectDataError([&] { ReadLabels(path_); }, path_, field, fragment);
  }
  TempDir dir_;
  std::string path_;
};

TEST_F(LabelsValidation, ForAnotherLog) {
  ExpectDataError([&] { ReadLabels(path_, "0a0a0a0a-other-log"); }, path_, "/@log_uuid",
                  "labels were made for log 8e9a1b2c-0000-8000-8000-000000000001, not "
                  "0a0a0a0a-other-log");
}

TEST_F(LabelsValidation, MissingFile) {
  ExpectDataError([&] { ReadLabels(dir_.Path("x.labels.h5")); }, dir_.Path("x.labels.h5"), "",
                  "no such file");
}

TEST_F(LabelsValidation, NotHdf5) {
  soty::test::WriteFile(path_, "class,start_frame,end_frame\nblock,0,10\n");
  ExpectReadError("", "not an HDF5 file");
}

TEST_F(LabelsValidation, Truncated) {
  testing::Truncate(path_, 0.6);
  ExpectReadError("");
}

TEST_F(LabelsValidation, WrongFormat) {
  { RawFile(path_).Object().WriteAttribute("format", "soty.gamelog"); }
  ExpectReadError("/@format", "soty.gamelog");
}

TEST_F(LabelsValidation, WrongVersion) {
  { RawFile(path_).Object().WriteAttribute<std::int32_t>("version", 0); }
  ExpectReadError("/@version", "version 0");
}

TEST_F(LabelsValidation, MissingDataset) {
  { RawFile(path_).Delete("/annotator"); }
  ExpectReadError("/annotator", "missing");
}

TEST_F(LabelsValidation, MissingAttribute) {
  { RawFile(path_).DeleteAttribute("/", "log_num_frames"); }
  ExpectReadError("/@log_num_frames", "missing");
}

TEST_F(LabelsValidation, WrongShape) {
  {
    RawFile f(path_);
    f.Delete("/end_frame");
    std::vector<std::int64_t> v = {10, 11, 99};
    f.Object().WriteDataset<std::int64_t>("end_frame", v, {3});
  }
  ExpectReadError("/end_frame", "wrong shape");
}

TEST_F(LabelsValidation, WrongType) {
  {
    RawFile f(path_);
    f.Delete("/class");
    std::vector<double> v = {2, 1, 0, 2};
    f.Object().WriteDataset<double>("class", v, {4});
  }
  ExpectReadError("/class", "wrong type");
}

TEST_F(LabelsValidation, NanEditTime) {
  {
    RawFile f(path_);
    h5::Object d = f.Object().Open("edited_at");
    std::vector<double> v = {1, 2, std::nan(""), 4};
    d.WriteAll(H5T_NATIVE_DOUBLE, v.data());
  }
  ExpectReadError("/edited_at", "not finite");
}

TEST_F(LabelsValidation, UnknownClass) {
  {
    RawFile f(path_);
    h5::Object d = f.Object().Open("class");
    std::vector<std::int8_t> v = {2, 1, 5, 2};
    d.WriteAll(H5T_NATIVE_INT8, v.data());
  }
  ExpectReadError("/class", "class id 5");
}

TEST_F(LabelsValidation, Overlapping) {
  {
    RawFile f(path_);
    h5::Object d = f.Object().Open("start_frame");
    std::vector<std::int64_t> v = {0, 11, 40, 60};
    d.WriteAll(H5T_NATIVE_INT64, v.data());
  }
  ExpectReadError("/start_frame", "overlaps");
}

TEST_F(LabelsValidation, OutsideTheLog) {
  { RawFile(path_).Object().WriteAttribute<std::int64_t>("log_num_frames", 600); }
  ExpectReadError("/end_frame", "outside the log");
}

}  // namespace
}  // namespace soty::io
