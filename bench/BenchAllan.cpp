// SPDX-License-Identifier: GPL-3.0-or-later
// The Allan engine on the cube's recording: 36 channels of 125 Hz rate data,
// octave tau set. Target (issue "Allan characterization engine"): the 48-hour
// recording (21.6 M samples x 36 channels) in < 10 s on 2 cores, >= 20x
// faster per channel than AllanTools' NumPy algorithm (bench/allantools_numpy.py),
// peak memory <= 1.5x the channel data as float64.
//
// The data are generated once (fixture). Default size: 2.16 M samples (4.8 h)
// x 36 channels, 0.6 GB. Full size:
//   build/release/bench/bench_allan --samples=21600000 --benchmark_filter=Many
// (6.2 GB of data; add /usr/bin/time -v for the peak RSS).
// Options of this program (before Google Benchmark's own):
//   --samples=N   samples per channel (default 2160000)
//   --channels=C  channels (default 36)
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "allan/Deviation.h"

using namespace rimu::allan;

namespace {

size_t g_samples = 2160000;
size_t g_channels = 36;
constexpr double kTau0 = 1.0 / 125;

// C channels x N samples, one allocation (no zero-fill pass).
struct Data {
  std::unique_ptr<double[]> v;
  std::vector<std::span<const double>> channels;
};

const Data& data() {
  static Data d = [] {
    Data out;
    out.v.reset(new double[g_samples * g_channels]);
    uint64_t s = 0x9E3779B97F4A7C15ull;
    for (size_t c = 0; c < g_channels; ++c) {
      double* y = out.v.get() + c * g_samples;
      double walk = 0;
      const double bias = 0.01 * static_cast<double>(c + 1);  // rad/s, >> noise
      for (size_t i = 0; i < g_samples; ++i) {
        // xorshift64; sum of four uniforms ~ normal (good enough for timing)
        double u = 0;
        for (int k = 0; k < 4; ++k) {
          s ^= s << 13;
          s ^= s >> 7;
          s ^= s << 17;
          u += static_cast<double>(s >> 11) * 0x1.0p-53;
        }
        const double n = (u - 2.0) * 1.7320508075688772;
        walk += 1e-7 * n;
        y[i] = bias + 1.6e-3 * n + walk;
      }
      out.channels.emplace_back(y, g_samples);
    }
    return out;
  }();
  return d;
}

double processCpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  auto sec = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
  };
  return sec(u.ru_utime) + sec(u.ru_stime);
}

DeviationOptions octave(DevType t, double confidence) {
  DeviationOptions o;
  o.type = t;
  o.taus.kind = TauSpec::Octave;
  o.confidence = confidence;
  return o;
}

void report(benchmark::State& state, size_t channels) {
  const double samples = static_cast<double>(g_samples) * static_cast<double>(channels);
  state.counters["channels"] = static_cast<double>(channels);
  state.counters["samples/ch"] = static_cast<double>(g_samples);
  state.counters["s/channel"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * static_cast<double>(channels),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetBytesProcessed(
      static_cast<int64_t>(static_cast<double>(state.iterations()) * samples * 8));
}

// All channels, all cores (the figure). Arg: with confidence (1) or not (0).
void BM_Many(benchmark::State& state, DevType t) {
  const Data& d = data();
  const double conf = state.range(0) ? 0.683 : 0.0;
  size_t points = 0;
  const double cpu0 = processCpuSeconds();
  for (auto _ : state) {
    auto r = computeMany(d.channels, InputKind::Rate, kTau0, octave(t, conf));
    points = r.front().points.size();
    benchmark::DoNotOptimize(r.data());
  }
  // CPU seconds of all threads per iteration: the wall time on an idle
  // machine is about this / cores when nothing else runs.
  state.counters["cpu_s"] = (processCpuSeconds() - cpu0) / static_cast<double>(state.iterations());
  state.counters["taus"] = static_cast<double>(points);
  report(state, d.channels.size());
}

// One channel on one core (the per-channel comparison with NumPy).
void BM_One(benchmark::State& state, DevType t) {
  const Data& d = data();
  Phase p;
  for (auto _ : state) {
    if (!toPhase(d.channels[0], InputKind::Rate, kTau0, p)) state.SkipWithError("toPhase");
    auto r = deviation(p, octave(t, 0.0));
    benchmark::DoNotOptimize(r->points.data());
  }
  report(state, 1);
}

// What rimu.allan does by default on one channel (issue 23): the phase, the
// deviations and the confidence intervals (noise identification, edf, chi2
// bounds), with `threads` = the argument (2: the noise identification beside
// the sums). Wall time: run with --samples=1800000 for the Python benchmark's
// 1.8 M-sample channel.
void BM_OneWithConfidence(benchmark::State& state) {
  const Data& d = data();
  Phase p;
  DeviationOptions o = octave(DevType::OADEV, 0.683);
  o.threads = static_cast<unsigned>(state.range(0));
  for (auto _ : state) {
    // As rimu.allan calls it: the phase built in p (kept from call to call);
    // with two threads the identifying one builds its own copy.
    auto r = deviation(d.channels[0], InputKind::Rate, kTau0, o, p);
    if (!r) state.SkipWithError("deviation");
    benchmark::DoNotOptimize(r->points.data());
  }
  report(state, 1);
}

// Building the phase alone (mean + cumulative sum).
void BM_Phase(benchmark::State& state) {
  const Data& d = data();
  Phase p;
  for (auto _ : state) {
    if (!toPhase(d.channels[0], InputKind::Rate, kTau0, p)) state.SkipWithError("toPhase");
    benchmark::DoNotOptimize(p.x.data());
  }
  report(state, 1);
}

// The unfused alternative for comparison: one pass over memory per tau.
void BM_OneUnfused(benchmark::State& state) {
  const Data& d = data();
  Phase p;
  auto ms = averagingFactors(TauSpec{}, g_samples, kTau0, DevType::OADEV);
  for (auto _ : state) {
    if (!toPhase(d.channels[0], InputKind::Rate, kTau0, p)) state.SkipWithError("toPhase");
    double s = 0;
    const auto n = static_cast<int64_t>(p.x.size());
    for (const int64_t m : *ms) s += detail::sumSquaredDifferences(p.x.data(), m, 0, n - 2 * m, 2);
    benchmark::DoNotOptimize(s);
  }
  report(state, 1);
}

}  // namespace

BENCHMARK_CAPTURE(BM_Many, oadev, DevType::OADEV)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_One, oadev, DevType::OADEV)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_OneUnfused)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_Phase)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OneWithConfidence)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);
BENCHMARK_CAPTURE(BM_One, adev, DevType::ADEV)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_One, mdev, DevType::MDEV)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_One, ohdev, DevType::OHDEV)->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  // Our options first; the rest goes to Google Benchmark.
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--samples=", 10) == 0) {
      g_samples = std::strtoull(argv[i] + 10, nullptr, 10);
    } else if (std::strncmp(argv[i], "--channels=", 11) == 0) {
      g_channels = std::strtoull(argv[i] + 11, nullptr, 10);
    } else {
      rest.push_back(argv[i]);
    }
  }
  if (g_samples < 16 || g_channels < 1) {
    std::fprintf(stderr, "bench_allan: --samples must be >= 16 and --channels >= 1\n");
    return 2;
  }
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  if (benchmark::ReportUnrecognizedArguments(n, rest.data())) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
