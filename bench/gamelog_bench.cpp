// Game log writing and reading speed: a 5-minute one-on-one game (18,000 frames at 60 Hz,
// 2 robots). The simulator's budget for a whole game, log included, is well under 0.1 s.
// And Append's latency while the file is being flushed (the live host's 60 Hz loop).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "soty/io/gamelog.hpp"

namespace {

constexpr std::int64_t kFrames = 18000;

std::string TempPath(const char* name) {
  return (std::filesystem::temp_directory_path() /
          ("soty-bench-" + std::to_string(::getpid()) + "-" + name))
      .string();
}

soty::io::GameLogHeader Header() {
  soty::io::GameLogHeader h;
  h.uuid = "b0b0b0b0-0000-8000-8000-000000000001";
  h.robot_team = {0, 1};
  h.robot_id = {0, 0};
  return h;
}

void WriteGame(const std::string& path, const soty::io::GameLogWriterOptions& options) {
  soty::io::GameLogWriter w(path, Header(), options);
  soty::io::FrameRecord f;
  f.robots.resize(2);
  f.action.resize(2);
  for (std::int64_t i = 0; i < kFrames; ++i) {
    const double t = static_cast<double>(i) / 60.0;
    f.time = t;
    f.ball = {0.6 * std::sin(0.7 * t), 0.4 * std::cos(0.9 * t)};
    f.robots[0] = {{-0.3 * std::cos(t), 0.3 * std::sin(1.1 * t)}, soty::WrapAngle(t)};
    f.robots[1] = {{0.3 * std::sin(t), -0.3 * std::cos(0.8 * t)}, soty::WrapAngle(-t)};
    f.action[0] = static_cast<std::int8_t>(1 + (i / 90) % 6);
    f.action[1] = static_cast<std::int8_t>(1 + (i / 70) % 6);
    w.Append(f);
    if (i % 3000 == 0) w.AddEvent({i, soty::io::EventKind::kKickoff, 0});
  }
  w.Close();
}

// Arg: gzip level.
void BM_WriteGame5min(benchmark::State& state) {
  const std::string path = TempPath("write.h5");
  soty::io::GameLogWriterOptions o;
  o.overwrite = true;
  o.deflate = static_cast<int>(state.range(0));
  for (auto _ : state) WriteGame(path, o);
  state.counters["ns_per_frame"] =
      benchmark::Counter(static_cast<double>(kFrames) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["file_kB"] = static_cast<double>(std::filesystem::file_size(path)) / 1e3;
  std::filesystem::remove(path);
}
BENCHMARK(BM_WriteGame5min)
    ->Arg(0)
    ->Arg(1)
    ->Arg(4)
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);

void BM_ReadGame5min(benchmark::State& state) {
  const std::string path = TempPath("read.h5");
  soty::io::GameLogWriterOptions o;
  o.overwrite = true;
  WriteGame(path, o);
  for (auto _ : state) {
    const soty::io::GameLog log = soty::io::ReadGameLog(path);
    benchmark::DoNotOptimize(log.time.data());
  }
  std::filesystem::remove(path);
}
BENCHMARK(BM_ReadGame5min)->Unit(benchmark::kMillisecond);

// Append's latency while background flushes happen: the live host's case (frames paced in wall
// time, the flusher writing and flushing the file meanwhile). Three a side (6 robots), gzip 1,
// a flush every 0.05 s, one frame every 200 us of wall time (12,500 frames, 2.5 s, about 50
// flushes and 12 whole chunks). Each Append is timed with steady_clock; the counters are its
// p50, p99, p99.9 and max in microseconds; idle_max_us is the longest of the same clock reads
// around nothing (the machine's own scheduling noise). Pacing sleeps (as the host's loop does), so
// run it unpinned: `build/bin/gamelog_bench --benchmark_filter=AppendLatency` (scripts/bench.sh
// pins every benchmark to one core, where the writer and the producer take turns).
void BM_AppendLatencyWhileFlushing(benchmark::State& state) {
  constexpr std::int64_t kPacedFrames = 12500;
  constexpr auto kPeriod = std::chrono::microseconds(200);
  const std::string path = TempPath("latency.h5");
  soty::io::GameLogHeader h = Header();
  h.robot_team = {0, 0, 0, 1, 1, 1};
  h.robot_id = {0, 1, 2, 0, 1, 2};
  soty::io::GameLogWriterOptions o;
  o.overwrite = true;
  o.flush_interval = 0.05;
  std::vector<double> us, idle;
  us.reserve(kPacedFrames);
  idle.reserve(kPacedFrames);
  for (auto _ : state) {
    us.clear();
    idle.clear();
    soty::io::GameLogWriter w(path, h, o);
    soty::io::FrameRecord f;
    f.robots.resize(6);
    f.action.assign(6, 1);
    f.robots_observed.assign(6, 1);
    auto next = std::chrono::steady_clock::now();
    for (std::int64_t i = 0; i < kPacedFrames; ++i) {
      const double t = static_cast<double>(i) / 60.0;
      f.time = t;
      f.ball = {0.6 * std::sin(0.7 * t), 0.4 * std::cos(0.9 * t)};
      for (int r = 0; r < 6; ++r) {
        const double s = 0.1 * (r + 1);
        f.robots[r] = {{0.5 * std::cos(s * t), 0.3 * std::sin(1.1 * s * t)},
                       soty::WrapAngle(s * t)};
      }
      const auto a = std::chrono::steady_clock::now();
      w.Append(f);
      const auto b = std::chrono::steady_clock::now();
      us.push_back(std::chrono::duration<double, std::micro>(b - a).count());
      // The same two clock reads around nothing: what the machine's scheduling alone gives.
      const auto c = std::chrono::steady_clock::now();
      const auto d = std::chrono::steady_clock::now();
      idle.push_back(std::chrono::duration<double, std::micro>(d - c).count());
      next += kPeriod;
      std::this_thread::sleep_until(next);
    }
    w.Close();
  }
  std::sort(us.begin(), us.end());
  auto at = [&](double q) {
    return us[static_cast<std::size_t>(q * static_cast<double>(us.size() - 1))];
  };
  state.counters["p50_us"] = at(0.5);
  state.counters["p99_us"] = at(0.99);
  state.counters["p999_us"] = at(0.999);
  state.counters["max_us"] = us.back();
  std::sort(idle.begin(), idle.end());
  state.counters["idle_max_us"] = idle.back();
  std::filesystem::remove(path);
}
BENCHMARK(BM_AppendLatencyWhileFlushing)
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
