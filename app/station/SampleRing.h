// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The last few minutes of every board channel as raw samples, for the PSD
// view: a tap on the pipeline writes each frame into one ring (channels x
// capacity floats, behind a mutex), the view copies one channel out when it
// recomputes. Independent of the live view's envelopes and of the recorder.
#include <mutex>
#include <string>
#include <vector>

#include "protocol/Frames.h"
#include "psd/PsdView.h"

namespace rimu::station {

class SampleRing final : public FrameSink, public widgets::SampleSource {
 public:
  explicit SampleRing(size_t capacity = size_t(1) << 15);  // 4.4 min at 125 Hz

  // Pipeline thread.
  void onDeviceInfo(const DeviceInfo& info) override;
  void onSensorFrame(const SensorFrame& f) override;

  // SampleSource, any thread.
  std::vector<std::string> sampleChannels() const override;
  bool samples(const std::string& channel, std::vector<double>& out,
               double& rate_hz) const override;

  static constexpr int kPerBoard = 10;  // gyr xyz, acc xyz, mag xyz, temp

 private:
  mutable std::mutex mu_;
  size_t cap_;
  int boards_ = 0;
  double rate_hz_ = 0;
  std::vector<float> data_;  // [slot][channel]
  size_t head_ = 0, filled_ = 0;
};

}  // namespace rimu::station
