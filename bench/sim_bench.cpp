// The simulator's speed: a whole 5-minute one-on-one game (physics, referee, both ASMs and,
// where named, log writing) on one core. Counters: games_per_s and x_real_time (game seconds
// per CPU second of the benchmark's thread; of the whole process for BM_RecordTrainingGames).
// Goal: 3,000x real time (under 0.1 s a game); rSim does about 25x.
// Run: build/bin/sim_bench (or scripts/bench.sh). Results: docs/simulator.md.
//
// BM_RecordTrainingGames is `soty-record sim --games 4 --minutes 5 --seed 7` without the
// process around it: game::RecordTrainingGames with its four logs written. Goal (issue 25):
// 4,000x real time per CPU second of the whole process, log flusher thread included, so the
// case measures process CPU time; its counter x_real_time is 1,200 game seconds per CPU second.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "soty/game/match.hpp"
#include "soty/sim/world.hpp"

namespace {

namespace fs = std::filesystem;
constexpr double kGameSeconds = 300.0;

void Counters(benchmark::State& state, double game_seconds) {
  const double n = static_cast<double>(state.iterations());
  state.counters["games_per_s"] = benchmark::Counter(n, benchmark::Counter::kIsRate);
  state.counters["x_real_time"] = benchmark::Counter(n * game_seconds, benchmark::Counter::kIsRate);
}

// arg 0: substeps per frame; arg 1: 1 = write the log to a file.
void BM_Game(benchmark::State& state) {
  const int substeps = static_cast<int>(state.range(0));
  const bool write = state.range(1) != 0;
  const fs::path dir = fs::temp_directory_path() / "soty_sim_bench";
  fs::create_directories(dir);
  int goals = 0, i = 0;
  for (auto _ : state) {
    soty::game::GameConfig c =
        soty::game::TrainingGame(soty::FieldGeometry{}, 2026, i++ % 8, kGameSeconds);
    c.world.substeps = substeps;
    if (write) {
      c.record_path = (dir / "game.h5").string();
      c.overwrite = true;
    }
    const soty::game::GameResult r = soty::game::RunGame(c);
    goals += r.goals[0] + r.goals[1];
  }
  state.counters["goals_per_game"] =
      static_cast<double>(goals) / static_cast<double>(state.iterations());
  Counters(state, kGameSeconds);
  fs::remove_all(dir);
}
BENCHMARK(BM_Game)
    ->ArgNames({"substeps", "log"})
    ->Args({2, 1})
    ->Args({2, 0})
    ->Args({1, 1})
    ->Args({4, 1})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(3.0);

void BM_SoloGame(benchmark::State& state) {
  int goals = 0;
  for (auto _ : state) {
    soty::game::GameConfig c;
    c.solo = true;
    c.referee.duration = kGameSeconds;
    c.seed = static_cast<std::uint64_t>(state.iterations());
    goals += soty::game::RunGame(c).goals[0];
  }
  state.counters["goals_per_game"] =
      static_cast<double>(goals) / static_cast<double>(state.iterations());
  Counters(state, kGameSeconds);
}
BENCHMARK(BM_SoloGame)->Unit(benchmark::kMillisecond)->MinTime(3.0);

// soty-record sim --games 4 --minutes 5 --seed 7 in process (the app's defaults otherwise).
void BM_RecordTrainingGames(benchmark::State& state) {
  const fs::path dir = fs::temp_directory_path() / "soty_sim_bench_record";
  soty::game::RecordOptions o;
  o.games = 4;
  o.minutes = 5.0;
  o.seed = 7;
  o.out_dir = dir.string();
  o.overwrite = true;
  int goals = 0;
  for (auto _ : state) {
    const soty::game::RecordSummary s = soty::game::RecordTrainingGames(o);
    goals += s.goals[0] + s.goals[1];
  }
  state.counters["goals_per_run"] =
      static_cast<double>(goals) / static_cast<double>(state.iterations());
  Counters(state, o.games * o.minutes * 60.0);
  state.counters["games_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * o.games, benchmark::Counter::kIsRate);
  fs::remove_all(dir);
}
BENCHMARK(BM_RecordTrainingGames)
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond)
    ->MinTime(3.0);

// Physics and firmware only: two robots chasing the ball and a point, 5 minutes of frames.
void BM_PhysicsOnly(benchmark::State& state) {
  soty::sim::WorldDef d;
  d.substeps = static_cast<int>(state.range(0));
  for (auto _ : state) {
    soty::sim::RobotSpec a, b;
    b.team = 1;
    soty::sim::World w(d, {a, b});
    w.PlaceRobot(0, {{-0.3, 0.0}, 0.0});
    w.PlaceRobot(1, {{0.3, 0.1}, 3.0});
    w.PlaceBall({0.0, 0.0}, {0.3, 0.2});
    for (int i = 0; i < 18000; ++i) {
      soty::link::RobotCommand c;
      c.velocity_level = 7;
      c.destination = w.ball();
      w.Send(0, soty::link::Encode(d.field, c));
      c.destination = {0.4 * ((i / 60) % 3) - 0.4, 0.2};
      w.Send(1, soty::link::Encode(d.field, c));
      w.StepFrame();
    }
    benchmark::DoNotOptimize(w.ball());
  }
  Counters(state, kGameSeconds);
}
BENCHMARK(BM_PhysicsOnly)
    ->ArgName("substeps")
    ->Arg(1)
    ->Arg(2)
    ->Arg(4)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
