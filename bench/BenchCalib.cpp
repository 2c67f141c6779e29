// SPDX-License-Identifier: GPL-3.0-or-later
// Calibration costs: applying a full calibration (accelerometer, gyro,
// alignment, thermal) to six-board frames (calib::Applier, per frame), the
// static-pose detector over a tumble recording, and the accelerometer and
// alignment fits on its poses.
#include <benchmark/benchmark.h>

#include <vector>

#include "../tests/core/calib/CalibSim.h"
#include "calib/Calibration.h"
#include "calib/Fits.h"
#include "calib/Recording.h"

namespace {

struct Frames final : rimu::FrameSink {
  std::vector<rimu::SensorFrame> v;
  void onSensorFrame(const rimu::SensorFrame& f) override { v.push_back(f); }
};
struct Sum final : rimu::FrameSink {
  double acc = 0;
  void onSensorFrame(const rimu::SensorFrame& f) override { acc += f.boards[0].acc_mps2[2]; }
};

rimu::sim::SimConfig settled() {
  auto cfg = rimu::sim::defaultConfig();
  cfg.temperature.warmup_amplitude_degC = 0;
  return cfg;
}

const rimu::calib::Recording& tumble() {
  static const rimu::calib::Recording r = rimu::test::record(settled(), "tumble", 0, 1);
  return r;
}

rimu::calib::Calibration fullCalibration() {
  const auto& r = tumble();
  auto poses = rimu::calib::detectPoses(r, {});
  rimu::calib::Calibration cal;
  rimu::calib::FitOptions o;
  (void)rimu::calib::fitAccel(r, *poses, o, cal);
  (void)rimu::calib::fitGyro(r, *poses, o, cal);
  (void)rimu::calib::fitAlign(r, *poses, o, cal);
  for (auto& b : cal.boards) {
    b.thermal = rimu::calib::ThermalCal{};
    b.thermal->ref_degC = 35;
    for (auto& c : b.thermal->acc_mg) c = {0.1};
    for (auto& c : b.thermal->gyr_dps) c = {0.002};
  }
  return cal;
}

// 10 s of six-board frames, decoded.
Frames tenSeconds() {
  auto sim = rimu::sim::Simulator::create(settled(), {});
  std::vector<uint8_t> bytes;
  (*sim)->run(10, bytes);
  Frames frames;
  rimu::RimuDecoder dec;
  dec.feed(bytes.data(), bytes.size(), frames);
  return frames;
}

void BM_ApplyCalibration(benchmark::State& state) {
  const Frames frames = tenSeconds();
  const auto cal = fullCalibration();
  Sum sink;
  rimu::calib::Applier ap(cal, rimu::fusion::Mounting::defaultCube(6), &sink);
  uint64_t n = 0;
  for (auto _ : state) {
    for (const auto& f : frames.v) ap.onSensorFrame(f);
    n += frames.v.size();
  }
  benchmark::DoNotOptimize(sink.acc);
  state.SetItemsProcessed(int64_t(n));
  state.counters["frames/s"] = benchmark::Counter(double(n), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ApplyCalibration)->Unit(benchmark::kMicrosecond);

// The same with latencies on three boards (3, 11, 20 ms): the Applier holds
// the stream back by 20 ms and interpolates those boards. Each pass moves
// the frames' time on by 10 s so time keeps increasing (the copy is timed too).
void BM_ApplyCalibrationWithLatency(benchmark::State& state) {
  const Frames frames = tenSeconds();
  auto cal = fullCalibration();
  cal.board("b1").latency_ms = 3;
  cal.board("b2").latency_ms = 11;
  cal.board("b4").latency_ms = 20;
  Sum sink;
  rimu::calib::Applier ap(cal, rimu::fusion::Mounting::defaultCube(6), &sink);
  uint64_t n = 0;
  double offset = 0;
  rimu::SensorFrame g;
  for (auto _ : state) {
    for (const auto& f : frames.v) {
      g = f;
      g.t_s += offset;
      ap.onSensorFrame(g);
    }
    offset += 10;
    n += frames.v.size();
  }
  ap.finish();
  benchmark::DoNotOptimize(sink.acc);
  state.SetItemsProcessed(int64_t(n));
  state.counters["frames/s"] = benchmark::Counter(double(n), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ApplyCalibrationWithLatency)->Unit(benchmark::kMicrosecond);

void BM_DetectPoses(benchmark::State& state) {
  const auto& r = tumble();
  for (auto _ : state) {
    auto p = rimu::calib::detectPoses(r, {});
    benchmark::DoNotOptimize(p);
  }
  state.counters["frames"] = double(r.frames());
}
BENCHMARK(BM_DetectPoses)->Unit(benchmark::kMillisecond);

void BM_FitAccelAndAlign(benchmark::State& state) {
  const auto& r = tumble();
  auto poses = rimu::calib::detectPoses(r, {});
  for (auto _ : state) {
    rimu::calib::Calibration cal;
    auto a = rimu::calib::fitAccel(r, *poses, {}, cal);
    auto b = rimu::calib::fitAlign(r, *poses, {}, cal);
    benchmark::DoNotOptimize(a);
    benchmark::DoNotOptimize(b);
  }
  state.counters["poses"] = double(poses->size());
}
BENCHMARK(BM_FitAccelAndAlign)->Unit(benchmark::kMillisecond);

}  // namespace
