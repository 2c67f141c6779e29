// SPDX-License-Identifier: GPL-3.0-or-later
// Simulated frames per second: the default six-board cube with STIM300 and
// AHRS, static profile, wire bytes into an in-memory buffer. Target: >= 125 000
// frames/s (1000 x real time at 125 Hz) on one core in a Release build.
#include <benchmark/benchmark.h>

#include "sim/Noise.h"
#include "sim/Simulator.h"

using namespace rimu::sim;

static void BM_SimulateDefaultCube(benchmark::State& state) {
  SimOptions opt;
  opt.duration_s = 1e8;  // never reached
  auto sim = Simulator::create(defaultConfig(), opt);
  if (!sim) {
    state.SkipWithError(sim.error().message.c_str());
    return;
  }
  std::vector<uint8_t> out;
  out.reserve(1 << 20);
  const double chunk_s = 10.0;  // 1250 frames per iteration
  uint64_t bytes = 0;
  for (auto _ : state) {
    out.clear();
    (*sim)->run((*sim)->time_s() + chunk_s, out);
    bytes += out.size();
    benchmark::DoNotOptimize(out.data());
  }
  const double frames = static_cast<double>(state.iterations()) * chunk_s * 125.0;
  state.counters["frames/s"] = benchmark::Counter(frames, benchmark::Counter::kIsRate);
  state.counters["x_realtime"] = benchmark::Counter(frames / 125.0, benchmark::Counter::kIsRate);
  state.SetBytesProcessed(static_cast<int64_t>(bytes));
}
BENCHMARK(BM_SimulateDefaultCube)->Unit(benchmark::kMillisecond);

static void BM_Normals(benchmark::State& state) {
  Rng r(1, 2);
  for (auto _ : state) {
    double s = 0;
    for (int i = 0; i < 1000; ++i) s += r.normal();
    benchmark::DoNotOptimize(s);
  }
  state.counters["normals/s"] = benchmark::Counter(static_cast<double>(state.iterations()) * 1000,
                                                   benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Normals);
