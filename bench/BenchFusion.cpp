// SPDX-License-Identifier: GPL-3.0-or-later
// Fusion speed: simulated six-board frames at 125 Hz, decoded once up front,
// through Fuser with lever-arm compensation
// and fault detection, repeated with the time running on (static: one
// minute; flight: the whole 136 s profile). Target (issue 5):
// >= 1 000 000 frames/s per core including FDI.
#include <benchmark/benchmark.h>

#include <vector>

#include "FusionSim.h"  // the simulator cube as a Mounting, shared with the tests
#include "fusion/Fuser.h"
#include "protocol/RimuDecoder.h"
#include "sim/SimConfig.h"
#include "sim/Simulator.h"

namespace {
struct Frames final : rimu::FrameSink {
  std::vector<rimu::SensorFrame> v;
  void onSensorFrame(const rimu::SensorFrame& f) override { v.push_back(f); }
};
struct Sum final : rimu::FrameSink {
  double acc = 0;
  void onFusedSample(const rimu::FusedSample& s) override { acc += s.acc_mps2[2]; }
};

void BM_FuseWithFdi(benchmark::State& state) {
  auto cfg = rimu::sim::defaultConfig();
  // No warm-up drift: the repeated record must join without a bias step.
  cfg.temperature.warmup_amplitude_degC = 0;
  rimu::sim::SimOptions opt;
  opt.profile = state.range(0) ? "flight" : "static";
  opt.duration_s = state.range(0) ? 0 : 60;  // the whole flight: rest at both ends
  auto sim = rimu::sim::Simulator::create(cfg, opt);
  std::vector<uint8_t> bytes;
  while ((*sim)->run(1e9, bytes)) {
  }
  Frames frames;
  rimu::RimuDecoder dec;
  dec.feed(bytes.data(), bytes.size(), frames);
  dec.finish(frames);
  rimu::fusion::WeightTable w;
  for (size_t b = 0; b < cfg.boards.size(); ++b) w.board_ids.push_back(cfg.boards[b].id);
  for (auto& s : w.weights) s.assign(cfg.boards.size(), {1, 1, 1});
  Sum sink;
  rimu::fusion::FuserOptions fo;
  fo.rate_hz = 125;
  auto fuser = rimu::fusion::Fuser::create(rimu::test::mountingOf(cfg), w, fo, &sink);
  const double span = frames.v.back().t_s + 1.0 / 125;
  uint64_t n = 0;
  for (auto _ : state) {
    for (const auto& f : frames.v) (*fuser)->onSensorFrame(f);
    for (auto& f : frames.v) f.t_s += span;  // time runs on
    n += frames.v.size();
  }
  benchmark::DoNotOptimize(sink.acc);
  state.counters["frames/s"] = benchmark::Counter(double(n), benchmark::Counter::kIsRate);
  state.counters["events"] = double((*fuser)->events().size());
}
BENCHMARK(BM_FuseWithFdi)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
}  // namespace
