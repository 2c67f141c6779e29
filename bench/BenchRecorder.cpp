// SPDX-License-Identifier: GPL-3.0-or-later
// The recorder over a 48-hour session at high speed: the virtual cube's bytes
// (six boards, STIM300, AHRS at 125 Hz) are appended in 8 ms chunks with
// simulated host times, with a link loss every 6 hours, through the real
// files (fdatasync off: the disk's speed is not what is measured). Memory
// must stay flat: the benchmark reports the process RSS after the first
// simulated hour and at the end, and their growth in per cent (the issue's
// limit: < 10 %), and the recorder's own bytes.
//   build/rec-rel/bench/bench_recorder
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "record/Recorder.h"
#include "sim/Simulator.h"

using namespace rimu;
namespace {

double rssMiB() {
  std::ifstream f("/proc/self/statm");
  long pages = 0, resident = 0;
  f >> pages >> resident;
  return double(resident) * double(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

void BM_Recorder48h(benchmark::State& state) {
  const double hours = double(state.range(0));
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("rimu-bench-recorder-" + std::to_string(getpid()));
  // One hour of the cube's bytes, replayed with rising device time: the
  // recorder's cost does not depend on the values; the decoder sees one seq
  // restart per hour (counted as a gap, not as lost packets).
  sim::SimConfig cfg = sim::defaultConfig();
  sim::SimOptions so;
  so.profile = "static";
  so.duration_s = 3600;
  auto s = sim::Simulator::create(cfg, so);
  if (!s) {
    state.SkipWithError(s.error().message.c_str());
    return;
  }
  std::vector<uint8_t> hour;
  while ((*s)->run((*s)->time_s() + 60, hour)) {
  }
  const size_t chunk = hour.size() / (3600 * 125);  // one 8 ms frame period
  double rss1 = 0, rssEnd = 0, recBytes = 0;
  uint64_t bytes = 0;
  for (auto _ : state) {
    fs::remove_all(dir);
    record::RecorderOptions o;
    o.dir = dir.string();
    o.sync = false;
    double now = 1.8e9;
    auto rec = record::Recorder::create(o, now);
    if (!rec) {
      state.SkipWithError(rec.error().message.c_str());
      return;
    }
    for (int h = 0; h < int(hours); ++h) {
      for (size_t off = 0; off < hour.size(); off += chunk) {
        const size_t n = std::min(chunk, hour.size() - off);
        (void)(*rec)->append(hour.data() + off, n, now);
        now += 0.008;
        if ((off / chunk) % 12 == 0) (void)(*rec)->poll(now);
      }
      if (h % 6 == 5) {
        (*rec)->linkLost(now, "benchmark: simulated unplug");
        now += 2;
        (*rec)->linkBack(now, "benchmark: back");
      }
      if (h == 0) rss1 = rssMiB();
    }
    rssEnd = rssMiB();
    recBytes = double((*rec)->memoryBytes());
    bytes = (*rec)->bytes();
    (void)(*rec)->close(now, "benchmark end");
    fs::remove_all(dir);
  }
  state.counters["rss_after_1h_MiB"] = rss1;
  state.counters["rss_end_MiB"] = rssEnd;
  state.counters["rss_growth_pct"] = 100.0 * (rssEnd - rss1) / rss1;
  state.counters["recorder_bytes"] = recBytes;
  state.counters["stream_GiB"] = double(bytes) / (1024.0 * 1024 * 1024);
  state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(bytes));
}
BENCHMARK(BM_Recorder48h)->Arg(48)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
