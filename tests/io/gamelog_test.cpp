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

using soty::test::ExpectDataError;
using soty::test::ReadFile;
using soty::test::TempDir;
using testing::RawFile;
using testing::SampleLog;
using testing::WriteLog;

void ExpectLogsEqual(const GameLog& a, const GameLog& b) {
  EXPECT_EQ(a.header, b.header);
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.ball, b.ball);
  EXPECT_EQ(a.robots, b.robots);
  EXPECT_EQ(a.action, b.action);
  EXPECT_EQ(a.wheels, b.wheels);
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
  TempDir dir;
  const GameLog log = SampleLog(3000);
  WriteLog(dir.Path("g.h5"), log);
  ExpectLogsEqual(ReadGameLog(dir.Path("g.h5")), log);
  EXPECT_EQ(ReadGameLogHeader(dir.Path("g.h5")), log.header);
}

// soty-play serve's logs carry /wheels: each robot's commanded wheel speeds. They round-trip,
// survive the canonical rewrite after a flush (the same bytes), and other logs have none.
TEST(GameLog, WheelsRoundTripAndStayOptional) {
  TempDir dir;
  GameLog log = SampleLog(3000);
  log.header.has_wheels = true;
  for (std::size_t i = 0; i < log.robots.size(); ++i) {
    const double x = static_cast<double>(i);
    log.wheels.push_back({std::sin(x), -12.5 + 0.001 * x});
  }
  WriteLog(dir.Path("w.h5"), log, NoTimedFlush());
  ExpectLogsEqual(ReadGameLog(dir.Path("w.h5")), log);
  EXPECT_TRUE(ReadGameLogHeader(dir.Path("w.h5")).has_wheels);
  WriteLog(dir.Path("wf.h5"), log, NoTimedFlush(), [](GameLogWriter& w, std::int64_t i) {
    if (i == 1500) w.Flush();
  });
  EXPECT_TRUE(ReadFile(dir.Path("w.h5")) == ReadFile(dir.Path("wf.h5")));
  const GameLog plain = SampleLog(100);
  WriteLog(dir.Path("p.h5"), plain);
  const GameLog back = ReadGameLog(dir.Path("p.h5"));
  EXPECT_FALSE(back.header.has_wheels);
  EXPECT_TRUE(back.wheels.empty());
  // A log in memory whose wheels do not match its header is refused, naming /wheels.
  GameLog bad = log;
  bad.wheels.pop_back();
  ExpectDataError([&] { CheckGameLog(bad, "mem"); }, "mem", "/wheels");
  bad = log;
  bad.wheels[7][1] = std::numeric_limits<double>::quiet_NaN();
  ExpectDataError([&] { CheckGameLog(bad, "mem"); }, "mem", "/wheels");
}

TEST(GameLog, RoundTripEveryHeaderField) {
  TempDir dir;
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
  TempDir dir;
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
  TempDir dir;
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
  TempDir dir;
  const GameLog log = SampleLog(0);
  WriteLog(dir.Path("g.h5"), log);
  const GameLog back = ReadGameLog(dir.Path("g.h5"));
  EXPECT_EQ(back.num_frames(), 0);
  ExpectLogsEqual(back, log);
}

TEST(GameLog, ChunkSizesDoNotChangeContent) {
  TempDir dir;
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
  TempDir dir;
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
  TempDir dir;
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
  TempDir dir;
  GameLogWriterOptions o;
  o.chunk_frames = 0;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("chunk_frames"), std::string::npos);
  EXPECT_THROW(GameLogWriter(dir.Path("g.h5"), SampleLog(1).header, o), UsageError);
  o = {};
  o.flush_interval = 2.0;
  EXPECT_FALSE(o.IsValid(&why));
  o = {};
  o.queue_frames = o.chunk_frames - 1;  // the queue must hold a whole batch
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("queue_frames"), std::string::npos);
  EXPECT_TRUE(GameLogWriterOptions{}.IsValid(&why));
}

// --- the writer thread -----------------------------------------------------------------------

// A queue of one frame, handed over frame by frame: the writer thread (an HDF5 write per frame)
// falls behind the caller, and the queue never holds more than its bound; the log is whole.
TEST(GameLogWriterThread, QueueStaysBoundedAndLosesNothing) {
  TempDir dir;
  const GameLog log = SampleLog(400);
  GameLogWriterOptions o = NoTimedFlush();
  o.chunk_frames = 1;
  o.queue_frames = 1;
  GameLogWriterStats stats;
  {
    GameLogWriter w(dir.Path("g.h5"), log.header, o);
    const std::size_t k = log.header.robot_team.size();
    FrameRecord fr;
    fr.robots.resize(k);
    fr.action.resize(k);
    std::size_t next_event = 0;
    for (std::int64_t i = 0; i < log.num_frames(); ++i) {
      const auto u = static_cast<std::size_t>(i);
      fr.time = log.time[u];
      fr.ball = log.ball[u];
      for (std::size_t r = 0; r < k; ++r) {
        fr.robots[r] = log.robots[u * k + r];
        fr.action[r] = log.action[u * k + r];
      }
      w.Append(fr);
      while (next_event < log.events.size() && log.events[next_event].frame <= i)
        w.AddEvent(log.events[next_event++]);
      stats = w.stats();
      ASSERT_LE(stats.max_queued_frames, 1);
    }
    w.Close();
    stats = w.stats();
  }
  EXPECT_EQ(stats.flushes, 0);
  EXPECT_GE(stats.max_queued_frames, 1);
  EXPECT_EQ(stats.queue_waits > 0, stats.queue_wait_seconds > 0.0);
  ExpectLogsEqual(ReadGameLog(dir.Path("g.h5")), log);
  // The same bytes as a writer with the default queue.
  WriteLog(dir.Path("default.h5"), log, [] {
    GameLogWriterOptions d = NoTimedFlush();
    d.chunk_frames = 1;
    return d;
  }());
  EXPECT_TRUE(ReadFile(dir.Path("g.h5")) == ReadFile(dir.Path("default.h5")));
}

// Flush() returns once the writer thread has flushed; with nothing new it does nothing.
TEST(GameLogWriterThread, FlushWaitsForTheWriterAndCountsOnlyRealFlushes) {
  TempDir dir;
  const GameLog log = SampleLog(300);
  GameLogWriter w(dir.Path("g.h5"), log.header, NoTimedFlush());
  FrameRecord fr;
  fr.robots.resize(2);
  fr.action.resize(2);
  for (std::int64_t i = 0; i < 300; ++i) {
    const auto u = static_cast<std::size_t>(i);
    fr.time = log.time[u];
    fr.ball = log.ball[u];
    for (std::size_t r = 0; r < 2; ++r) {
      fr.robots[r] = log.robots[u * 2 + r];
      fr.action[r] = log.action[u * 2 + r];
    }
    w.Append(fr);
  }
  EXPECT_EQ(w.stats().flushes, 0);
  w.Flush();
  EXPECT_EQ(w.stats().flushes, 1);
  // Flushed: a copy of the file now holds all 300 frames.
  std::filesystem::copy_file(dir.Path("g.h5"), dir.Path("copy.h5"));
  EXPECT_EQ(ReadGameLog(dir.Path("copy.h5")).num_frames(), 300);
  w.Flush();  // nothing new
  EXPECT_EQ(w.stats().flushes, 1);
  for (const Event& e : log.events) w.AddEvent(e);
  w.Close();
  ExpectLogsEqual(ReadGameLog(dir.Path("g.h5")), log);
}

TEST(GameLog, WriterRejectsBadHeader) {
  TempDir dir;
  GameLogHeader h = SampleLog(1).header;
  h.robot_id = {0, 0, 1};
  ExpectDataError([&] { GameLogWriter w(dir.Path("g.h5"), h); }, dir.Path("g.h5"), "/robot_id");
  h = SampleLog(1).header;
  h.frame_period = 0.0;
  ExpectDataError([&] { GameLogWriter w(dir.Path("g.h5"), h); }, dir.Path("g.h5"),
                  "/@frame_period");
  h = SampleLog(1).header;
  h.team_sides = {Side::kNegX, Side::kNegX};
  ExpectDataError([&] { GameLogWriter w(dir.Path("g.h5"), h); }, dir.Path("g.h5"), "/@team_sides");
  EXPECT_FALSE(std::filesystem::exists(dir.Path("g.h5")));
}

TEST(GameLog, WriterRejectsBadFrames) {
  TempDir dir;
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
  f.action[0] = 10;  // past the defence moves (7-9)
  ExpectDataError([&] { w.Append(f); }, dir.Path("g.h5"), "/action", "robot 0");
  f.action[0] = 6;
  w.Append(f);
  ExpectDataError([&] { w.AddEvent({5, EventKind::kGoal, 0}); }, dir.Path("g.h5"), "/events");
  w.AddEvent({1, EventKind::kGoal, 0});
  ExpectDataError(
      [&] {
        w.AddEvent({0, EventKind::kGoal, 0});
      },
      dir.Path("g.h5"), "/events", "order");
  ExpectDataError(
      [&] {
        w.AddEvent({1, EventKind::kGoal, 4});
      },
      dir.Path("g.h5"), "/events", "team");
  w.Close();
  const GameLog back = ReadGameLog(dir.Path("g.h5"));
  EXPECT_EQ(back.num_frames(), 2);
  ASSERT_EQ(back.events.size(), 1u);
  EXPECT_EQ(back.events[0].kind, EventKind::kGoal);
}

TEST(GameLog, EventBeyondLastFrameFailsAtClose) {
  TempDir dir;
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
  TempDir dir;
  const GameLog log = SampleLog(5000);
  WriteLog(dir.Path("a.h5"), log);
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));  // a different second
  WriteLog(dir.Path("b.h5"), log);
  const std::string a = ReadFile(dir.Path("a.h5"));
  EXPECT_GT(a.size(), 1000u);
  EXPECT_TRUE(a == ReadFile(dir.Path("b.h5")));
}

// Another (forked) process, with its own copy of the heap, writes the same bytes.
TEST(GameLogDeterminism, SameBytesInAnotherProcess) {
  TempDir dir;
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
  EXPECT_TRUE(ReadFile(dir.Path("child.h5")) == ReadFile(dir.Path("parent.h5")));
}

TEST(GameLogDeterminism, DifferentContentDifferentBytes) {
  TempDir dir;
  GameLog log = SampleLog(500);
  WriteLog(dir.Path("a.h5"), log);
  log.robots[250].heading += 1e-12;
  WriteLog(dir.Path("b.h5"), log);
  EXPECT_FALSE(ReadFile(dir.Path("a.h5")) == ReadFile(dir.Path("b.h5")));
}

TEST(GameLogDeterminism, ExplicitFlushesAtDifferentMomentsSameBytes) {
  TempDir dir;
  const GameLog log = SampleLog(5000);
  WriteLog(dir.Path("none.h5"), log, NoTimedFlush());
  WriteLog(dir.Path("f1.h5"), log, NoTimedFlush(), [](GameLogWriter& w, std::int64_t i) {
    if (i == 100 || i == 1500 || i == 4999) w.Flush();
  });
  WriteLog(dir.Path("f2.h5"), log, NoTimedFlush(), [](GameLogWriter& w, std::int64_t i) {
    if (i % 333 == 7 || i == 2048) w.Flush();
  });
  const std::string ref = ReadFile(dir.Path("none.h5"));
  EXPECT_TRUE(ref == ReadFile(dir.Path("f1.h5")));
  EXPECT_TRUE(ref == ReadFile(dir.Path("f2.h5")));
  EXPECT_FALSE(std::filesystem::exists(dir.Path("f1.h5.canonical.tmp")));
}

TEST(GameLogDeterminism, BackgroundFlushesSameBytes) {
  TempDir dir;
  const GameLog log = SampleLog(3000);
  WriteLog(dir.Path("none.h5"), log, NoTimedFlush());
  GameLogWriterOptions o;
  o.flush_interval = 0.002;
  WriteLog(dir.Path("timed.h5"), log, o, [](GameLogWriter&, std::int64_t i) {
    if (i % 400 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  });
  EXPECT_TRUE(ReadFile(dir.Path("none.h5")) == ReadFile(dir.Path("timed.h5")));
}

// --- crash safety ----------------------------------------------------------------------------

TEST(GameLogCrash, CopyAfterFlushIsReadable) {
  TempDir dir;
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
  TempDir dir;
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
  TempDir dir;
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
  TempDir dir;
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

// Validation on read: tests/io/corruption_test.cpp.

}  // namespace
}  // namespace soty::io
