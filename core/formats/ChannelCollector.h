// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Decoded frames -> one column of doubles per channel, on a regular time grid
// with NaN where a sample is missing, for the Allan engine and other
// per-channel analyses.
//
// Channels are named as the CSV columns of FrameTable.h (b1.gyr.x ...,
// stim.gyr.x / stim.dang.x ..., ahrs.heading ..., imu.gyr.x ...) and selected
// by comma-separated globs ('*' any run of characters, '?' one character),
// e.g. "b*.gyr.*,stim.gyr.*". The default selection is every rate channel:
// "*.gyr.*,*.acc.*,*.dang.*,*.dvel.*".
//
// Each source has its own time grid: cube boards (one sample per sensor
// frame), the STIM300 (one per datagram) and the AHRS (one per sample), the
// generic IMU CSV (one per row). The grid step is the nominal period: the
// CollectorOptions rate if given, else DEVICE_INFO's rate (boards and a
// STIM300 triggered by the cube) or AHRS rate, else the median step of the
// source's first 16 time stamps. A sample goes to slot
// round((t - t_first) / period); slots that no sample fills are NaN (a gap:
// lost packets, reconnects), so nothing is ever joined. A sample whose slot
// is not after the previous one (time going back, a duplicate) is dropped and
// counted. A jump over max_gap_s ends that source's columns (counted, with a
// warning), so a corrupt time stamp cannot allocate without bound.
// skip_s drops every sample before t_first + skip_s, t_first being the
// first time stamp of the recording (any source).

#include <cstdint>
#include <string>
#include <vector>

#include "common/Result.h"
#include "formats/CompactSamples.h"
#include "protocol/Frames.h"

namespace rimu::formats {

// Glob matching for channel names: '*' matches any run of characters
// (including '.'), '?' exactly one.
bool globMatch(const std::string& pattern, const std::string& name);
// "a*,b.?.x" -> {"a*", "b.?.x"}; spaces around patterns are dropped. An
// empty list or an empty pattern is an Error.
Result<std::vector<std::string>> parseGlobs(const std::string& list);

inline constexpr const char* kDefaultRateChannels = "*.gyr.*,*.acc.*,*.dang.*,*.dvel.*";

struct CollectorOptions {
  std::string channels = kDefaultRateChannels;  // comma-separated globs
  double skip_s = 0;                            // drop the first skip_s seconds
  double rate_hz = 0;                           // nominal rate of every source; 0: from the stream
  double max_gap_s = 86400;                     // a larger time jump ends the source
};

struct Column {
  std::string name;            // b1.gyr.x
  std::string unit;            // SI unit of the values: rad/s, m/s^2, rad, m/s, uT, degC, deg
  double rate_hz = 0;          // grid rate (tau0 = 1 / rate_hz)
  double t0_s = 0;             // time of values[0]
  // NaN = missing. Cube boards' gyroscope, accelerometer and magnetometer
  // axes are kept as their LSB counts (exact, 6-9 bits a sample at rest:
  // formats/CompactSamples.h), so memory grows with the channels and the
  // duration at a fraction of the doubles' 8 bytes a sample.
  CompactSamples values;
  uint64_t missing = 0;        // NaN slots inserted for missing samples
};

class ChannelCollector : public FrameSink {
 public:
  // Invalid globs are reported by finish() (and valid() below).
  explicit ChannelCollector(CollectorOptions opt);
  ~ChannelCollector() override;
  ChannelCollector(const ChannelCollector&) = delete;
  ChannelCollector& operator=(const ChannelCollector&) = delete;

  void onDeviceInfo(const DeviceInfo& info) override;
  void onSensorFrame(const SensorFrame& f) override;
  void onStimSample(const StimSample& s) override;
  void onAhrsSample(const AhrsSample& a) override;
  void onImuSample(const ImuSample& s) override;
  void onFusedSample(const FusedSample& s) override;

  // End of input: flushes what is held; Error if the globs are invalid, no
  // channel of the stream matches them, or no sample was left after skip_s.
  Status finish();

  // Selected columns, in stream order (valid after finish()).
  const std::vector<Column>& columns() const { return columns_; }
  std::vector<Column>& columns() { return columns_; }
  // Every channel name the stream offered, in stream order.
  const std::vector<std::string>& available() const { return available_; }
  uint64_t droppedOutOfOrder() const { return dropped_; }
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  struct Source;
  Source& source(int which, const std::vector<std::string>& names,
                 const std::vector<std::string>& units, double nominal_hz,
                 const std::vector<double>& lsb = {});
  void add(Source& s, double t, const double* v);
  void place(Source& s, double t, const double* v);
  void settle(Source& s);

  CollectorOptions opt_;
  std::vector<std::string> globs_;
  std::string globError_;
  DeviceInfo info_;
  bool haveInfo_ = false;
  bool haveT0_ = false;
  double t0_ = 0;
  std::vector<Source*> sources_;  // owned
  std::vector<double> row_;       // scratch: one cube frame's values
  std::vector<Column> columns_;
  std::vector<std::string> available_;
  std::vector<std::string> warnings_;
  uint64_t dropped_ = 0;
};

}  // namespace rimu::formats
