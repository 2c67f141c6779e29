// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What the live view reads: a list of channels and their envelopes over a
// time range, in SI units and device time. The view knows nothing of where
// the data comes from; the station's LiveStore (app/session) implements
// this over its ring buffers, tests implement it with a few sines.
#include <cstdint>
#include <string>
#include <vector>

#include "data/Envelope.h"

namespace rimu::widgets {

// One channel, named `<source>.<sensor>[.<axis>]` as in core/protocol/Frames.h:
// source b1..bN, stim, ahrs; sensor gyr, acc, mag, temp, att; axis x, y, z
// (att: heading, pitch, roll; temp: none).
struct ChannelDesc {
  std::string name, source, sensor, axis;
};

class LiveData {
 public:
  virtual ~LiveData() = default;
  // Changes whenever the channel list changes (another device, more boards).
  virtual uint64_t layoutGeneration() const = 0;
  virtual std::vector<ChannelDesc> channels() const = 0;  // the index is the channel id
  // Device time of the newest sample, NaN while there is none.
  virtual double latestTime_s() const = 0;
  // One envelope per id over n buckets of dt_s from t0_s (unknown ids: all
  // buckets empty). Values in SI: rad/s, m/s^2, uT, degC, deg.
  virtual void envelopes(const std::vector<int>& ids, double t0_s, double dt_s, int n,
                         std::vector<Envelope>& out) const = 0;
};

}  // namespace rimu::widgets
