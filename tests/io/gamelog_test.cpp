#include "soty/io/gamelog.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <thread>

#include "io_test_util.hpp"
#include "soty/core/error.hpp"

namespace soty::io {
namespace {

using testing::ExpectDataError;
using testing::RawFile;
using testing::ReadBytes;
using testing::SampleLog;
using testing::ScratchDir;
using testing::WriteLog;

void ExpectLogsEqual(const GameLog& a, const GameLog& b) {
  EXPECT_EQ(a.header, b.header);
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.ball, b.ball);
  EXPECT_EQ(a.robots, b.robots);
  EXPECT_EQ(a.action, b.action);
  EXPECT_EQ(a.events, b.events);
}

// The first n frames of `log` and the events inside them.
GameLog Prefix(const GameLog& log, std::int64_t n) {
  GameLog p = log;
  const auto u = static_cast<std::size_t>(n);
  const std::size_t k = log.header.robot_team.size();
  p.time.resize(u);
  p.ball.resize(u);
  p.robots.resize(u * k);
  p.action.resize(u * k);
  std::erase_if(p.events, [n](const Event& e) { return e.frame >= n; });
  return p;
}

GameLogWriterOptions NoTimedFlush() {
  GameLogWriterOptions o;
  o.flush_interval = 0.0;
  return o;
}

TEST(GameLog, RoundTrip) {
  ScratchDir dir;
  const GameLog log = SampleLog(3000);
  WriteLog(dir.Path("g.h5"), log);
  ExpectLogsEqual(ReadGameLog(dir.Path("g.h5")), log);
  EXPECT_EQ(ReadGameLogHeader(dir.Path("g.h5")), log.header);
}

TEST(GameLog, RoundTripEveryHeaderField) {
  ScratchDir dir;
  GameLog log = SampleLog(100);
  log.header.field = FieldGeometry::Vss3v3();
  log.header.frame_period = 1.0 / 30.0;
  log.header.source = "video";
  log.header.seed = std::numeric_limits<std::uint64_t>::max();
  log.header.team_names = {"Blue team", "Yellow (ünïcode)"};
  log.header.team_sides = {Side::kPosX, Side::kNegX};
  log.header.created_at = "2026-12-14T19:00:00Z";
  log.header.robot_team = {1, 0};
  log.header.robot_id = {3, 5};
  log.header.notes = "line one\nline two";
  WriteLog(dir.Path("g.h5"), log);
  const GameLog back = ReadGameLog(dir.Path("g.h5"));
  ExpectLogsEqual(back, log);
  EXPECT_EQ(back.RobotIndex(0, 5), 1);
  EXPECT_EQ(back.RobotIndex(1, 3), 0);
  EXPECT_EQ(back.RobotIndex(1, 5), -1);
}

TEST(GameLog, ObservedFlagsRoundTrip) {
  ScratchDir dir;
  GameLog log = SampleLog(2500);
  log.ball_observed.assign(2500, 1);
  log.robots_observed.assign(5000, 1);
  log.ball_observed[7] = 0;
  log.robots_observed[2 * 2000 + 1] = 0;
  // Flushed mid-way, so the canonical rewrite at Close must carry the flags too.
  WriteLog(dir.Path("g.h5"), log, NoTimedFlush(), [](GameLogWriter& w, std::int64_t i) {
    if (i == 1500) w.Flush();
  });
  const GameLog back = ReadGameLog(dir.Path("g.h5"));
  EXPECT_EQ(back.ball_observed, log.ball_observed);
  EXPECT_EQ(back.robots_observed, log.robots_observed);
  EXPECT_FALSE(back.BallObserved(7));
  EXPECT_TRUE(back.BallObserved(8));
  EXPECT_FALSE(back.RobotObserved(2000, 1));
  EXPECT_TRUE(back.RobotObserved(2000, 0));
  EXPECT_FALSE(back.FrameObserved(2000));
  EXPECT_TRUE(back.FrameObserved(2001));
}

TEST(GameLog, Version1LogsReadAsAllObserved) {
  ScratchDir dir;
  const GameLog log = SampleLog(300);
  WriteLog(dir.Path("g.h5"), log);
  {  // what a version-1 writer made: no observed datasets
    RawFile f(dir.Path("g.h5"));
    f.Delete("/ball_observed");
    f.Delete("/robots_observed");
    f.Object().WriteAttribute<std::int32_t>("version", 1);
  }
  const GameLog back = ReadGameLog(dir.Path("g.h5"));
  ExpectLogsEqual(back, log);
  EXPECT_TRUE(back.ball_observed.empty());
  for (std::int64_t i = 0; i < back.num_frames(); ++i) EXPECT_TRUE(back.FrameObserved(i));
}

TEST(GameLog, EmptyLogRoundTrip) {
  ScratchDir dir;
  const GameLog log = SampleLog(0);
  WriteLog(dir.Path("g.h5"), log);
  const GameLog back = ReadGameLog(dir.Path("g.h5"));
  EXPECT_EQ(back.num_frames(), 0);
  ExpectLogsEqual(back, log);
}

TEST(GameLog, ChunkSizesDoNotChangeContent) {
  ScratchDir dir;
  const GameLog log = SampleLog(1000);
  for (int chunk : {1, 7, 1000, 4096}) {
    GameLogWriterOptions o;
    o.chunk_frames = chunk;
    o.deflate = chunk % 2 ? 9 : 0;
    const std::string p = dir.Path("g" + std::to_string(chunk) + ".h5");
    WriteLog(p, log, o);
    ExpectLogsEqual(ReadGameLog(p), log);
  }
}

TEST(GameLog, GeneratesUuidWhenEmpty) {
  ScratchDir dir;
  GameLog log = SampleLog(10);
  log.header.uuid.clear();
  std::string uuid;
  {
    GameLogWriter w(dir.Path("a.h5"), log.header);
    uuid = w.uuid();
  }
  EXPECT_EQ(uuid.size(), 36u);
  EXPECT_EQ(ReadGameLogHeader(dir.Path("a.h5")).uuid, uuid);
  GameLogWriter w2(dir.Path("b.h5"), log.header);
  EXPECT_NE(w2.uuid(), uuid);
}

TEST(GameLog, RefusesToOverwriteUnlessAsked) {
  ScratchDir dir;
  const GameLog log = SampleLog(10);
  WriteLog(dir.Path("g.h5"), log);
  ExpectDataError([&] { GameLogWriter w(dir.Path("g.h5"), log.header); }, dir.Path("g.h5"), "",
                  "exists");
  GameLog other = SampleLog(20, 9);
  GameLogWriterOptions o;
  o.overwrite = true;
  WriteLog(dir.Path("g.h5"), other, o);
  ExpectLogsEqual(ReadGameLog(dir.Path("g.h5")), other);
}

TEST(GameLog, BadOptionsAreUsageErrors) {
  ScratchDir dir;
  GameLogWriterOptions o;
  o.chunk_frames = 0;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("chunk_frames"), std::string::npos);
  EXPECT_THROW(GameLogWriter(dir.Path("g.h5"), SampleLog(1).header, o), UsageError);
  o = {};
  o.flush_interval = 2.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_TRUE(GameLogWriterOptions{}.IsValid(&why));
}

TEST(GameLog, WriterRejectsBadHeader) {
  ScratchDir dir;
  GameLogHeader h = SampleLog(1).header;
  h.robot_id = {0, 0, 1};
  ExpectDataError([&] { GameLogWriter w(dir.Path("g.h5"), h); }, dir.Path("g.h5"), "/robot_id");
  h = SampleLog(1).header;
  h.frame_period = 0.0;
  ExpectDataError([&] { GameLogWriter w(dir.Path("g.h5"), h); }, dir.Path("g.h5"),
                  "/@frame_period");
  h = SampleLog(1).header;
  h.team_sides = {Side::kNegX, Side::kNegX};
  ExpectDataError([&] { GameLogWriter w(dir.Path("g.h5"), h); }, dir.Path("g.h5"),
                  "/@team_sides");
  EXPECT_FALSE(std::filesystem::exists(dir.Path("g.h5")));
}

TEST(GameLog, WriterRejectsBadFrames) {
  ScratchDir dir;
  GameLogWriter w(dir.Path("g.h5"), SampleLog(1).header, NoTimedFlush());
  FrameRecord f;
  f.time = 0.0;
  f.robots.resize(2);
  f.action = {1, 2};
  w.Append(f);
  f.time = 0.0;  // not after the previous frame
  ExpectDataError([&] { w.Append(f); }, dir.Path("g.h5"), "/time", "frame 1");
  f.time = 0.1;
  f.ball.x = std::nan("");
  ExpectDataError([&] { w.Append(f); }, dir.Path("g.h5"), "/ball", "frame 1");
  f.ball.x = 0.0;
  f.robots[1].heading = std::numeric_limits<double>::infinity();
  ExpectDataError([&] { w.Append(f); }, dir.Path("g.h5"), "/robots", "robot 1");
  f.robots[1].heading = 0.0;
  f.action[0] = 9;
  ExpectDataError([&] { w.Append(f); }, dir.Path("g.h5"), "/action", "robot 0");
  f.action[0] = 6;
  w.Append(f);
  ExpectDataError([&] { w.AddEvent({5, EventKind::kGoal, 0}); }, dir.Path("g.h5"), "/events");
  w.AddEvent({1, EventKind::kGoal, 0});
  ExpectDataError([&] { w.AddEvent({0, EventKind::kGoal, 0}); }, dir.Path("g.h5"), "/events",
                  "order");
  ExpectDataError([&] { w.AddEvent({1, EventKind::kGoal, 4}); }, dir.Path("g.h5"), "/events",
                  "team");
  w.Close();
  const GameLog back = ReadGameLog(dir.Path("g.h5"));
  EXPECT_EQ(back.num_frames(), 2);
  ASSERT_EQ(back.events.size(), 1u);
  EXPECT_EQ(back.events[0].kind, EventKind::kGoal);
}

TEST(GameLog, EventBeyondLastFrameFailsAtClose) {
  ScratchDir dir;
  GameLogWriter w(dir.Path("g.h5"), SampleLog(1).header, NoTimedFlush());
  FrameRecord f;
  f.robots.resize(2);
  f.action = {1, 2};
  w.Append(f);
  w.AddEvent({1, EventKind::kEnd, -1});  // the frame about to come, which never does
  ExpectDataError([&] { w.Close(); }, dir.Path("g.h5"), "/events", "beyond");
}

// --- determinism -----------------------------------------------------------------------------

TEST(GameLogDeterminism, SameContentSameBytes) {
  ScratchDir dir;
  const GameLog log = SampleLog(5000);
  WriteLog(dir.Path("a.h5"), log);
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));  // a different second
  WriteLog(dir.Path("b.h5"), log);
  const std::string a = ReadBytes(dir.Path("a.h5"));
  EXPECT_GT(a.size(), 1000u);
  EXPECT_TRUE(a == ReadBytes(dir.Path("b.h5")));
}

// Another (forked) process, with its own copy of the heap, writes the same bytes.
TEST(GameLogDeterminism, SameBytesInAnotherProcess) {
  ScratchDir dir;
  const GameLog log = SampleLog(2500);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    try {
      WriteLog(dir.Path("child.h5"), log);
    } catch (...) {
      _exit(2);
    }
    _exit(0);
  }
  WriteLog(dir.Path("parent.h5"), log);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);
  EXPECT_TRUE(ReadBytes(dir.Path("child.h5")) == ReadBytes(dir.Path("parent.h5")));
}

TEST(GameLogDeterminism, DifferentContentDifferentBytes) {
  ScratchDir dir;
  GameLog log = SampleLog(500);
  WriteLog(dir.Path("a.h5"), log);
  log.robots[250].heading += 1e-12;
  WriteLog(dir.Path("b.h5"), log);
  EXPECT_FALSE(ReadBytes(dir.Path("a.h5")) == ReadBytes(dir.Path("b.h5")));
}

TEST(GameLogDeterminism, ExplicitFlushesAtDifferentMomentsSameBytes) {
  ScratchDir dir;
  const GameLog log = SampleLog(5000);
  WriteLog(dir.Path("none.h5"), log, NoTimedFlush());
  WriteLog(dir.Path("f1.h5"), log, NoTimedFlush(), [](GameLogWriter& w, std::int64_t i) {
    if (i == 100 || i == 1500 || i == 4999) w.Flush();
  });
  WriteLog(dir.Path("f2.h5"), log, NoTimedFlush(), [](GameLogWriter& w, std::int64_t i) {
    if (i % 333 == 7 || i == 2048) w.Flush();
  });
  const std::string ref = ReadBytes(dir.Path("none.h5"));
  EXPECT_TRUE(ref == ReadBytes(dir.Path("f1.h5")));
  EXPECT_TRUE(ref == ReadBytes(dir.Path("f2.h5")));
  EXPECT_FALSE(std::filesystem::exists(dir.Path("f1.h5.canonical.tmp")));
}

TEST(GameLogDeterminism, BackgroundFlushesSameBytes) {
  ScratchDir dir;
  const GameLog log = SampleLog(3000);
  WriteLog(dir.Path("none.h5"), log, NoTimedFlush());
  GameLogWriterOptions o;
  o.flush_interval = 0.002;
  WriteLog(dir.Path("timed.h5"), log, o, [](GameLogWriter&, std::int64_t i) {
    if (i % 400 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  });
  EXPECT_TRUE(ReadBytes(dir.Path("none.h5")) == ReadBytes(dir.Path("timed.h5")));
}

// --- crash safety ----------------------------------------------------------------------------

TEST(GameLogCrash, CopyAfterFlushIsReadable) {
  ScratchDir dir;
  const GameLog log = SampleLog(2500);
  WriteLog(dir.Path("g.h5"), log, NoTimedFlush(), [&](GameLogWriter& w, std::int64_t i) {
    if (i == 1500 || i == 2100) {
      w.Flush();
      // The bytes on disk right now are what a crash would leave.
      const std::string copy = dir.Path("copy" + std::to_string(i) + ".h5");
      std::filesystem::copy_file(dir.Path("g.h5"), copy);
      ExpectLogsEqual(ReadGameLog(copy), Prefix(log, i));
    }
  });
}

// A child process writes, flushes and dies without closing; the parent reads what is left.
TEST(GameLogCrash, KilledWriterLeavesFlushedFrames) {
  ScratchDir dir;
  const GameLog log = SampleLog(3000);
  const std::string path = dir.Path("g.h5");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    bool ok = true;
    try {
      WriteLog(path, log, NoTimedFlush(), [](GameLogWriter& w, std::int64_t i) {
        if (i == 1800) w.Flush();
        if (i == 2500) _exit(0);  // crash: no Close, no destructors
      });
    } catch (...) {
      ok = false;
    }
    _exit(ok ? 1 : 2);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);
  const GameLog back = ReadGameLog(path);
  // Frames up to the flush are there; later chunk writes may have reached the disk too.
  ASSERT_GE(back.num_frames(), 1800);
  ASSERT_LE(back.num_frames(), 2500);
  ExpectLogsEqual(back, Prefix(log, back.num_frames()));
}

TEST(GameLogCrash, BackgroundFlushBoundsTheLoss) {
  ScratchDir dir;
  const GameLog log = SampleLog(600);
  const std::string path = dir.Path("g.h5");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    GameLogWriterOptions o;
    o.flush_interval = 0.05;
    try {
      WriteLog(path, log, o, [](GameLogWriter&, std::int64_t i) {
        if (i == 300) {
          // 300 frames appended, then the recorder stalls for 0.3 s and dies.
          std::this_thread::sleep_for(std::chrono::milliseconds(300));
          _exit(0);
        }
      });
    } catch (...) {
      _exit(2);
    }
    _exit(1);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);
  const GameLog back = ReadGameLog(path);
  EXPECT_EQ(back.num_frames(), 300);
  ExpectLogsEqual(back, Prefix(log, 300));
}

// A viewer reads the log while the recorder, another process, is still writing it (SWMR).
TEST(GameLogCrash, ReadableWhileBeingWritten) {
  ScratchDir dir;
  const GameLog log = SampleLog(3000);
  const std::string path = dir.Path("g.h5");
  int to_parent[2], to_child[2];
  ASSERT_EQ(pipe(to_parent), 0);
  ASSERT_EQ(pipe(to_child), 0);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    close(to_parent[0]);
    close(to_child[1]);
    try {
      WriteLog(path, log, NoTimedFlush(), [&](GameLogWriter& w, std::int64_t i) {
        if (i == 1200) {
          w.Flush();
          char c = 'f';
          if (write(to_parent[1], &c, 1) != 1 || read(to_child[0], &c, 1) != 1) _exit(3);
        }
      });
    } catch (...) {
      _exit(2);
    }
    _exit(0);
  }
  close(to_parent[1]);
  close(to_child[0]);
  char c = 0;
  ASSERT_EQ(read(to_parent[0], &c, 1), 1);
  GameLog mid;
  EXPECT_NO_THROW(mid = ReadGameLog(path));
  EXPECT_EQ(ReadGameLogHeader(path), log.header);
  ASSERT_EQ(write(to_child[1], &c, 1), 1);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(mid.num_frames(), 1200);
  ExpectLogsEqual(mid, Prefix(log, 1200));
  ExpectLogsEqual(ReadGameLog(path), log);
}

// --- validation on read ----------------------------------------------------------------------

class GameLogValidation : public ::testing::Test {
 protected:
  void SetUp() override {
    log_ = SampleLog(200);
    path_ = dir_.Path("g.h5");
    WriteLog(path_, log_);
  }
  void ExpectReadError(const std::string& field, const std::string& fragment = "") {
    ExpectDataError([&] { ReadGameLog(path_); }, path_, field, fragment);
  }
  ScratchDir dir_;
  GameLog log_;
  std::string path_;
};

TEST_F(GameLogValidation, MissingFile) {
  ExpectDataError([&] { ReadGameLog(dir_.Path("nope.h5")); }, dir_.Path("nope.h5"), "",
                  "no such file");
  ExpectDataError([&] { ReadGameLogHeader(dir_.Path("nope.h5")); }, dir_.Path("nope.h5"), "",
                  "no such file");
}

TEST_F(GameLogValidation, NotHdf5) {
  testing::WriteBytes(path_, "time,ball_x,ball_y\n0,0,0\n");
  ExpectReadError("", "not an HDF5 file");
}

TEST_F(GameLogValidation, EmptyFile) {
  testing::WriteBytes(path_, "");
  ExpectReadError("", "not an HDF5 file");
}

TEST_F(GameLogValidation, Truncated) {
  for (double fraction : {0.9, 0.5, 0.1}) {
    WriteLog(path_, log_, {.overwrite = true});
    testing::Truncate(path_, fraction);
    ExpectReadError("", "");
  }
}

TEST_F(GameLogValidation, WrongFormat) {
  { RawFile(path_).Object().WriteAttribute("format", "soty.dataset"); }
  ExpectReadError("/@format", "soty.dataset");
}

TEST_F(GameLogValidation, MissingFormat) {
  { RawFile(path_).DeleteAttribute("/", "format"); }
  ExpectReadError("/@format", "missing");
}

TEST_F(GameLogValidation, WrongVersion) {
  { RawFile(path_).Object().WriteAttribute<std::int32_t>("version", 3); }
  ExpectReadError("/@version", "version 3");
}

TEST_F(GameLogValidation, MissingObservedFlags) {
  { RawFile(path_).Delete("/robots_observed"); }
  ExpectReadError("/robots_observed", "missing");
}

TEST_F(GameLogValidation, ObservedFlagNotZeroOrOne) {
  {
    RawFile f(path_);
    f.Delete("/ball_observed");
    const std::vector<std::uint8_t> bad(200, 2);
    f.Object().WriteDataset<std::uint8_t>("ball_observed", bad, {200});
  }
  ExpectReadError("/ball_observed", "expected 0 or 1");
}

TEST_F(GameLogValidation, MissingAttribute) {
  { RawFile(path_).DeleteAttribute("/", "frame_period"); }
  ExpectReadError("/@frame_period", "missing");
}

TEST_F(GameLogValidation, AttributeOfWrongType) {
  { RawFile(path_).Object().WriteAttribute("frame_period", "fast"); }
  ExpectReadError("/@frame_period", "wrong type");
}

TEST_F(GameLogValidation, NonFiniteAttribute) {
  { RawFile(path_).Object().WriteAttribute("field_length", std::nan("")); }
  ExpectReadError("/@field_length", "not finite");
}

TEST_F(GameLogValidation, MissingDataset) {
  { RawFile(path_).Delete("/ball"); }
  ExpectReadError("/ball", "missing");
}

TEST_F(GameLogValidation, WrongShape) {
  {
    RawFile f(path_);
    f.Delete("/ball");
    std::vector<double> v(200 * 3, 0.0);
    f.Object().WriteDataset<double>("ball", v, {200, 3});
  }
  ExpectReadError("/ball", "wrong shape");
}

TEST_F(GameLogValidation, TooFewFrames) {
  {
    RawFile f(path_);
    f.Delete("/robots");
    std::vector<double> v(150 * 2 * 3, 0.0);
    f.Object().WriteDataset<double>("robots", v, {150, 2, 3});
  }
  ExpectReadError("/robots", "150 frames");
}

TEST_F(GameLogValidation, WrongType) {
  {
    RawFile f(path_);
    f.Delete("/action");
    std::vector<double> v(200 * 2, 1.0);
    f.Object().WriteDataset<double>("action", v, {200, 2});
  }
  ExpectReadError("/action", "wrong type");
}

TEST_F(GameLogValidation, NanValue) {
  {
    RawFile f(path_);
    h5::Object d = f.Object().Open("robots");
    std::vector<double> v(200 * 2 * 3);
    d.ReadAll(H5T_NATIVE_DOUBLE, v.data());
    v[3 * 57 + 2] = std::nan("");
    d.WriteAll(H5T_NATIVE_DOUBLE, v.data());
  }
  ExpectReadError("/robots", "not finite");
}

TEST_F(GameLogValidation, InfiniteTime) {
  {
    RawFile f(path_);
    h5::Object d = f.Object().Open("time");
    std::vector<double> v(200);
    d.ReadAll(H5T_NATIVE_DOUBLE, v.data());
    v[10] = std::numeric_limits<double>::infinity();
    d.WriteAll(H5T_NATIVE_DOUBLE, v.data());
  }
  ExpectReadError("/time", "not finite");
}

TEST_F(GameLogValidation, TimeGoingBackwards) {
  {
    RawFile f(path_);
    h5::Object d = f.Object().Open("time");
    std::vector<double> v(200);
    d.ReadAll(H5T_NATIVE_DOUBLE, v.data());
    v[10] = v[9];
    d.WriteAll(H5T_NATIVE_DOUBLE, v.data());
  }
  ExpectReadError("/time", "frame 10");
}

TEST_F(GameLogValidation, BadAction) {
  {
    RawFile f(path_);
    h5::Object d = f.Object().Open("action");
    std::vector<std::int8_t> v(200 * 2);
    d.ReadAll(H5T_NATIVE_INT8, v.data());
    v[2 * 33 + 1] = 0;
    d.WriteAll(H5T_NATIVE_INT8, v.data());
  }
  ExpectReadError("/action", "frame 33");
}

TEST_F(GameLogValidation, EventOutsideLog) {
  {
    RawFile f(path_);
    f.Delete("/events");
    struct Row {
      std::int64_t frame;
      std::int32_t kind, team;
    } rows[1] = {{500, 1, 0}};
    h5::DatatypeHandle t(H5Tcreate(H5T_COMPOUND, sizeof(Row)));
    H5Tinsert(t.get(), "frame", offsetof(Row, frame), H5T_NATIVE_INT64);
    H5Tinsert(t.get(), "kind", offsetof(Row, kind), H5T_NATIVE_INT32);
    H5Tinsert(t.get(), "team", offsetof(Row, team), H5T_NATIVE_INT32);
    const hsize_t dims[1] = {1};
    h5::Object d = f.Object().CreateDataset("events", t.get(), dims);
    d.WriteAll(t.get(), rows);
  }
  ExpectReadError("/events", "frame 500");
}

TEST_F(GameLogValidation, EventsNotCompound) {
  {
    RawFile f(path_);
    f.Delete("/events");
    std::vector<std::int64_t> v = {1, 2, 3};
    f.Object().WriteDataset<std::int64_t>("events", v, {3});
  }
  ExpectReadError("/events", "compound");
}

TEST_F(GameLogValidation, RobotTableInconsistent) {
  {
    RawFile f(path_);
    f.Delete("/robot_id");
    std::vector<std::int32_t> v = {0, 0, 1};
    f.Object().WriteDataset<std::int32_t>("robot_id", v, {3});
  }
  ExpectReadError("/robot_id", "");
  ExpectDataError([&] { ReadGameLogHeader(path_); }, path_, "/robot_id");
}

TEST_F(GameLogValidation, UnknownSource) {
  { RawFile(path_).Object().WriteAttribute("source", "camera"); }
  ExpectReadError("/@source", "camera");
}

}  // namespace
}  // namespace soty::io
