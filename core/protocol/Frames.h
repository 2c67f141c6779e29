// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The time-stamped frames every decoder produces, in SI units.
//
// Units inside RIMU: rad/s, m/s^2, microtesla (uT: the field is ~50 uT, a
// tesla would give unreadable numbers), degrees Celsius, seconds. Board values
// are in each board's own sensor axes; mounting rotations are applied later,
// by fusion. `t_s` is always the device's clock in seconds (never arrival
// time). Channel names, used by CSV output and plots, are
// `<source>.<sensor>.<axis>` (see channelNames() in FrameTable.h):
//   source  b1..bN (cube boards), stim (STIM300), ahrs (AHRS reference),
//           imu (a generic single-IMU file), later fused
//   sensor  gyr, acc, mag, temp (no axis), incl (STIM300 inclinometer),
//           dang / dvel (STIM300 incremental angle [rad] / velocity [m/s])
//   axis    x, y, z; AHRS angles are ahrs.heading, ahrs.pitch, ahrs.roll [deg]

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "protocol/rimu_protocol.h"

namespace rimu {

using Vec3 = std::array<double, 3>;
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr Vec3 kNaN3{kNaN, kNaN, kNaN};
inline constexpr int kMaxBoards = RIMU_MAX_BOARDS;

// Bits of BoardSample::status, identical to the wire's RIMU_ST_* bits.
enum BoardStatus : uint8_t {
  kGyrFresh = RIMU_ST_GYR_FRESH,
  kAccFresh = RIMU_ST_ACC_FRESH,
  kMagFresh = RIMU_ST_MAG_FRESH,
  kTempFresh = RIMU_ST_TEMP_FRESH,
  kGyrClip = RIMU_ST_GYR_CLIP,
  kAccClip = RIMU_ST_ACC_CLIP,
  kMagClip = RIMU_ST_MAG_CLIP,
  kBoardError = RIMU_ST_ERROR,
};

// One cube board in one frame. Values that are not fresh hold the latest
// sample (magnetometer and temperature update slower than the frame rate);
// NaN until a first sample exists or while the board reports an error.
struct BoardSample {
  Vec3 gyr_radps = kNaN3;
  Vec3 acc_mps2 = kNaN3;
  Vec3 mag_uT = kNaN3;  // magnetometer axes (on the SensorTile they differ from acc/gyr)
  double temp_degC = kNaN;
  uint8_t status = 0;
  bool has(BoardStatus bit) const { return (status & bit) != 0; }
};

struct SensorFrame {
  double t_s = 0;
  uint64_t t_us = 0;
  uint32_t seq = 0;
  int n_boards = 0;
  std::array<BoardSample, kMaxBoards> boards{};
};

struct BoardInfo {
  std::string serial;
  int face = RIMU_FACE_UNKNOWN;
  double acc_fs_g = 0, gyr_fs_dps = 0, mag_fs_gauss = 0;
  int filter_code = 0;
  double mag_rate_hz = 0, temp_rate_hz = 0;
  double acc_mg_per_lsb = 0, gyr_mdps_per_lsb = 0, mag_mgauss_per_lsb = 0;
  double temp_lsb_per_degC = 0, temp_offset_degC = 0;
  bool operator==(const BoardInfo&) const = default;
};

struct DeviceInfo {
  double t_s = 0;
  uint32_t seq = 0;
  int fw_major = 0, fw_minor = 0, fw_patch = 0;
  std::string fw_build, device_serial;
  double rate_hz = 0;
  uint32_t flags = 0;  // RIMU_INFO_*
  int stim_acc_range_g = 0;
  int stim_gyro_mode = 0, stim_acc_mode = 0;
  double ahrs_rate_hz = 0;
  std::vector<BoardInfo> boards;
  bool hasStim() const { return (flags & RIMU_INFO_HAS_STIM300) != 0; }
  bool hasAhrs() const { return (flags & RIMU_INFO_HAS_AHRS) != 0; }
  bool operator==(const DeviceInfo&) const = default;
};

// STIM300 output kinds (datasheet TS1524 7.5.2.2). Rate and average rate are
// delivered as rates (rad/s, m/s^2); incremental and integrated outputs as the
// per-sample increment (rad, m/s), the integrated ones differenced with their
// wrap-around undone.
enum class StimOutput : uint8_t { Rate, Increment };

struct StimSample {
  double t_s = 0;
  uint32_t seq = 0;        // packet seq (RIMU stream) or datagram index (raw stream)
  uint8_t id = 0;          // datagram identifier (0x90..0xA7, 0xF0..0xF7, 0x98..0xAF)
  uint8_t counter = 0;     // STIM300 sample counter (2 kHz internal samples, mod 256)
  double latency_s = 0;    // datagram latency field
  StimOutput gyr_output = StimOutput::Rate, acc_output = StimOutput::Rate,
             incl_output = StimOutput::Rate;
  Vec3 gyr = kNaN3;        // rad/s, or rad per sample
  Vec3 acc = kNaN3;        // m/s^2, or m/s per sample (NaN if the datagram has none)
  Vec3 incl = kNaN3;       // m/s^2, or m/s per sample
  std::array<double, 9> temp_degC{kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN};
                           // gyro x,y,z, acc x,y,z, incl x,y,z
  double aux = kNaN;       // PPS (s since pulse) or AUX (V) field when present
  uint8_t gyr_status = 0, acc_status = 0, incl_status = 0;
  bool gyr_valid = false, acc_valid = false, incl_valid = false;  // status bits clear
  double meanGyroTempDegC() const;
};

struct AhrsSample {
  double t_s = 0;
  uint32_t seq = 0;
  double heading_deg = kNaN, pitch_deg = kNaN, roll_deg = kNaN;
  Vec3 mag_uT = kNaN3;
  uint8_t status = 0;  // bit0 attitude valid, bit1 field valid
};

// One sample of a generic single IMU (CSV files). Absent channels are NaN.
struct ImuSample {
  double t_s = 0;
  uint64_t index = 0;  // row number among the data rows, from 0
  Vec3 gyr_radps = kNaN3;
  Vec3 acc_mps2 = kNaN3;
  Vec3 mag_uT = kNaN3;
  double temp_degC = kNaN;
};

struct Ack {
  double t_s = 0;
  uint32_t seq = 0;
  uint8_t cmd_type = 0;
  uint32_t cmd_seq = 0;
  uint8_t status = 0;
  std::vector<uint8_t> data;
};

// One fused sample of the redundant IMU (core/fusion/Fuser.h), body frame,
// SI units; channel names fused.gyr.x ... fused.mag.z. A channel no board
// could contribute to is NaN. used[sensor][body axis] has bit b set when
// board b (0-based, DEVICE_INFO order) took part; sensor 0 gyr, 1 acc, 2 mag.
struct FusedSample {
  double t_s = 0;
  uint32_t seq = 0;
  Vec3 gyr_radps = kNaN3;
  Vec3 acc_mps2 = kNaN3;
  Vec3 mag_uT = kNaN3;
  std::array<std::array<uint32_t, 3>, 3> used{};
};

// The device's own fused IMU (FUSED packet, docs/protocol.md section 5a): the
// body-frame fusion the firmware computed from the sensor frame `frame_seq`,
// float32 on the wire; `fused` as FusedSample (its seq = frame_seq).
struct DeviceFused {
  uint32_t seq = 0;          // the FUSED packet's own seq
  uint32_t weights_crc = 0;  // CRC-32 of the weight table used; 0: equal weights
  FusedSample fused;
};
// The device's output FIFO counters (LINK_STATS packet, docs/protocol.md section 5b).
struct LinkStats {
  double t_s = 0;
  uint32_t seq = 0;
  uint32_t dropped_packets = 0, dropped_bytes = 0, sent_packets = 0;
  uint32_t fifo_bytes = 0, fifo_high_water = 0;
};
struct DeviceEvent {
  double t_s = 0;
  uint32_t seq = 0;
  int severity = 0;
  std::string text;
};

// Receives what a decoder produces. Callbacks run on the decoder's thread;
// references are valid only for the duration of the call.
class FrameSink {
 public:
  virtual ~FrameSink() = default;
  virtual void onDeviceInfo(const DeviceInfo&) {}
  virtual void onSensorFrame(const SensorFrame&) {}
  virtual void onStimSample(const StimSample&) {}
  virtual void onAhrsSample(const AhrsSample&) {}
  virtual void onImuSample(const ImuSample&) {}
  virtual void onAck(const Ack&) {}
  virtual void onEvent(const DeviceEvent&) {}
  virtual void onFusedSample(const FusedSample&) {}
  virtual void onDeviceFused(const DeviceFused&) {}
  virtual void onLinkStats(const LinkStats&) {}
};

// What a decoder counted. The CLI prints the first six as
// `frames=N crc_errors=N gaps=N skipped_bytes=N unknown_packets=N truncated=N`.
struct DecodeStats {
  uint64_t frames = 0;           // sensor frames / datagrams / data rows emitted
  uint64_t crc_errors = 0;       // packets whose CRC failed
  uint64_t gaps = 0;             // discontinuities in the sequence counter
  uint64_t skipped_bytes = 0;    // bytes that belonged to no valid packet
  uint64_t unknown_packets = 0;  // valid packets of a type this decoder does not know
  uint64_t truncated = 0;        // an unterminated packet at the end of input
  uint64_t lost_packets = 0;     // packets missing according to the counter
  uint64_t malformed = 0;        // CRC fine but contents inconsistent (length, range) / bad rows
  uint64_t held_dropped = 0;     // frames held before DEVICE_INFO that did not fit the hold buffer
  uint64_t invalid_samples = 0;  // samples whose status marks them invalid (emitted, flagged)
  std::string first_problem;     // where the first malformed input was, for the user
};

// All decoders: bytes in, frames out, counters kept; any chunking of the input
// gives the same output. Bad input is counted, never fatal, except where a
// decoder cannot go on at all (a CSV without a usable header): then error()
// says why and feed() ignores the rest.
class Decoder {
 public:
  virtual ~Decoder() = default;
  virtual void feed(const uint8_t* data, size_t n, FrameSink& sink) = 0;
  virtual void finish(FrameSink& sink) = 0;  // end of input
  // The bytes that follow do not continue the previous ones (the link was
  // lost and is back, the port was reopened): a decoder drops what it holds
  // of an unfinished unit as skipped input and resynchronises, so a cut is
  // never counted as a damaged packet. Counters and sequence state are kept
  // (the packets lost meanwhile are a gap).
  virtual void discontinuity() {}
  const DecodeStats& stats() const { return stats_; }
  const std::string& error() const { return error_; }  // empty when fine

 protected:
  void noteProblem(const std::string& where) {
    if (stats_.first_problem.empty()) stats_.first_problem = where;
  }
  // A bad line of a text format: malformed, or truncated when it is the last
  // line and has no line end.
  void badLine(uint64_t number, bool terminated, const std::string& what) {
    if (terminated) {
      ++stats_.malformed;
      noteProblem("line " + std::to_string(number) + ": " + what);
    } else {
      ++stats_.truncated;
      noteProblem("line " + std::to_string(number) + ": " + what + " (last line, no line end)");
    }
  }
  DecodeStats stats_;
  std::string error_;
};

}  // namespace rimu
