// A ball or robot more than kMaxOffField outside the field: the writer and the reader refuse
// it naming the frame (and the robot) in the message, which they make only when the check
// fails (lib/src/io/gamelog.cpp, CheckOnField).
#include <gtest/gtest.h>

#include "io_test_util.hpp"
#include "soty/core/error.hpp"
#include "soty/io/gamelog.hpp"

namespace soty::io {
namespace {

using soty::test::ExpectDataError;
using soty::test::TempDir;
using testing::SampleLog;

TEST(OffField, WriterNamesTheFrameAndTheRobot) {
  TempDir dir;
  const std::string path = dir.Path("g.h5");
  GameLogWriterOptions o;
  o.flush_interval = 0.0;
  GameLogWriter w(path, SampleLog(1).header, o);
  FrameRecord f;
  f.robots.resize(2);
  f.action = {1, 2};
  w.Append(f);
  f.time = 0.1;
  f.ball = {2.0, 0.0};
  ExpectDataError([&] { w.Append(f); }, path, "/ball", "frame 1: (2.000, 0.000) m is more than");
  f.ball = {0.0, 0.0};
  f.robots[1].position = {0.0, -1.5};
  ExpectDataError([&] { w.Append(f); }, path, "/robots",
                  "frame 1, robot 1: (0.000, -1.500) m is more than 0.5 m outside");
  f.robots[1].position = {0.0, 0.5};  // within the margin: taken
  w.Append(f);
  w.Close();
  EXPECT_EQ(ReadGameLog(path).num_frames(), 2);
}

TEST(OffField, ReaderNamesTheFrameAndTheRobot) {
  GameLog bad = SampleLog(10);
  CheckGameLog(bad, "mem");
  bad.ball[3] = {-2.5, 0.1};
  ExpectDataError([&] { CheckGameLog(bad, "mem"); }, "mem", "/ball",
                  "frame 3: (-2.500, 0.100) m is more than");
  bad = SampleLog(10);
  bad.robots[2 * 4 + 1].position = {1.5, 1.5};
  ExpectDataError([&] { CheckGameLog(bad, "mem"); }, "mem", "/robots",
                  "frame 4, robot 1: (1.500, 1.500) m is more than");
}

}  // namespace
}  // namespace soty::io
