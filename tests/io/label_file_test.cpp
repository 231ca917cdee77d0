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


TEST(Labels, PathFor) {
  EXPECT_EQ(LabelsPathFor("games/g1.h5"), "games/g1.labels.h5");
  EXPECT_EQ(LabelsPathFor("/a/b.c.h5"), "/a/b.c.labels.h5");
  EXPECT_EQ(LabelsPathFor("g1"), "g1.labels.h5");
  EXPECT_EQ(LabelsPathFor("x.hdf5"), "x.hdf5.labels.h5");
  EXPECT_EQ(LabelsPathFor("d.v2/g"), "d.v2/g.labels.h5");  // a dot in a folder is no extension
  EXPECT_EQ(LabelsPathFor(".h5"), ".h5.labels.h5");         // a hidden file, not an extension
}

TEST(Labels, RoundTrip) {
  TempDir dir;
  const LabelSet l = testing::SampleLabels();
  WriteLabels(dir.Path("g.labels.h5"), l);
  EXPECT_EQ(ReadLabels(dir.Path("g.labels.h5")), l);
  EXPECT_EQ(ReadLabels(dir.Path("g.labels.h5"), l.log_uuid), l);
}

// A labels file of another set stores it (/@classes) and its values may reach its size; a
// file of the paper's set has no /@classes and reads back as the paper's.
TEST(Labels, ClassSetRoundTrip) {
  TempDir dir;
  LabelSet l = testing::SampleLabels();
  std::string why;
  l.classes = *ClassSet::Parse("guard,keeper_out,clear_wing", &why);
  l.intervals[0].cls = static_cast<LabelClass>(3);
  WriteLabels(dir.Path("g.labels.h5"), l);
  EXPECT_EQ(ReadLabels(dir.Path("g.labels.h5")), l);
  l.classes = *ClassSet::Parse("keeper_out", &why);
  ExpectDataError([&] { WriteLabels(dir.Path("h.labels.h5"), l); }, dir.Path("h.labels.h5"),
                  "/class", "class id 3");
  const LabelSet paper = testing::SampleLabels();
  WriteLabels(dir.Path("p.labels.h5"), paper);
  EXPECT_EQ(ReadLabels(dir.Path("p.labels.h5")).classes, ClassSet::Paper());
}

TEST(Labels, EmptyRoundTrip) {
  TempDir dir;
  LabelSet l = testing::SampleLabels();
  l.intervals.clear();
  l.log_num_frames = 0;
  WriteLabels(dir.Path("g.labels.h5"), l);
  EXPECT_EQ(ReadLabels(dir.Path("g.labels.h5")), l);
}

TEST(Labels, GeneratesUuidWhenEmpty) {
  TempDir dir;
  LabelSet l = testing::SampleLabels();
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
  LabelSet v1 = testing::SampleLabels();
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
  const LabelSet good = testing::SampleLabels();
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
  LabelSet l = testing::SampleLabels();
  std::swap(l.intervals[0], l.intervals[2]);
  ExpectDataError([&] { WriteLabels(p, l); }, p, "/start_frame", "sorted");
  l = testing::SampleLabels();
  l.intervals.back().end_frame = 1000;
  ExpectDataError([&] { WriteLabels(p, l); }, p, "/end_frame", "outside the log");
  l = testing::SampleLabels();
  l.intervals[0].end_frame = -1;
  ExpectDataError([&] { WriteLabels(p, l); }, p, "/end_frame");
  l = testing::SampleLabels();
  l.intervals[0].cls = static_cast<LabelClass>(7);
  ExpectDataError([&] { WriteLabels(p, l); }, p, "/class", "class id 7");
  l = testing::SampleLabels();
  l.intervals[0].edited_at = std::nan("");
  ExpectDataError([&] { WriteLabels(p, l); }, p, "/edited_at");
  l = testing::SampleLabels();
  l.log_uuid.clear();
  ExpectDataError([&] { WriteLabels(p, l); }, p, "/@log_uuid");
  EXPECT_FALSE(std::filesystem::exists(p));
}

TEST(Labels, PerFrame) {
  LabelSet l = testing::SampleLabels();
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
  LabelSet base = testing::SampleLabels();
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
    WriteLabels(path_, testing::SampleLabels());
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

}  // namespace
}  // namespace soty::io
