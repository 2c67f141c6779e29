// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The live buffers of a session: decoded frames go in on the pipeline
// thread, the live view pulls envelopes on the UI thread (LiveData). Three
// streams, each a MinMaxPyramid with its own time base: the cube (per board
// gyr x/y/z, acc x/y/z, mag x/y/z, temp), the STIM300 (gyr, acc, mean gyro
// temperature), the AHRS (mag, heading in [-180, 180], pitch, roll) and the
// fused cube (gyr, acc, mag in the body frame, from the pipeline's Fuser).
// Values in SI, times on the device clock. What the plots keep is
// independent of the recorder.
#include <array>
#include <memory>
#include <mutex>

#include "data/LiveData.h"
#include "protocol/Frames.h"
#include "session/MinMaxPyramid.h"

namespace rimu::session {

class LiveStore final : public widgets::LiveData {
 public:
  struct Options {
    double history_s = 3900;                // 1 h window + margin at the device's rate
    size_t raw_capacity = size_t(1) << 16;  // raw samples per stream
  };
  LiveStore();
  explicit LiveStore(Options opt);

  // Pipeline thread. setLayout() rebuilds (and empties) the buffers only when
  // the channel list changes; a stream whose time goes backwards (the
  // device restarted) is emptied and starts again.
  void setLayout(const DeviceInfo& info);
  void addFrame(const SensorFrame& f);
  void addStim(const StimSample& s);
  void addAhrs(const AhrsSample& a);
  // The fusion's output (source "fused": gyr, acc, mag x/y/z, body frame).
  void addFused(const FusedSample& s);
  void clear();

  // LiveData, from any thread.
  uint64_t layoutGeneration() const override;
  std::vector<widgets::ChannelDesc> channels() const override;
  double latestTime_s() const override;
  void envelopes(const std::vector<int>& ids, double t0_s, double dt_s, int n,
                 std::vector<widgets::Envelope>& out) const override;

  enum Stream { kCube, kStim, kAhrs, kFused, kStreams };
  uint64_t samples(Stream s) const;  // pushed since the last reset
  uint64_t restarts() const;         // streams emptied because time went backwards
  size_t memoryBytes() const;

 private:
  struct Channel {
    Stream stream;
    int index;
  };
  void push(Stream s, double t, const float* v);

  Options opt_;
  mutable std::mutex mu_;
  uint64_t generation_ = 0;
  int boards_ = -1;
  bool stim_ = false, ahrs_ = false;
  std::vector<widgets::ChannelDesc> desc_;
  std::vector<Channel> map_;
  std::array<std::unique_ptr<MinMaxPyramid>, kStreams> streams_;
  uint64_t restarts_ = 0;
  std::vector<float> scratch_;
};

}  // namespace rimu::session
