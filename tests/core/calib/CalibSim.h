// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Test helpers for the calibration tests: a simulated run (in process,
// through the real decoder) recorded for the fits, and the simulator's true
// errors of a board at a temperature.
#include <functional>
#include <string>

#include "calib/Recording.h"
#include "protocol/RimuDecoder.h"
#include "sim/SimConfig.h"
#include "sim/Simulator.h"

namespace rimu::test {

struct Tap : FrameSink {
  FrameSink* a = nullptr;
  FrameSink* b = nullptr;
  void onDeviceInfo(const DeviceInfo& i) override {
    a->onDeviceInfo(i);
    if (b) b->onDeviceInfo(i);
  }
  void onSensorFrame(const SensorFrame& f) override {
    a->onSensorFrame(f);
    if (b) b->onSensorFrame(f);
  }
  void onStimSample(const StimSample& s) override {
    a->onStimSample(s);
    if (b) b->onStimSample(s);
  }
};

// Runs the simulator and feeds every decoded frame to `sink`.
inline Status simulateInto(const sim::SimConfig& cfg, const std::string& profile, double duration_s,
                           uint64_t seed, FrameSink& sink) {
  sim::SimOptions opt;
  opt.profile = profile;
  opt.duration_s = duration_s;
  opt.seed = seed;
  auto s = sim::Simulator::create(cfg, opt);
  if (!s) return s.error();
  RimuDecoder dec;
  std::vector<uint8_t> bytes;
  bool more = true;
  while (more) {
    bytes.clear();
    more = (*s)->run((*s)->time_s() + 10, bytes);
    dec.feed(bytes.data(), bytes.size(), sink);
  }
  dec.finish(sink);
  return okStatus();
}

inline calib::Recording record(const sim::SimConfig& cfg, const std::string& profile,
                               double duration_s, uint64_t seed) {
  calib::Recorder rec;
  (void)simulateInto(cfg, profile, duration_s, seed, rec);
  return rec.take();
}

// The boards' steady temperature (no warm-up).
inline double steadyTemp(const sim::SimConfig& cfg, size_t b) {
  return cfg.temperature.ambient_degC + cfg.boards[b].temp.offset_degC;
}

}  // namespace rimu::test
