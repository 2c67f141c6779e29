// SPDX-License-Identifier: GPL-3.0-or-later
// ESKF throughput (docs/performance.md): samples per second of Eskf::step
// (predict + gravity update + heading update, the rest update when still),
// on a precomputed moving sequence, one core.
//   build/<dir>-rel/bench/bench_attitude --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "attitude/Eskf.h"
#include "attitude/Smoother.h"

namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

struct Seq {
  std::vector<Vector3d> gyr, acc, mag;
};

// 10 000 samples at 200 Hz of a smooth tumble with a field of dip 60 deg.
const Seq& sequence(bool moving) {
  static Seq seq[2];
  Seq& s = seq[moving ? 1 : 0];
  if (!s.gyr.empty()) return s;
  Quaterniond q = Quaterniond::Identity();
  const Vector3d mN(24, 0, 41.6);
  for (int i = 0; i < 10000; ++i) {
    const double t = i * 0.005;
    const Vector3d w = moving
                           ? Vector3d(2 * std::sin(t), 1.5 * std::cos(0.7 * t), std::sin(1.3 * t))
                           : Vector3d::Zero();
    if (w.norm() > 0)
      q = (q * Quaterniond(Eigen::AngleAxisd(w.norm() * 0.005, w.normalized()))).normalized();
    s.gyr.push_back(w + Vector3d(0.01, -0.02, 0.005));
    s.acc.push_back(q.conjugate() * Vector3d(0, 0, -9.80665));
    s.mag.push_back(q.conjugate() * mN);
  }
  return s;
}

void runStep(benchmark::State& state, bool moving, bool mag) {
  const Seq& s = sequence(moving);
  rimu::attitude::Eskf f;
  const double nan = std::nan("");
  const Vector3d none(nan, nan, nan);
  size_t i = 0;
  for (auto _ : state) {
    f.step(0.005, s.gyr[i], s.acc[i], mag ? s.mag[i] : none);
    if (++i == s.gyr.size()) i = 0;
  }
  benchmark::DoNotOptimize(f.q_nb());
  state.SetItemsProcessed(int64_t(state.iterations()));
}

void BM_EskfStepMoving(benchmark::State& st) { runStep(st, true, true); }
void BM_EskfStepStatic(benchmark::State& st) { runStep(st, false, true); }  // + rest update
void BM_EskfStepNoMag(benchmark::State& st) { runStep(st, true, false); }

void BM_EskfPredict(benchmark::State& state) {
  const Seq& s = sequence(true);
  rimu::attitude::Eskf f;
  f.init(s.acc[0], s.mag[0]);
  size_t i = 0;
  for (auto _ : state) {
    f.predict(s.gyr[i], 0.005);
    if (++i == s.gyr.size()) i = 0;
  }
  benchmark::DoNotOptimize(f.q_nb());
  state.SetItemsProcessed(int64_t(state.iterations()));
}

// The offline smoother (rimu attitude --smooth): the forward filter with its
// trace recorded, then the backward pass, over the 10 000 moving samples;
// items = samples, so the figure is the whole cost per sample.
void BM_SmootherMoving(benchmark::State& state) {
  const Seq& s = sequence(true);
  for (auto _ : state) {
    rimu::attitude::Eskf f;
    f.setTrace(true);
    rimu::attitude::RtsSmoother sm;
    for (size_t i = 0; i < s.gyr.size(); ++i) {
      f.step(0.005, s.gyr[i], s.acc[i], s.mag[i]);
      sm.record(double(i) * 0.005, f);
    }
    sm.smooth();
    benchmark::DoNotOptimize(sm.q_nb(0));
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(s.gyr.size()));
  state.counters["bytes_per_sample"] = double(rimu::attitude::RtsSmoother::bytesPerSample());
}

}  // namespace

BENCHMARK(BM_SmootherMoving)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EskfStepMoving);
BENCHMARK(BM_EskfStepStatic);
BENCHMARK(BM_EskfStepNoMag);
BENCHMARK(BM_EskfPredict);
