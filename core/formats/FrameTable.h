// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Decoded frames as a table: `t_s,seq` then the channel columns, one row per
// sensor frame (cube streams), per datagram (raw STIM300) or per line
// (generic CSV). Reference values (stim.*, ahrs.*) are repeated from their
// latest sample and empty before the first; NaN is written as an empty field.
// Numbers are written in the shortest form that reads back to the same double.

#include <cstdio>
#include <string>
#include <vector>

#include "common/Result.h"
#include "protocol/Frames.h"

namespace rimu::formats {

// The channel names of a cube stream described by `info` (b1.gyr.x ... then
// stim.* if a STIM300 is attached, then ahrs.*).
std::vector<std::string> cubeChannelNames(const DeviceInfo& info);
std::vector<std::string> stimChannelNames(bool increments_gyr, bool increments_acc, bool incl);
std::vector<std::string> imuChannelNames();
// fused.gyr.x ... fused.acc.z, fused.mag.x ... fused.mag.z (body frame).
std::vector<std::string> fusedChannelNames();

class CsvFrameWriter : public FrameSink {
 public:
  // `out` may be nullptr: then nothing is written or formatted, rows are
  // only counted (statistics-only decode).
  explicit CsvFrameWriter(std::FILE* out);
  void onDeviceInfo(const DeviceInfo& info) override;
  void onSensorFrame(const SensorFrame& f) override;
  void onStimSample(const StimSample& s) override;
  void onAhrsSample(const AhrsSample& a) override;
  void onImuSample(const ImuSample& s) override;
  // A table of fused samples (`rimu fuse --csv`): t_s,seq,fused.gyr.x ...
  // fused.mag.z, when fused samples are the first thing the writer sees.
  void onFusedSample(const FusedSample& s) override;
  const std::vector<std::string>& columns() const { return columns_; }
  uint64_t rows() const { return rows_; }
  // Rows are written in 64 KiB batches: flush() writes the rest and flushes
  // the FILE; a write error (disk full, closed pipe) becomes an Error.
  Status flush(const std::string& what);

 private:
  enum class Mode { None, Cube, Stim, Imu, Fused };
  void begin(Mode m, std::vector<std::string> cols);
  void num(double v);
  void rowStart(double t_s, uint64_t seq);  // "t_s,seq"
  void endRow();
  void stimFields(const StimSample& s);

  // The shortest text of recently written values, by their bits: a cube's
  // values are counts times an LSB and repeat (an axis at rest spans a few
  // dozen counts), so most fields are a copy instead of a to_chars.
  struct Cached {
    uint64_t bits = 0;
    char text[31] = {};
    uint8_t len = 0;
  };
  std::vector<Cached> cache_;

  std::FILE* out_;
  Mode mode_ = Mode::None;
  std::vector<std::string> columns_;
  std::string line_;  // rows not yet written: line_[0 .. pos_), room beyond
  size_t pos_ = 0;
  uint64_t rows_ = 0;
  bool haveInfo_ = false;
  DeviceInfo info_;
  bool haveStim_ = false, haveAhrs_ = false;
  StimSample stim_;
  AhrsSample ahrs_;
  bool stimCols_ = false, ahrsCols_ = false, stimIncl_ = true;
  bool failed_ = false;
};

}  // namespace rimu::formats
