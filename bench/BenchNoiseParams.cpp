// SPDX-License-Identifier: GPL-3.0-or-later
// The IEEE 952 noise-parameter fit (core/allan/NoiseParams.h) on one curve:
// a clean curve (no output filter: one IRLS fit) and the issue-18 curve with
// a filter knee (the band-limited white noise's time constant from a grid
// of 31: 32 IRLS fits). The station fits 36 channels per "Compute weights".
#include <benchmark/benchmark.h>

#include "FilteredAllan.h"
#include "allan/NoiseParams.h"

using namespace rimu::allan;

namespace {
rimu::test::FilteredCurveSpec spec(bool filtered) {
  rimu::test::FilteredCurveSpec c;
  c.N = fromDisplay(SensorKind::Gyro, Term::N, 2.5);
  c.B = fromDisplay(SensorKind::Gyro, Term::B, 40.0);
  c.K = fromDisplay(SensorKind::Gyro, Term::K, 135.0);
  c.pole = filtered ? 0.08 : 0.0;
  c.stages = filtered ? 2 : 0;
  return c;
}

void BM_NoiseParams(benchmark::State& st) {
  const DevResult curve = rimu::test::filteredKneeCurve(spec(st.range(0) != 0));
  for (auto _ : st) {
    auto p = estimateNoiseParams(curve, SensorKind::Gyro);
    benchmark::DoNotOptimize(p);
  }
  st.SetLabel(st.range(0) != 0 ? "filter knee (17 octave points)" : "clean (17 octave points)");
}
}  // namespace

BENCHMARK(BM_NoiseParams)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
