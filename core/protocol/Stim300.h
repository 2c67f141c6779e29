// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Sensonor STIM300 datagrams (datasheet TS1524 rev.31, section 5.5 and 7.5;
// facts collected in the research note hardware.md section 1): identifiers,
// layouts, scaling, CRC-32/MPEG-2 with dummy-byte padding, status bits.
// Decoder for raw byte streams as the unit sends them, and an encoder used by
// the simulator.

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/Result.h"
#include "protocol/Frames.h"

namespace rimu::stim300 {

// Longest datagram on the wire without CR LF: 0xF7 (TS1524 Table 5-20).
inline constexpr size_t kMaxDatagramLength = 63;
// Shortest normal-mode datagram: 0x90.
inline constexpr size_t kMinDatagramLength = 18;
// The sample counter counts the internal 2 kHz samples (TS1524 5.5.4).
inline constexpr double kCounterHz = 2000.0;
// Standard gravity, also used inside the STIM300 (TS1524 7.5.2.2).
inline constexpr double kG0 = 9.80665;

// Output units, as the configuration datagram codes them (TS1524 7.5.2.2).
enum class GyroUnit : uint8_t { Rate = 0, Increment = 1, AverageRate = 2, Integrated = 3 };
enum class AccUnit : uint8_t {
  Acceleration = 0,         // g
  Increment = 1,            // m/s per sample
  AverageAcceleration = 2,  // g
  IntegratedGs = 3,         // g*s
  IntegratedMps = 4,        // m/s
};

struct Config {
  int acc_range_g = 10;  // 5, 10, 30 or 80
  GyroUnit gyro_unit = GyroUnit::Rate;
  AccUnit acc_unit = AccUnit::Acceleration;
  AccUnit incl_unit = AccUnit::Acceleration;
  bool crlf = false;  // decoding accepts CR LF after any datagram regardless
  // Filled from / written to the configuration datagram; the decoder accepts
  // every normal-mode identifier whatever these say.
  uint8_t datagram_id = 0xA7;  // normal-mode identifier the unit is set to send
  int sample_rate_hz = 125;    // 125, 250, 500, 1000, 2000; 0 = external trigger
  bool operator==(const Config&) const = default;
};

// The clusters a normal-mode identifier carries.
struct Layout {
  bool valid = false;
  bool acc = false, incl = false, temp = false;
  bool aux = false;   // PPS (0xF0-0xF7) or AUX (0x98-0x9C, 0xAD-0xAF) field
  bool pps = false;   // true for the PPS family
  size_t length = 0;  // bytes on the wire, ID .. CRC, without CR LF
};
Layout layoutFor(uint8_t id);

// Wire length (ID .. CRC) of a special datagram: part number 0xB1/0xB3,
// serial number 0xB5/0xB7, configuration 0xBC/0xBD, bias trim 0xD1/0xD2,
// extended error 0xBE/0xBF (TS1524 5.5.1-5.5.6); 0 for any other byte.
size_t specialDatagramLength(uint8_t id);

// Plain CRC-32/MPEG-2 (poly 0x04C11DB7, init 0xFFFFFFFF, no reflection, no
// final XOR) over exactly `n` bytes. crc32Mpeg2("123456789") == 0x0376E6E7.
uint32_t crc32Mpeg2(const uint8_t* p, size_t n);

// CRC-32/MPEG-2 over `n` bytes followed by (-n mod 4) zero dummy bytes, as
// TS1524 5.5.7 prescribes (the dummies are never sent).
uint32_t datagramCrc(const uint8_t* p, size_t n);

enum class ParseResult { Ok, UnknownId, BadLength, BadCrc };

// A normal-mode datagram as integers, before scaling.
struct RawDatagram {
  uint8_t id = 0;
  std::array<int32_t, 3> gyr{}, acc{}, incl{};  // int24
  std::array<int16_t, 9> temp{};                // gyro xyz, acc xyz, incl xyz
  int32_t aux = 0;                              // int24 PPS / AUX field
  uint8_t gyr_status = 0, acc_status = 0, incl_status = 0;
  std::array<uint8_t, 3> temp_status{};  // gyro, acc, incl temperature status
  uint8_t aux_status = 0;
  uint8_t counter = 0;
  uint16_t latency_us = 0;
  bool operator==(const RawDatagram&) const = default;
};

// Checks ID, length (exact, without CR LF) and CRC, then reads the fields.
ParseResult parseRaw(const uint8_t* p, size_t n, RawDatagram& out);

// Parses one complete normal-mode datagram (ID .. CRC, no CR LF) into SI
// units; t_s and seq are left for the caller. Rates: rad/s, m/s^2.
// Incremental outputs: rad and m/s per sample. Integrated outputs: the
// integrated value itself (rad, m/s; wrapped as the unit sends it) with the
// output kind Increment; Stim300Decoder turns them into per-sample
// increments. Clusters whose status byte is non-zero are flagged invalid
// (values kept); a temperature triple or PPS/AUX field whose status byte is
// non-zero is NaN.
ParseResult parseDatagram(const uint8_t* p, size_t n, const Config& cfg, StimSample& out);

// Scaling of a RawDatagram (what parseDatagram does after parseRaw).
void scaleDatagram(const RawDatagram& raw, const Config& cfg, StimSample& out);

// Raw STIM300 byte stream -> StimSample. Rules (as counted in DecodeStats):
// - A datagram is accepted only when its ID is known, all of its expected
//   length has arrived and its CRC checks out; otherwise the search moves on
//   by one byte, which counts as one skipped byte.
// - crc_errors: a known ID with its full length but a wrong CRC that starts
//   right after an accepted datagram (and its optional CR LF), i.e. where the
//   next datagram was due. Elsewhere (while resynchronising in garbage) such a
//   candidate is just skipped bytes, so garbage is not reported as CRC errors.
// - CR LF right after an accepted datagram is consumed silently.
// - Special datagrams (part number, serial number, configuration, bias trim,
//   extended error) are recognised and skipped: not frames, not errors. The
//   configuration datagram sets range, units and CR LF flag (sawConfigDatagram);
//   one with codes this decoder does not know counts as malformed and is
//   ignored.
// - t_s is the unwrapped 8-bit sample counter / 2000 Hz (no latency
//   correction: latency_s is given separately); seq is the index of the
//   emitted datagram, from 0.
// - gaps: the counter step differs from the established step (two equal
//   consecutive steps establish it; steps of 4 and more tolerate jitter of
//   step/4, since an external trigger is not locked to the 2 kHz sampling).
//   lost_packets += round(step / established) - 1. Two equal consecutive steps
//   that differ from the established one re-establish it (rate change: 1 gap).
// - Integrated outputs are differenced against the previous accepted datagram
//   in raw counts modulo 2^24, which undoes the wrap-around ([-4, 4) deg,
//   +-1/2/4/16 m/s, +-0.25 m/s for the inclinometer); the first datagram (and
//   the first after a configuration change) has no reference: that cluster is
//   NaN and flagged invalid (not counted as invalid_samples).
// - invalid_samples: datagrams with any non-zero status byte (emitted, the
//   cluster flagged invalid).
// - finish(): the carried-over tail is scanned knowing the input ended; a
//   known ID whose datagram runs past the end counts truncated (once) and its
//   bytes as skipped.
// - Memory: at most kMaxDatagramLength bytes are carried between feeds; the
//   working buffer never exceeds kWorkBytes + kMaxDatagramLength.
class Stim300Decoder : public Decoder {
 public:
  static constexpr size_t kWorkBytes = 4096;
  explicit Stim300Decoder(Config cfg = {});
  ~Stim300Decoder() override;
  Stim300Decoder(Stim300Decoder&&) noexcept;
  Stim300Decoder& operator=(Stim300Decoder&&) noexcept;
  void feed(const uint8_t* data, size_t n, FrameSink& sink) override;
  void finish(FrameSink& sink) override;
  const Config& config() const;
  bool sawConfigDatagram() const;
  uint64_t specialDatagrams() const;  // part/serial/config/bias/error datagrams seen
  size_t bufferedBytes() const;       // carried over to the next feed
  size_t bufferCapacity() const;      // allocated working buffer
  // What decoding the bytes so far hands to the next ones, but for the
  // counters, the byte offset and the datagram clock (t_s, seq), which a
  // RIMU stream's packets set: two decoders with equal carries emit the same
  // samples for the same following packets (RecordingReader's split decode).
  struct Carry {
    Config cfg;
    bool saw_cfg = false;
    std::vector<uint8_t> buf;
    bool expect_crlf = false, due = false, truncated_seen = false;
    bool have_counter = false;
    uint8_t last_counter = 0;
    int established = -1, last_step = -1;
    std::array<bool, 3> have_ref{};
    std::array<std::array<int32_t, 3>, 3> ref{};
    bool operator==(const Carry&) const = default;
  };
  Carry carry() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> d_;
};

// Values for one datagram, in SI units (rad/s or rad; m/s^2 or m/s), as the
// encoder needs them. Fields of absent clusters are ignored. For integrated
// units give the integrated value (rad, m/s); it is wrapped like the unit
// does. aux: PPS time since the pulse [s] or AUX voltage [V].
struct DatagramValues {
  Vec3 gyr{0, 0, 0}, acc{0, 0, 0}, incl{0, 0, 0};
  std::array<double, 9> temp_degC{};  // gyro xyz, acc xyz, incl xyz
  double aux = 0;
  uint8_t gyr_status = 0, acc_status = 0, incl_status = 0, temp_status = 0, aux_status = 0;
  uint8_t counter = 0;
  uint16_t latency_us = 0;
};

// Quantises values to a RawDatagram (rounding to the nearest LSB, saturating
// at the int24 / int16 limits, wrapping integrated outputs).
RawDatagram quantise(uint8_t id, const Config& cfg, const DatagramValues& v);

// Writes a RawDatagram (ID .. CRC, plus CR LF when `crlf`); returns the bytes
// written, 0 if `cap` is too small or the id is unknown.
size_t encodeRaw(const RawDatagram& raw, bool crlf, uint8_t* out, size_t cap);

// Encodes a normal-mode datagram with quantisation to the LSB and saturation
// at the 24-bit limits; returns bytes written (0 if `cap` is too small or the
// id is unknown). CR LF is appended when cfg.crlf.
size_t encodeDatagram(uint8_t id, const Config& cfg, const DatagramValues& v, uint8_t* out,
                      size_t cap);
// Encodes a configuration datagram (0xBC, or 0xBD when cfg.crlf; 26 bytes,
// plus CR LF when cfg.crlf) that a decoder reads back as `cfg`. Returns the
// bytes written, 0 if `cap` is too small or cfg holds a value the datagram
// cannot code.
size_t encodeConfigDatagram(const Config& cfg, uint8_t* out, size_t cap);

// Reads a configuration datagram (ID .. CRC, no CR LF): `base` with the
// fields the datagram codes replaced; the Error names the byte and the code.
Result<Config> parseConfigDatagram(const uint8_t* p, size_t n, const Config& base = {});

}  // namespace rimu::stim300
