// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Sensonor STIM300 datagrams (datasheet TS1524 rev.31, section 5.5 and 7.5;
// facts collected in docs/research notes): identifiers, layouts, scaling,
// CRC-32/MPEG-2 with dummy-byte padding, status bits. Decoder for raw byte
// streams as the unit sends them, and an encoder used by the simulator.

#include <cstddef>
#include <cstdint>
#include <string>

#include "protocol/Frames.h"

namespace rimu::stim300 {

// Output units, as the configuration datagram codes them (TS1524 7.5.2.2).
enum class GyroUnit : uint8_t { Rate = 0, Increment = 1, AverageRate = 2, Integrated = 3 };
enum class AccUnit : uint8_t {
  Acceleration = 0,        // g
  Increment = 1,           // m/s per sample
  AverageAcceleration = 2, // g
  IntegratedGs = 3,        // g*s
  IntegratedMps = 4,       // m/s
};

struct Config {
  int acc_range_g = 10;  // 5, 10, 30 or 80
  GyroUnit gyro_unit = GyroUnit::Rate;
  AccUnit acc_unit = AccUnit::Acceleration;
  AccUnit incl_unit = AccUnit::Acceleration;
  bool crlf = false;  // decoding accepts CR LF after any datagram regardless
};

// The clusters a normal-mode identifier carries.
struct Layout {
  bool valid = false;
  bool acc = false, incl = false, temp = false;
  bool aux = false;  // PPS (0xF0-0xF7) or AUX (0x98-0x9C, 0xAD-0xAF) field
  bool pps = false;  // true for the PPS family
  size_t length = 0;  // bytes on the wire, ID .. CRC, without CR LF
};
Layout layoutFor(uint8_t id);

// CRC-32/MPEG-2 (poly 0x04C11DB7, init 0xFFFFFFFF, no reflection, no final
// XOR) over `n` bytes followed by (-n mod 4) zero dummy bytes, as TS1524
// 5.5.7 prescribes.
uint32_t datagramCrc(const uint8_t* p, size_t n);

enum class ParseResult { Ok, UnknownId, BadLength, BadCrc };

// Parses one complete normal-mode datagram (ID .. CRC, no CR LF) into SI
// units. t_s and seq are left for the caller.
ParseResult parseDatagram(const uint8_t* p, size_t n, const Config& cfg, StimSample& out);

// Raw STIM300 byte stream -> StimSample. A datagram is accepted only when ID,
// expected length and CRC all check out; after a failure the search moves on
// by one byte. The configuration datagram (0xBC/0xBD), when present, sets
// range and units; otherwise the Config given here applies. Time comes from
// the unwrapped sample counter (2000 counts per second).
class Stim300Decoder : public Decoder {
 public:
  explicit Stim300Decoder(Config cfg = {});
  void feed(const uint8_t* data, size_t n, FrameSink& sink) override;
  void finish(FrameSink& sink) override;
  const Config& config() const;
  bool sawConfigDatagram() const;

 private:
  struct Impl;
  std::shared_ptr<Impl> d_;
};

// Values for one datagram, in SI units (rad/s or rad; m/s^2 or m/s), as the
// encoder needs them. Fields of absent clusters are ignored.
struct DatagramValues {
  Vec3 gyr{0, 0, 0}, acc{0, 0, 0}, incl{0, 0, 0};
  std::array<double, 9> temp_degC{};  // gyro xyz, acc xyz, incl xyz
  double aux = 0;
  uint8_t gyr_status = 0, acc_status = 0, incl_status = 0, temp_status = 0, aux_status = 0;
  uint8_t counter = 0;
  uint16_t latency_us = 0;
};

// Encodes a normal-mode datagram with quantisation to the LSB and saturation
// at the 24-bit limits; returns bytes written (0 if `cap` is too small or the
// id is unknown). CR LF is appended when cfg.crlf.
size_t encodeDatagram(uint8_t id, const Config& cfg, const DatagramValues& v, uint8_t* out,
                      size_t cap);
// Encodes a configuration datagram (0xBC, or 0xBD when cfg.crlf) that a
// decoder reads back as `cfg`.
size_t encodeConfigDatagram(const Config& cfg, uint8_t* out, size_t cap);

}  // namespace rimu::stim300
