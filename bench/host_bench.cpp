// The match host's per-frame work, receive to send, without the sockets: decode a FIRASim
// Environment, R's ASM with the shipped model, the host-side firmware, the 3-byte command,
// the Commands datagram encoded. Run: build/bin/host_bench (docs/host.md gives figures).
#include <benchmark/benchmark.h>

#include <cmath>

#include "soty/game/tournament.hpp"
#include "soty/host/host.hpp"
#include "soty/host/serial.hpp"
#include "soty/net/firasim.hpp"

namespace {

// A minute of a one-on-one scene at 60 Hz: R, O and the ball moving; step 16 ms a frame.
std::vector<std::vector<std::uint8_t>> Frames() {
  std::vector<std::vector<std::uint8_t>> out;
  for (int i = 0; i < 3600; ++i) {
    const double t = i / 60.0;
    soty::net::Environment e;
    e.step = static_cast<std::uint32_t>(16 * i);
    e.has_frame = true;
    e.has_ball = true;
    e.ball = {0.4 * std::sin(0.3 * t), 0.3 * std::cos(0.2 * t), 0.0215, 0, 0, 0};
    e.blue.push_back(
        {0, -0.3 + 0.2 * std::sin(0.5 * t), 0.2 * std::cos(0.4 * t), 0.5 * t, 0, 0, 0});
    e.yellow.push_back({0, 0.3 * std::cos(0.35 * t), -0.2 * std::sin(0.45 * t), -0.4 * t, 0, 0, 0});
    e.has_field = true;
    e.field = {1.3, 1.5, 0.4, 0.1, 0.2, 0.7, 0.15, 0.375};
    out.push_back(soty::net::EncodeEnvironment(e));
  }
  return out;
}

void Run(benchmark::State& state, bool model) {
  const auto frames = Frames();
  soty::host::HostOptions o;
  if (model) o.model = soty::game::LoadInterventionModel(SOTY_SOURCE_DIR "/models/default.h5");
  auto core = std::make_unique<soty::host::HostCore>(o);
  soty::host::HostOutput out;
  std::size_t i = 0;
  double now = 0;
  for (auto _ : state) {
    if (i == frames.size()) {  // a new core: steps must keep increasing
      state.PauseTiming();
      core = std::make_unique<soty::host::HostCore>(o);
      i = 0;
      state.ResumeTiming();
    }
    const auto& f = frames[i++];
    now += 1.0 / 60.0;
    core->OnVision(f, f.size(), now, &out);
    soty::net::TeamPacket p;
    p.commands.push_back(out.wheels);
    benchmark::DoNotOptimize(soty::net::EncodeTeamPacket(p));
    benchmark::DoNotOptimize(soty::host::EncodeSerialFrame(0, out.packet));
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_HostFrameWithModel(benchmark::State& state) {
  Run(state, true);
}
void BM_HostFrameNoModel(benchmark::State& state) {
  Run(state, false);
}
BENCHMARK(BM_HostFrameWithModel);
BENCHMARK(BM_HostFrameNoModel);

}  // namespace

BENCHMARK_MAIN();
