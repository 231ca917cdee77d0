// Game log writing and reading speed: a 5-minute one-on-one game (18,000 frames at 60 Hz,
// 2 robots). The simulator's budget for a whole game, log included, is well under 0.1 s.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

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
  state.counters["ns_per_frame"] = benchmark::Counter(
      static_cast<double>(kFrames) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["file_kB"] = static_cast<double>(std::filesystem::file_size(path)) / 1e3;
  std::filesystem::remove(path);
}
BENCHMARK(BM_WriteGame5min)->Arg(0)->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond);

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

}  // namespace

BENCHMARK_MAIN();
