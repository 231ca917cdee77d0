// The bytes of game logs, pinned, so a change to how logs are written that moves a byte fails
// here. A deliberate change updates them and says so in its commit. History: the hashes of
// 3ef4525 held through the writer thread and the schema table; on 2026-12-24 the frame
// datasets' chunks went to the file by direct chunk writes (io/chunk_encoder.hpp), which keeps
// every chunk's stored bytes (tests/io/chunk_encoder_test.cpp) and the datasets, attributes and
// filters, but allocates the chunks in write order instead of the chunk cache's eviction order.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <thread>

#include "io_test_util.hpp"
#include "soty/core/hash.hpp"
#include "soty/io/gamelog.hpp"

namespace soty::io {
namespace {

using soty::test::ReadFile;
using soty::test::TempDir;
using testing::SampleLog;
using testing::WriteLog;

std::uint64_t FileHash(const std::string& path) {
  const std::string bytes = ReadFile(path);
  return Fnv1a64(std::string_view(bytes));
}

// Three a side with every optional part: /wheels, frames where objects were not observed, and
// every event kind.
GameLog TeamLog(std::int64_t n) {
  GameLog log;
  log.header.uuid = "8e9a1b2c-0000-8000-8000-00000000003a";
  log.header.field = FieldGeometry::Vss3v3();
  log.header.source = "udp";
  log.header.seed = 0;
  log.header.created_at = "2026-12-24T12:00:00Z";
  log.header.team_names = {"blue", "yellow"};
  log.header.team_sides = {Side::kPosX, Side::kNegX};
  log.header.robot_team = {0, 0, 0, 1, 1, 1};
  log.header.robot_id = {0, 1, 2, 0, 1, 2};
  log.header.notes = "pinned bytes";
  log.header.has_wheels = true;
  for (std::int64_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / 60.0;
    log.time.push_back(t);
    log.ball.push_back({0.5 * std::sin(t), 0.3 * std::cos(1.3 * t)});
    log.ball_observed.push_back(i % 97 == 5 ? 0 : 1);
    for (int r = 0; r < 6; ++r) {
      const double s = 0.1 * (r + 1);
      log.robots.push_back({{0.6 * std::cos(s * t), 0.5 * std::sin(s * t)}, WrapAngle(s * t)});
      log.action.push_back(
          static_cast<std::int8_t>((i / 40 + r) % 7 == 0 ? -1 : 1 + (i / 40 + r) % 6));
      log.wheels.push_back({10.0 * std::sin(s * t), -10.0 * std::cos(s * t)});
      log.robots_observed.push_back((i + r) % 61 == 3 ? 0 : 1);
    }
  }
  for (int kind = 0; kind <= 6; ++kind) {
    if (kind == 3) continue;
    log.events.push_back({100 * (kind + 1), static_cast<EventKind>(kind), kind % 2});
  }
  log.events.push_back({n - 1, EventKind::kEnd, -1});
  return log;
}

GameLogWriterOptions NoTimedFlush() {
  GameLogWriterOptions o;
  o.flush_interval = 0.0;
  return o;
}

struct Pinned {
  const char* name;
  std::uint64_t hash;
};

TEST(GameLogBytes, Pinned) {
  TempDir dir;
  const GameLog one = SampleLog(5000);
  const GameLog team = TeamLog(2500);
  WriteLog(dir.Path("one.h5"), one, NoTimedFlush());
  WriteLog(dir.Path("team.h5"), team, NoTimedFlush());
  // Flushed by hand and in the background: rewritten at Close into the same bytes.
  WriteLog(dir.Path("team_flushed.h5"), team, NoTimedFlush(), [](GameLogWriter& w, std::int64_t i) {
    if (i % 300 == 11) w.Flush();
  });
  GameLogWriterOptions timed;
  timed.flush_interval = 0.002;
  WriteLog(dir.Path("one_timed.h5"), one, timed, [](GameLogWriter&, std::int64_t i) {
    if (i % 700 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(4));
  });
  GameLogWriterOptions small;
  small.flush_interval = 0.0;
  small.chunk_frames = 100;
  small.deflate = 0;
  WriteLog(dir.Path("team_small.h5"), team, small);
  WriteLog(dir.Path("empty.h5"), SampleLog(0), NoTimedFlush());
  const Pinned pinned[] = {
      {"one.h5", 15277129699893664801ULL},         {"team.h5", 7706493967877603475ULL},
      {"team_flushed.h5", 7706493967877603475ULL}, {"one_timed.h5", 15277129699893664801ULL},
      {"team_small.h5", 16714086329300367665ULL},  {"empty.h5", 2740946129792802529ULL},
  };
  for (const Pinned& p : pinned) {
    EXPECT_EQ(FileHash(dir.Path(p.name)), p.hash) << p.name;
  }
}

}  // namespace
}  // namespace soty::io
