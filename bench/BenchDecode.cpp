// SPDX-License-Identifier: GPL-3.0-or-later
// Decoding speed of the RIMU native stream: six-board sensor frames at
// 125 Hz with DEVICE_INFO once per second, built with the C99 encoder.
// Target (issue "Data in"): >= 1 000 000 frames/s on one core.
#include <benchmark/benchmark.h>

#include "StreamBuilder.h"
#include "protocol/RimuDecoder.h"

namespace {
struct Sum final : rimu::FrameSink {
  double acc = 0;
  void onSensorFrame(const rimu::SensorFrame& f) override { acc += f.boards[0].gyr_radps[0]; }
};

void BM_DecodeRimuStream(benchmark::State& state) {
  rimu::test::StreamBuilder sb(unsigned(state.range(0)));
  sb.frames(125 * 60);  // one minute
  Sum sink;
  uint64_t frames = 0;
  for (auto _ : state) {
    rimu::RimuDecoder d;
    // feed in 64 KiB reads, as the CLI and the serial link do
    for (size_t off = 0; off < sb.bytes.size(); off += 65536)
      d.feed(sb.bytes.data() + off, std::min<size_t>(65536, sb.bytes.size() - off), sink);
    d.finish(sink);
    frames += d.stats().frames;
  }
  benchmark::DoNotOptimize(sink.acc);
  state.counters["frames/s"] = benchmark::Counter(double(frames), benchmark::Counter::kIsRate);
  state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(sb.bytes.size()));
}
BENCHMARK(BM_DecodeRimuStream)->Arg(6)->Arg(16)->Unit(benchmark::kMillisecond);
}  // namespace
