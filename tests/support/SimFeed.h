// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The simulated cube's bytes through RimuDecoder into a sink: the one loop
// every test that needs a whole motion profile uses (the calibration fits,
// the mounting check, the station's wizard). Also the mounting errors those
// tests inject.
#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "common/Result.h"
#include "protocol/RimuDecoder.h"
#include "sim/Simulator.h"

namespace rimu::test {

struct SimFeedOptions {
  uint64_t seed = 5;
  double duration_s = 0;  // 0: the profile's own length
  double step_s = 1.0;    // simulated seconds per run() call
  std::function<bool()> stop;          // checked before each step (optional)
  std::function<void()> afterStep;     // runs after each step (optional)
  bool finish = true;                  // decoder.finish(sink) at the end
};

// Runs `profile` into `sink` until it ends or `stop()` is true.
inline Status simulateInto(const sim::SimConfig& cfg, const std::string& profile, FrameSink& sink,
                           const SimFeedOptions& o) {
  sim::SimOptions opt;
  opt.profile = profile;
  opt.seed = o.seed;
  opt.duration_s = o.duration_s;
  auto s = sim::Simulator::create(cfg, opt);
  if (!s) return s.error();
  RimuDecoder dec;
  std::vector<uint8_t> bytes;
  bool more = true;
  while (more && !(o.stop && o.stop())) {
    bytes.clear();
    more = (*s)->run((*s)->time_s() + o.step_s, bytes);
    dec.feed(bytes.data(), bytes.size(), sink);
    if (o.afterStep) o.afterStep();
  }
  if (o.finish) dec.finish(sink);
  return okStatus();
}

// The whole run of `duration_s` (0: the profile's length), 10 s at a time.
inline Status simulateInto(const sim::SimConfig& cfg, const std::string& profile, double duration_s,
                           uint64_t seed, FrameSink& sink) {
  SimFeedOptions o;
  o.seed = seed;
  o.duration_s = duration_s;
  o.step_s = 10;
  return simulateInto(cfg, profile, sink, o);
}

// The bytes of `seconds` of the default cube, static (six boards, STIM300,
// AHRS), as `rimu simulate --out` writes them.
inline std::vector<uint8_t> cubeBytes(double seconds) {
  sim::SimOptions o;
  o.profile = "static";
  o.duration_s = seconds;
  auto s = sim::Simulator::create(sim::defaultConfig(), o);
  std::vector<uint8_t> out;
  if (s)
    while ((*s)->run((*s)->time_s() + 1, out)) {
    }
  return out;
}

// One simulated second at a time; `perSecond` (optional) runs after each.
inline Status feedSimulation(const sim::SimConfig& cfg, const std::string& profile,
                             FrameSink& sink, const std::function<bool()>& stop = {},
                             const std::function<void()>& perSecond = {}, uint64_t seed = 5) {
  SimFeedOptions o;
  o.seed = seed;
  o.stop = stop;
  o.afterStep = perSecond;
  o.finish = false;
  return simulateInto(cfg, profile, sink, o);
}

// The default cube with board `index` (0-based) mounted turned 180 deg about
// its own z: rotation R_face * diag(-1, -1, 1), its magnetometer turned with
// it; DEVICE_INFO still reports the face.
inline sim::SimConfig turnedBoardConfig(size_t index) {
  sim::SimConfig cfg = sim::defaultConfig();
  auto& b = cfg.boards[index];
  for (size_t i = 0; i < 3; ++i)
    for (size_t j = 0; j < 2; ++j) {  // columns x and y negated
      b.rotation[i][j] = -b.rotation[i][j];
      b.mag_rotation[i][j] = -b.mag_rotation[i][j];
    }
  return cfg;
}

}  // namespace rimu::test
