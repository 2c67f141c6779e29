// SPDX-License-Identifier: GPL-3.0-or-later
// The station's replay on a long recording (issue 19): ReplaySource::open()
// (detection and the first / last time stamps) and seek(t) (binary search
// over byte offsets) on the 48-hour recording of bench_commands. Skipped
// unless RIMU_BENCH_DATA names the directory holding s48.rimu:
//   RIMU_BENCH_DATA=/work/data-bench build/release/bench/bench_replay
// Target: replay starts at once and seeks in < 0.5 s.
#include <benchmark/benchmark.h>

#include <QCoreApplication>
#include <cstdlib>
#include <random>

#include "link/ReplaySource.h"

namespace {

QString recording() {
  const char* d = std::getenv("RIMU_BENCH_DATA");
  return d ? QString::fromUtf8(d) + "/s48.rimu" : QString();
}

rimu::link::SourceSpec spec() {
  rimu::link::SourceSpec s;
  s.kind = rimu::link::SourceSpec::Replay;
  s.path = recording();
  return s;
}

void BM_ReplayOpen48h(benchmark::State& state) {
  if (recording().isEmpty()) {
    state.SkipWithError("set RIMU_BENCH_DATA=DIR (holding s48.rimu from bench_commands)");
    return;
  }
  for (auto _ : state) {
    rimu::link::ReplaySource r(spec());
    r.pause();
    r.open();
    benchmark::DoNotOptimize(r.end_s());
  }
}

void BM_ReplaySeek48h(benchmark::State& state) {
  if (recording().isEmpty()) {
    state.SkipWithError("set RIMU_BENCH_DATA=DIR (holding s48.rimu from bench_commands)");
    return;
  }
  rimu::link::ReplaySource r(spec());
  r.pause();
  r.open();
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(r.start_s(), r.end_s());
  for (auto _ : state) r.seek(u(rng));
  state.counters["duration_h"] = (r.end_s() - r.start_s()) / 3600;
}

BENCHMARK(BM_ReplayOpen48h)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_ReplaySeek48h)->Unit(benchmark::kMillisecond)->Iterations(20);

}  // namespace

int main(int argc, char** argv) {
  QCoreApplication app(argc, argv);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
