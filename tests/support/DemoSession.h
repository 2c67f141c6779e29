// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Helpers for tests of the session pipeline on the demo device: the bytes
// the demo device of a SourceSpec sends in its whole run (what a direct
// decode must match), a live store channel by name, and waiting for a state.
#include <QElapsedTimer>
#include <QTest>
#include <string>
#include <vector>

#include "link/Source.h"
#include "session/Session.h"
#include "sim/VirtualDevice.h"

namespace rimu::test {

inline std::vector<uint8_t> demoBytes(const link::SourceSpec& s) {
  sim::SimConfig cfg = sim::defaultConfig();
  sim::SimOptions opt;
  opt.profile = s.profile.toStdString();
  opt.seed = s.seed;
  opt.duration_s = s.duration_s;
  opt.faults = s.faults;
  auto simulator = sim::Simulator::create(cfg, opt);
  if (!simulator) return {};
  sim::VirtualDevice dev(std::move(*simulator), cfg, opt);
  std::vector<uint8_t> out;
  while (dev.produce(dev.time_s() + 1.0, out)) {
  }
  return out;
}

inline int channelId(const session::LiveStore& store, const std::string& name) {
  const auto ch = store.channels();
  for (size_t i = 0; i < ch.size(); ++i)
    if (ch[i].name == name) return int(i);
  return -1;
}

inline bool waitForState(const session::Session& s, session::HealthSnapshot::State st, int ms) {
  QElapsedTimer t;
  t.start();
  while (t.elapsed() < ms) {
    if (s.health().state == st) return true;
    QTest::qWait(20);
  }
  return false;
}

}  // namespace rimu::test
