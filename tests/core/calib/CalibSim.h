// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Test helpers for the calibration tests: a simulated run (in process,
// through the real decoder: tests/support/SimFeed.h) recorded for the fits,
// and the boards' steady temperature for the simulator's true errors.
#include <functional>
#include <string>

#include "../../support/SimFeed.h"
#include "calib/Recording.h"
#include "sim/SimConfig.h"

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
