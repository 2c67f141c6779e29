// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A FrameSink that keeps everything it is given, for tests.
#include <vector>

#include "protocol/Frames.h"

namespace rimu::test {

struct CollectingSink : FrameSink {
  std::vector<DeviceInfo> infos;
  std::vector<SensorFrame> frames;
  std::vector<StimSample> stims;
  std::vector<AhrsSample> ahrs;
  std::vector<ImuSample> imus;
  std::vector<Ack> acks;
  std::vector<DeviceEvent> events;
  void onDeviceInfo(const DeviceInfo& i) override { infos.push_back(i); }
  void onSensorFrame(const SensorFrame& f) override { frames.push_back(f); }
  void onStimSample(const StimSample& s) override { stims.push_back(s); }
  void onAhrsSample(const AhrsSample& a) override { ahrs.push_back(a); }
  void onImuSample(const ImuSample& s) override { imus.push_back(s); }
  void onAck(const Ack& a) override { acks.push_back(a); }
  void onEvent(const DeviceEvent& e) override { events.push_back(e); }
};

// Bitwise equality of two frames' decoded content (NaN == NaN).
inline bool sameFrame(const SensorFrame& a, const SensorFrame& b) {
  auto eq = [](double x, double y) { return (std::isnan(x) && std::isnan(y)) || x == y; };
  if (a.seq != b.seq || a.t_us != b.t_us || a.n_boards != b.n_boards) return false;
  for (int i = 0; i < a.n_boards; ++i) {
    const auto &p = a.boards[i], &q = b.boards[i];
    if (p.status != q.status || !eq(p.temp_degC, q.temp_degC)) return false;
    for (int k = 0; k < 3; ++k)
      if (!eq(p.gyr_radps[k], q.gyr_radps[k]) || !eq(p.acc_mps2[k], q.acc_mps2[k]) ||
          !eq(p.mag_uT[k], q.mag_uT[k]))
        return false;
  }
  return true;
}

}  // namespace rimu::test
