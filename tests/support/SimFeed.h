// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The simulated cube's bytes through RimuDecoder into a sink, one simulated
// second at a time, for tests that need a whole motion profile (the mounting
// check on the turntable). Also the mounting errors those tests inject.
#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "common/Result.h"
#include "protocol/RimuDecoder.h"
#include "sim/Simulator.h"

namespace rimu::test {

// Runs `profile` into `sink` until the profile ends or `stop()` is true;
// `perSecond` (optional) runs after each simulated second.
inline Status feedSimulation(const sim::SimConfig& cfg, const std::string& profile,
                             FrameSink& sink, const std::function<bool()>& stop = {},
                             const std::function<void()>& perSecond = {}, uint64_t seed = 5) {
  sim::SimOptions opt;
  opt.profile = profile;
  opt.seed = seed;
  auto s = sim::Simulator::create(cfg, opt);
  if (!s) return s.error();
  RimuDecoder dec;
  std::vector<uint8_t> bytes;
  bool more = true;
  double t = 0;
  while (more && !(stop && stop())) {
    bytes.clear();
    t += 1.0;
    more = (*s)->run(t, bytes);
    dec.feed(bytes.data(), bytes.size(), sink);
    if (perSecond) perSecond();
  }
  return okStatus();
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
