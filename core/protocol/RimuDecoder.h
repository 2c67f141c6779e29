// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Decoder of the RIMU wire protocol v1 (docs/protocol.md): live serial bytes
// and recorded files go through this one code path.
//
// Framing rules, as counted in DecodeStats:
// - Packets are COBS-encoded and end with 0x00. The bytes before the first
//   0x00 of a stream may be the tail of a packet (a recording that starts
//   mid-packet): if they are not a valid packet they count as skipped bytes,
//   never as a CRC error.
// - A chunk between delimiters that is not valid COBS, or decodes to fewer
//   than 20 bytes (header + CRC), counts as skipped bytes (garbage).
// - A valid COBS chunk of >= 20 bytes is a packet: if its CRC fails it is a
//   CRC error and nothing of it is used.
// - A chunk longer than the largest legal packet is dropped as skipped bytes
//   as soon as it exceeds that size: memory stays bounded on endless garbage.
// - An unterminated chunk at the end of input is `truncated`.
// - CRC fine but the packet inconsistent (length field, board count,
//   sensitivities, inner STIM300 CRC) counts as `malformed`.
// - Known version, unknown type: `unknown_packets`, skipped. A version other
//   than 1 counts as unknown too.
// - seq must advance by one per packet; otherwise `gaps` (and
//   `lost_packets` += the number missing).
// Data packets that arrive before the first DEVICE_INFO are held (up to
// Options::max_held_packets, oldest dropped first, counted in held_dropped)
// and decoded once it arrives: scaling is never guessed.

#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "protocol/Frames.h"
#include "protocol/Stim300.h"

namespace rimu {

// A host -> device command as the device (or the simulator) receives it.
struct Command {
  uint8_t type = 0;
  uint32_t seq = 0;
  uint64_t t_us = 0;
  std::vector<uint8_t> args;
};

// The SI value of one LSB of a board's gyroscope (rad/s), accelerometer
// (m/s^2) and magnetometer (uT) from DEVICE_INFO's sensitivities: every value
// decodeSensorFrame emits is exactly double(count) * lsb (formats/CompactSamples.h
// stores the counts).
struct BoardLsb {
  double gyr_radps = 0, acc_mps2 = 0, mag_uT = 0;
};
BoardLsb boardLsb(const BoardInfo& bi);

class RimuDecoder : public Decoder {
 public:
  struct Options {
    size_t max_held_packets = 2048;  // ~16 s at 125 Hz with references
    bool accept_commands = false;    // true on the device side: commands go to the handler
  };
  RimuDecoder();
  explicit RimuDecoder(Options opt);
  ~RimuDecoder() override;

  void feed(const uint8_t* data, size_t n, FrameSink& sink) override;
  void finish(FrameSink& sink) override;
  void discontinuity() override;

  // The latest DEVICE_INFO, if one arrived.
  const DeviceInfo* deviceInfo() const { return info_ ? &*info_ : nullptr; }
  void setCommandHandler(std::function<void(const Command&)> handler) {
    onCommand_ = std::move(handler);
  }

  // What decoding the bytes so far hands to the next ones: everything but
  // the counters. Two decoders with equal carries decode whatever follows
  // alike, which is how RecordingReader's split decode checks its seam.
  struct Carry {
    bool synced = false, discarding = false;
    uint64_t discard_count = 0;
    std::vector<uint8_t> pending;
    bool have_seq = false;
    uint32_t last_seq = 0;
    std::optional<DeviceInfo> info;
    std::deque<std::vector<uint8_t>> held;
    std::array<uint8_t, kMaxBoards> seen{};
    std::optional<stim300::Stim300Decoder::Carry> stim;
    bool operator==(const Carry&) const = default;
  };
  Carry carry() const;
  // The counters (and the first problem) set to `s`: zero at a split
  // decode's seam, the two halves' sum at its end.
  void setStats(const DecodeStats& s) { stats_ = s; }

 private:
  void chunk(const uint8_t* p, size_t n, FrameSink& sink);
  void packet(const uint8_t* p, size_t n, FrameSink& sink);
  void dispatch(const uint8_t* p, size_t n, FrameSink& sink);
  bool decodeDeviceInfo(const uint8_t* p, size_t n, DeviceInfo& out);
  void decodeSensorFrame(const uint8_t* p, size_t n, FrameSink& sink);
  void decodeStim(const uint8_t* p, size_t n, FrameSink& sink);
  void decodeAhrs(const uint8_t* p, size_t n, FrameSink& sink);
  void decodeAck(const uint8_t* p, size_t n, FrameSink& sink);
  void decodeEvent(const uint8_t* p, size_t n, FrameSink& sink);
  void decodeFused(const uint8_t* p, size_t n, FrameSink& sink);
  void decodeLinkStats(const uint8_t* p, size_t n, FrameSink& sink);
  void malformed(const char* what, uint32_t seq);

  Options opt_;
  std::vector<uint8_t> pending_;  // encoded bytes of an unfinished chunk
  std::vector<uint8_t> decoded_;  // scratch for COBS output
  bool synced_ = false;           // a delimiter has been seen
  bool discarding_ = false;       // inside an oversized chunk
  uint64_t discard_count_ = 0;
  bool have_seq_ = false;
  uint32_t last_seq_ = 0;
  std::optional<DeviceInfo> info_;
  std::deque<std::vector<uint8_t>> held_;
  SensorFrame frame_;
  std::array<uint8_t, kMaxBoards> seen_{};  // fresh bits ever seen per board
  std::unique_ptr<stim300::Stim300Decoder> stim_;
  std::function<void(const Command&)> onCommand_;
};

}  // namespace rimu
