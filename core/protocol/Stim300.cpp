// SPDX-License-Identifier: GPL-3.0-or-later
// STIM300 datagrams. Facts from the datasheet TS1524 rev.31 (section numbers
// below), collected in the research note hardware.md section 1. The configuration
// datagram layout (TS1524 5.5.3, Table 5-16) was cross-read from the public
// drivers cookednoodle/pystim300 and vortexntnu/stim300-driver; this code is
// our own.
#include "protocol/Stim300.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numbers>
#include <vector>

namespace rimu::stim300 {

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr int32_t kInt24Max = (1 << 23) - 1;
constexpr int32_t kInt24Min = -(1 << 23);

// ---------------------------------------------------------------- CRC ------
// CRC-32/MPEG-2, MSB first (TS1524 5.5.7): poly 0x04C11DB7, seed 0xFFFFFFFF,
// no reflection, no final XOR.
// t is the bytewise table; s[k] advances a byte followed by k zero bytes,
// for the four-bytes-at-a-time loop of crc32Mpeg2 (slicing-by-4, MSB first).
struct CrcTable {
  uint32_t t[256];
  uint32_t s[4][256];
  constexpr CrcTable() : t{}, s{} {
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i << 24;
      for (int k = 0; k < 8; ++k) c = (c & 0x80000000u) ? (c << 1) ^ 0x04C11DB7u : (c << 1);
      t[i] = c;
      s[0][i] = c;
    }
    for (int k = 1; k < 4; ++k)
      for (uint32_t i = 0; i < 256; ++i)
        s[k][i] = (s[k - 1][i] << 8) ^ t[s[k - 1][i] >> 24];
  }
};
constexpr CrcTable kCrc;

inline uint32_t crcUpdate(uint32_t c, uint8_t b) { return (c << 8) ^ kCrc.t[(c >> 24) ^ b]; }

// ----------------------------------------------------------- byte order ----
inline int32_t readI24(const uint8_t* p) {
  uint32_t v = (uint32_t(p[0]) << 16) | (uint32_t(p[1]) << 8) | uint32_t(p[2]);
  if (v & 0x800000u) v |= 0xFF000000u;
  return int32_t(v);
}
inline int16_t readI16(const uint8_t* p) { return int16_t(uint16_t((p[0] << 8) | p[1])); }
inline uint16_t readU16(const uint8_t* p) { return uint16_t((p[0] << 8) | p[1]); }
inline uint32_t readU32(const uint8_t* p) {
  return (uint32_t(p[0]) << 24) | (uint32_t(p[1]) << 16) | (uint32_t(p[2]) << 8) | uint32_t(p[3]);
}
inline void writeI24(uint8_t* p, int32_t v) {
  const auto u = uint32_t(v);
  p[0] = uint8_t(u >> 16);
  p[1] = uint8_t(u >> 8);
  p[2] = uint8_t(u);
}
inline void writeU16(uint8_t* p, uint16_t v) {
  p[0] = uint8_t(v >> 8);
  p[1] = uint8_t(v);
}
inline void writeU32(uint8_t* p, uint32_t v) {
  p[0] = uint8_t(v >> 24);
  p[1] = uint8_t(v >> 16);
  p[2] = uint8_t(v >> 8);
  p[3] = uint8_t(v);
}
// Sign-extends the low 24 bits: the difference of two wrapped int24 values.
inline int32_t wrap24(int64_t v) {
  auto u = uint32_t(uint64_t(v) & 0xFFFFFFu);
  if (u & 0x800000u) u |= 0xFF000000u;
  return int32_t(u);
}

// ------------------------------------------------------------- scaling -----
// LSB weights, TS1524 7.5.2.2 (hardware.md 1.5).
bool gyroIsIncrement(GyroUnit u) {
  // Codes 1 (incremental angle) and 3 (integrated angle); bit 3 of the code
  // (the "delayed" variants) is stripped before.
  return (uint8_t(u) & 1u) != 0;
}
bool gyroIsIntegrated(GyroUnit u) { return (uint8_t(u) & 3u) == 3u; }
bool accIsIncrement(AccUnit u) {
  return u == AccUnit::Increment || u == AccUnit::IntegratedGs || u == AccUnit::IntegratedMps;
}
bool accIsIntegrated(AccUnit u) {
  return u == AccUnit::IntegratedGs || u == AccUnit::IntegratedMps;
}

double gyroLsb(GyroUnit u) {
  // Rate / average rate: 2^-14 deg/s. Incremental / integrated angle: 2^-21 deg.
  return gyroIsIncrement(u) ? std::ldexp(kDegToRad, -21) : std::ldexp(kDegToRad, -14);
}

// Binary exponents of the accelerometer LSB per range: acceleration [g]
// 2^-20/-19/-18/-16 for 5/10/30/80 g, velocity [m/s or g*s] 2^-23/-22/-21/-19.
int accExponent(int range_g, bool increment) {
  switch (range_g) {
    case 5:
      return increment ? 23 : 20;
    case 30:
      return increment ? 21 : 18;
    case 80:
      return increment ? 19 : 16;
    default:
      return increment ? 22 : 19;  // 10 g, the factory default
  }
}

// Acc or incl: acceleration in g -> m/s^2; incremental velocity in m/s;
// integrated velocity in m/s or g*s (-> m/s with k0 = 9.80665, TS1524 7.5.2.2).
double velocityOrAccLsb(int exponent_acc, int exponent_vel, AccUnit u) {
  switch (u) {
    case AccUnit::Increment:
    case AccUnit::IntegratedMps:
      return std::ldexp(1.0, -exponent_vel);
    case AccUnit::IntegratedGs:
      return std::ldexp(kG0, -exponent_vel);
    default:
      return std::ldexp(kG0, -exponent_acc);
  }
}
double accLsb(int range_g, AccUnit u) {
  return velocityOrAccLsb(accExponent(range_g, false), accExponent(range_g, true), u);
}
// Inclinometer: 2^-22 g; incremental / integrated velocity 2^-25 m/s.
double inclLsb(AccUnit u) { return velocityOrAccLsb(22, 25, u); }

constexpr double kTempLsbDegC = 1.0 / 256.0;  // 2^-8 degC (TS1524 7.5.2.2)
constexpr double kUsPerS = 1e6;               // PPS time since detection: 1 us per LSB
// AUX input of older units: 5 V / 2^24 per LSB (vortexntnu/stim300-driver; not
// in rev.31, hardware.md 1.2 [M]).
constexpr double kAuxLsbV = 5.0 / 16777216.0;

// Counts of a value, rounded to the LSB; saturated (or wrapped) to int24.
int32_t toCounts24(double v, double lsb, bool wrap) {
  if (std::isnan(v)) return 0;
  double x = v / lsb;
  if (wrap) {
    if (!std::isfinite(x)) return 0;
    x = std::fmod(x, 16777216.0);
    return wrap24(std::llround(x));
  }
  if (x >= double(kInt24Max)) return kInt24Max;
  if (x <= double(kInt24Min)) return kInt24Min;
  return int32_t(std::llround(x));
}
int16_t toCounts16(double v, double lsb) {
  if (std::isnan(v)) return 0;
  const double x = v / lsb;
  if (x >= 32767.0) return 32767;
  if (x <= -32768.0) return -32768;
  return int16_t(std::llround(x));
}

// ------------------------------------------------------- special datagrams --
// Configuration datagram (TS1524 5.5.3, Table 5-16), byte 0 = identifier.
constexpr uint8_t kCfgId = 0xBC, kCfgIdCrlf = 0xBD;
constexpr size_t kCfgLength = 26;  // 1 + 21 + 4 (TS1524 Table 5-22: 2 dummy bytes)

int rangeFromCode(uint8_t code) {
  // Table 5-16 bytes 17/18: 0 = 10 g, 3 = 5 g, 4 = 30 g, 6 = 80 g.
  switch (code) {
    case 0:
      return 10;
    case 3:
      return 5;
    case 4:
      return 30;
    case 6:
      return 80;
    default:
      return 0;
  }
}
int codeFromRange(int g) {
  switch (g) {
    case 10:
      return 0;
    case 5:
      return 3;
    case 30:
      return 4;
    case 80:
      return 6;
    default:
      return -1;
  }
}
int rateFromCode(uint8_t code) {
  // Byte 3 bits 7..5: 125, 250, 500, 1000, 2000 Hz, 5 = external trigger.
  static constexpr int kRates[] = {125, 250, 500, 1000, 2000, 0};
  return code < 6 ? kRates[code] : -1;
}
int codeFromRate(int hz) {
  static constexpr int kRates[] = {125, 250, 500, 1000, 2000, 0};
  for (int i = 0; i < 6; ++i)
    if (kRates[i] == hz) return i;
  return -1;
}

// Normal-mode identifiers by cluster bits (acc = 1, incl = 2, temp = 4),
// TS1524 Table 5-21; AUX family from the Vortex driver (hardware.md 1.2).
constexpr uint8_t kIdPlain[8] = {0x90, 0x91, 0x92, 0x93, 0x94, 0xA5, 0xA6, 0xA7};
constexpr uint8_t kIdPps[8] = {0xF0, 0xF1, 0xF2, 0xF3, 0xF4, 0xF5, 0xF6, 0xF7};
constexpr uint8_t kIdAux[8] = {0x98, 0x99, 0x9A, 0x9B, 0x9C, 0xAD, 0xAE, 0xAF};

bool isConfigId(uint8_t id) { return id == kCfgId || id == kCfgIdCrlf; }

void readFields(const uint8_t* p, const Layout& l, RawDatagram& r) {
  r = RawDatagram{};
  r.id = p[0];
  size_t o = 1;
  auto triple24 = [&](std::array<int32_t, 3>& v, uint8_t& st) {
    for (int k = 0; k < 3; ++k, o += 3) v[size_t(k)] = readI24(p + o);
    st = p[o++];
  };
  auto triple16 = [&](size_t first, uint8_t& st) {
    for (size_t k = 0; k < 3; ++k, o += 2) r.temp[first + k] = readI16(p + o);
    st = p[o++];
  };
  triple24(r.gyr, r.gyr_status);
  if (l.acc) triple24(r.acc, r.acc_status);
  if (l.incl) triple24(r.incl, r.incl_status);
  if (l.temp) {
    triple16(0, r.temp_status[0]);
    if (l.acc) triple16(3, r.temp_status[1]);
    if (l.incl) triple16(6, r.temp_status[2]);
  }
  if (l.aux) {
    r.aux = readI24(p + o);
    o += 3;
    r.aux_status = p[o++];
  }
  r.counter = p[o++];
  r.latency_us = readU16(p + o);
}

bool crcMatches(const uint8_t* p, size_t len) {
  return datagramCrc(p, len - 4) == readU32(p + len - 4);
}

std::string hex2(unsigned v) {
  char b[8];
  std::snprintf(b, sizeof b, "0x%02X", v & 0xFFu);
  return b;
}

}  // namespace

// ===================================================================== API ==

Layout layoutFor(uint8_t id) {
  Layout l;
  int bits = -1;
  for (int i = 0; i < 8; ++i) {
    if (kIdPlain[i] == id) bits = i;
    if (kIdPps[i] == id) {
      bits = i;
      l.aux = l.pps = true;
    }
    if (kIdAux[i] == id) {
      bits = i;
      l.aux = true;
    }
  }
  if (bits < 0) return Layout{};
  l.valid = true;
  l.acc = (bits & 1) != 0;
  l.incl = (bits & 2) != 0;
  l.temp = (bits & 4) != 0;
  // hardware.md 1.3: pre_crc = 1 + 10 n + (temp ? 7 n : 0) + (aux ? 4 : 0) + 3,
  // n = clusters (gyro + acc + incl); wire length = pre_crc + 4 (CRC).
  const size_t n = 1u + (l.acc ? 1u : 0u) + (l.incl ? 1u : 0u);
  l.length = 1 + 10 * n + (l.temp ? 7 * n : 0) + (l.aux ? 4 : 0) + 3 + 4;
  return l;
}

size_t specialDatagramLength(uint8_t id) {
  // TS1524 5.5: ID + payload + CRC (hardware.md 1.7).
  switch (id) {
    case 0xB1:
    case 0xB3:  // part number: 1 + 15 + 4
    case 0xB5:
    case 0xB7:
      return 20;  // serial number: 1 + 15 + 4
    case 0xBC:
    case 0xBD:
      return kCfgLength;  // configuration: 1 + 21 + 4
    case 0xD1:
    case 0xD2:
      return 40;  // bias trim: 1 + 35 + 4
    case 0xBE:
    case 0xBF:
      return 21;  // extended error: 1 + 16 + 4
    default:
      return 0;
  }
}

uint32_t crc32Mpeg2(const uint8_t* p, size_t n) {
  uint32_t c = 0xFFFFFFFFu;
  size_t i = 0;
  for (; i + 4 <= n; i += 4) {  // the same CRC, four bytes per step
    c ^= readU32(p + i);
    c = kCrc.s[3][c >> 24] ^ kCrc.s[2][(c >> 16) & 0xFF] ^ kCrc.s[1][(c >> 8) & 0xFF] ^
        kCrc.s[0][c & 0xFF];
  }
  for (; i < n; ++i) c = crcUpdate(c, p[i]);
  return c;
}

uint32_t datagramCrc(const uint8_t* p, size_t n) {
  uint32_t c = crc32Mpeg2(p, n);
  // TS1524 5.5.7: the CRC works on 32-bit words; (-n mod 4) zero dummy
  // bytes complete the last one (Table 5-22), they are never transmitted.
  for (size_t k = (4 - n % 4) % 4; k > 0; --k) c = crcUpdate(c, 0);
  return c;
}

ParseResult parseRaw(const uint8_t* p, size_t n, RawDatagram& out) {
  if (n == 0) return ParseResult::BadLength;
  const Layout l = layoutFor(p[0]);
  if (!l.valid) return ParseResult::UnknownId;
  if (n != l.length) return ParseResult::BadLength;
  if (!crcMatches(p, n)) return ParseResult::BadCrc;
  readFields(p, l, out);
  return ParseResult::Ok;
}

void scaleDatagram(const RawDatagram& r, const Config& cfg, StimSample& out) {
  const double t_s = out.t_s;
  const uint32_t seq = out.seq;
  out = StimSample{};
  out.t_s = t_s;
  out.seq = seq;
  const Layout l = layoutFor(r.id);
  out.id = r.id;
  out.counter = r.counter;
  out.latency_s = r.latency_us / 1e6;  // 1 us per LSB
  out.gyr_output = gyroIsIncrement(cfg.gyro_unit) ? StimOutput::Increment : StimOutput::Rate;
  out.acc_output = accIsIncrement(cfg.acc_unit) ? StimOutput::Increment : StimOutput::Rate;
  out.incl_output = accIsIncrement(cfg.incl_unit) ? StimOutput::Increment : StimOutput::Rate;
  // Status byte, TS1524 Table 5-23: any bit set marks the cluster's data.
  const double gl = gyroLsb(cfg.gyro_unit);
  for (size_t k = 0; k < 3; ++k) out.gyr[k] = r.gyr[k] * gl;
  out.gyr_status = r.gyr_status;
  out.gyr_valid = r.gyr_status == 0;
  if (l.acc) {
    const double al = accLsb(cfg.acc_range_g, cfg.acc_unit);
    for (size_t k = 0; k < 3; ++k) out.acc[k] = r.acc[k] * al;
    out.acc_status = r.acc_status;
    out.acc_valid = r.acc_status == 0;
  }
  if (l.incl) {
    const double il = inclLsb(cfg.incl_unit);
    for (size_t k = 0; k < 3; ++k) out.incl[k] = r.incl[k] * il;
    out.incl_status = r.incl_status;
    out.incl_valid = r.incl_status == 0;
  }
  if (l.temp) {
    const bool present[3] = {true, l.acc, l.incl};
    for (size_t c = 0; c < 3; ++c) {
      if (!present[c] || r.temp_status[c] != 0) continue;
      for (size_t k = 0; k < 3; ++k) out.temp_degC[3 * c + k] = r.temp[3 * c + k] * kTempLsbDegC;
    }
  }
  if (l.aux && r.aux_status == 0) out.aux = l.pps ? r.aux / kUsPerS : r.aux * kAuxLsbV;
}

ParseResult parseDatagram(const uint8_t* p, size_t n, const Config& cfg, StimSample& out) {
  RawDatagram r;
  const ParseResult res = parseRaw(p, n, r);
  if (res == ParseResult::Ok) scaleDatagram(r, cfg, out);
  return res;
}

RawDatagram quantise(uint8_t id, const Config& cfg, const DatagramValues& v) {
  RawDatagram r;
  r.id = id;
  const Layout l = layoutFor(id);
  const double gl = gyroLsb(cfg.gyro_unit);
  const bool gw = gyroIsIntegrated(cfg.gyro_unit);
  const double al = accLsb(cfg.acc_range_g, cfg.acc_unit);
  const bool aw = accIsIntegrated(cfg.acc_unit);
  const double il = inclLsb(cfg.incl_unit);
  const bool iw = accIsIntegrated(cfg.incl_unit);
  for (size_t k = 0; k < 3; ++k) {
    r.gyr[k] = toCounts24(v.gyr[k], gl, gw);
    if (l.acc) r.acc[k] = toCounts24(v.acc[k], al, aw);
    if (l.incl) r.incl[k] = toCounts24(v.incl[k], il, iw);
  }
  r.gyr_status = v.gyr_status;
  if (l.acc) r.acc_status = v.acc_status;
  if (l.incl) r.incl_status = v.incl_status;
  if (l.temp) {
    const bool present[3] = {true, l.acc, l.incl};
    for (size_t c = 0; c < 3; ++c) {
      if (!present[c]) continue;
      for (size_t k = 0; k < 3; ++k)
        r.temp[3 * c + k] = toCounts16(v.temp_degC[3 * c + k], kTempLsbDegC);
      r.temp_status[c] = v.temp_status;
    }
  }
  if (l.aux) {
    r.aux = toCounts24(v.aux, l.pps ? 1.0 / kUsPerS : kAuxLsbV, false);
    r.aux_status = v.aux_status;
  }
  r.counter = v.counter;
  r.latency_us = v.latency_us;
  return r;
}

size_t encodeRaw(const RawDatagram& r, bool crlf, uint8_t* out, size_t cap) {
  const Layout l = layoutFor(r.id);
  if (!l.valid) return 0;
  const size_t total = l.length + (crlf ? 2 : 0);
  if (out == nullptr || cap < total) return 0;
  size_t o = 0;
  out[o++] = r.id;
  auto triple24 = [&](const std::array<int32_t, 3>& v, uint8_t st) {
    for (size_t k = 0; k < 3; ++k, o += 3)
      writeI24(out + o, std::clamp(v[k], kInt24Min, kInt24Max));
    out[o++] = st;
  };
  auto triple16 = [&](size_t first, uint8_t st) {
    for (size_t k = 0; k < 3; ++k, o += 2) writeU16(out + o, uint16_t(r.temp[first + k]));
    out[o++] = st;
  };
  triple24(r.gyr, r.gyr_status);
  if (l.acc) triple24(r.acc, r.acc_status);
  if (l.incl) triple24(r.incl, r.incl_status);
  if (l.temp) {
    triple16(0, r.temp_status[0]);
    if (l.acc) triple16(3, r.temp_status[1]);
    if (l.incl) triple16(6, r.temp_status[2]);
  }
  if (l.aux) {
    writeI24(out + o, std::clamp(r.aux, kInt24Min, kInt24Max));
    o += 3;
    out[o++] = r.aux_status;
  }
  out[o++] = r.counter;
  writeU16(out + o, r.latency_us);
  o += 2;
  writeU32(out + o, datagramCrc(out, o));
  o += 4;
  if (crlf) {
    out[o++] = 0x0D;
    out[o++] = 0x0A;
  }
  return o;
}

size_t encodeDatagram(uint8_t id, const Config& cfg, const DatagramValues& v, uint8_t* out,
                      size_t cap) {
  if (!layoutFor(id).valid) return 0;
  return encodeRaw(quantise(id, cfg, v), cfg.crlf, out, cap);
}

size_t encodeConfigDatagram(const Config& cfg, uint8_t* out, size_t cap) {
  const size_t total = kCfgLength + (cfg.crlf ? 2 : 0);
  const Layout l = layoutFor(cfg.datagram_id);
  const int range = codeFromRange(cfg.acc_range_g);
  const int rate = codeFromRate(cfg.sample_rate_hz);
  if (out == nullptr || cap < total || !l.valid || range < 0 || rate < 0 ||
      uint8_t(cfg.gyro_unit) > 3 || uint8_t(cfg.acc_unit) > 4 || uint8_t(cfg.incl_unit) > 4)
    return 0;
  uint8_t* d = out;
  std::memset(d, 0, kCfgLength);
  // Table 5-16, byte by byte (byte 0 = identifier).
  d[0] = cfg.crlf ? kCfgIdCrlf : kCfgId;
  d[1] = 'D';  // revision character
  d[2] = 0;    // firmware revision
  d[3] = uint8_t(rate << 5) | (l.aux ? 0x10 : 0) | (l.temp ? 0x08 : 0) | (l.incl ? 0x04 : 0) |
         (l.acc ? 0x02 : 0) | (cfg.crlf ? 0x01 : 0);
  d[4] = 0x00;                           // 374400 bit/s, 1 stop bit, no parity
  d[5] = 0x70 | uint8_t(cfg.gyro_unit);  // X, Y, Z active | output unit
  d[6] = 0x44;                           // gyro LP filters X/Y: 262 Hz
  d[7] = 0x40;                           // gyro LP filter Z: 262 Hz
  d[8] = 0x70 | uint8_t(cfg.acc_unit);   // acc axes | output unit
  d[9] = 0x44;                           // acc LP filters
  d[10] = 0x40;
  d[11] = 0x70 | uint8_t(cfg.incl_unit);         // incl axes | output unit
  d[12] = 0x44;                                  // incl LP filters X/Y
  d[13] = 0x40;                                  // incl LP filter Z | PPS unit 0
  d[14] = (l.pps ? 0x08 : 0x00) | 0x04;          // bit 3: PPS (1) or AUX (0) input
  d[17] = uint8_t(range << 4) | uint8_t(range);  // acc range X | Y
  d[18] = uint8_t(range << 4);                   // acc range Z
  writeU32(d + 22, datagramCrc(d, 22));
  if (cfg.crlf) {
    d[26] = 0x0D;
    d[27] = 0x0A;
  }
  return total;
}

Result<Config> parseConfigDatagram(const uint8_t* p, size_t n, const Config& base) {
  auto fail = [](const std::string& m) { return Error{m}; };
  if (n != kCfgLength || !isConfigId(p[0]))
    return fail("STIM300 configuration datagram: expected 26 bytes starting with 0xBC/0xBD");
  if (!crcMatches(p, n)) return fail("STIM300 configuration datagram: CRC mismatch");
  Config c = base;
  const int rate = rateFromCode(uint8_t(p[3] >> 5));
  if (rate < 0)
    return fail("STIM300 configuration datagram byte 3: sample-rate code " +
                std::to_string(p[3] >> 5) + " is not 0..5");
  c.sample_rate_hz = rate;
  c.crlf = (p[3] & 0x01) != 0;
  const int bits = ((p[3] >> 1) & 1) | (((p[3] >> 2) & 1) << 1) | (((p[3] >> 3) & 1) << 2);
  if (p[3] & 0x10)
    c.datagram_id = (p[14] & 0x08) ? kIdPps[bits] : kIdAux[bits];
  else
    c.datagram_id = kIdPlain[bits];
  // Gyro unit code, byte 5 bits 3..0: 0 rate, 1 increment, 2 average rate,
  // 3 integrated angle; the other bits select the "delayed" variants
  // (TS1524 7.5.2.2), whose scaling is the same.
  c.gyro_unit = GyroUnit(p[5] & 0x03);
  const uint8_t au = p[8] & 0x0F, iu = p[11] & 0x0F;
  if (au > 4)
    return fail("STIM300 configuration datagram byte 8: accelerometer unit code " +
                std::to_string(au) + " is not 0..4");
  if (iu > 4)
    return fail("STIM300 configuration datagram byte 11: inclinometer unit code " +
                std::to_string(iu) + " is not 0..4");
  c.acc_unit = AccUnit(au);
  c.incl_unit = AccUnit(iu);
  const uint8_t rc[3] = {uint8_t(p[17] >> 4), uint8_t(p[17] & 0x0F), uint8_t(p[18] >> 4)};
  const int rg[3] = {rangeFromCode(rc[0]), rangeFromCode(rc[1]), rangeFromCode(rc[2])};
  for (int k = 0; k < 3; ++k)
    if (rg[k] == 0)
      return fail("STIM300 configuration datagram byte " + std::to_string(k < 2 ? 17 : 18) +
                  ": accelerometer range code " + std::to_string(rc[k]) +
                  " is not 0, 3, 4 or 6 (10, 5, 30, 80 g)");
  if (rg[1] != rg[0] || rg[2] != rg[0])
    return fail(
        "STIM300 configuration datagram bytes 17/18: accelerometer axes have different "
        "ranges (" +
        std::to_string(rg[0]) + "/" + std::to_string(rg[1]) + "/" + std::to_string(rg[2]) +
        " g); only one range for all axes is supported");
  c.acc_range_g = rg[0];
  return c;
}

// ============================================================== decoder ====

struct Stim300Decoder::Impl {
  Config cfg;
  bool saw_cfg = false;
  uint64_t specials = 0;
  std::vector<uint8_t> buf;  // carried-over bytes + the current piece of input
  uint64_t buf_offset = 0;   // stream offset of buf[0]
  bool expect_crlf = false;  // an accepted datagram just ended
  bool due = false;          // the next datagram is due at the scan position
  bool truncated_seen = false;
  uint64_t truncated_at = 0;  // stream offset of the truncated datagram
  uint8_t truncated_id = 0;
  // time
  bool have_counter = false;
  uint8_t last_counter = 0;
  uint64_t unwrapped = 0;
  int established = -1;  // counter step per datagram, -1 until known
  int last_step = -1;
  uint32_t seq = 0;
  // integrated outputs: previous raw counts
  bool have_ref[3] = {false, false, false};  // gyro, acc, incl
  std::array<int32_t, 3> ref[3]{};

  void resetRefs() { have_ref[0] = have_ref[1] = have_ref[2] = false; }

  static void note(DecodeStats& st, const std::string& m) {
    if (st.first_problem.empty()) st.first_problem = m;
  }

  void counterStep(uint8_t counter, DecodeStats& st) {
    if (!have_counter) {
      have_counter = true;
      unwrapped = counter;
      last_counter = counter;
      return;
    }
    const int step = (counter - last_counter) & 0xFF;
    last_counter = counter;
    unwrapped += uint64_t(step);
    if (established < 0) {
      if (step == last_step) established = step;
    } else {
      const int tol = established >= 4 ? established / 4 : 0;
      if (std::abs(step - established) > tol) {
        if (step == last_step) {
          established = step;  // a new rate: counted once, at its first step
        } else {
          ++st.gaps;
          if (established > 0) {
            const long n = std::lround(double(step) / established) - 1;
            if (n > 0) st.lost_packets += uint64_t(n);
          }
        }
      }
    }
    last_step = step;
  }

  void integrate(int c, bool on, const std::array<int32_t, 3>& raw, double lsb, Vec3& v,
                 bool& valid) {
    if (!on) return;
    const size_t ci = size_t(c);
    if (have_ref[ci]) {
      for (size_t k = 0; k < 3; ++k) v[k] = wrap24(int64_t(raw[k]) - ref[ci][k]) * lsb;
    } else {
      v = kNaN3;
      valid = false;
    }
    ref[ci] = raw;
    have_ref[ci] = true;
  }

  void normal(const uint8_t* p, const Layout& l, DecodeStats& st, FrameSink& sink) {
    RawDatagram r;
    readFields(p, l, r);
    StimSample s;
    scaleDatagram(r, cfg, s);
    integrate(0, gyroIsIntegrated(cfg.gyro_unit), r.gyr, gyroLsb(cfg.gyro_unit), s.gyr,
              s.gyr_valid);
    integrate(1, l.acc && accIsIntegrated(cfg.acc_unit), r.acc,
              accLsb(cfg.acc_range_g, cfg.acc_unit), s.acc, s.acc_valid);
    integrate(2, l.incl && accIsIntegrated(cfg.incl_unit), r.incl, inclLsb(cfg.incl_unit), s.incl,
              s.incl_valid);
    counterStep(r.counter, st);
    s.t_s = double(unwrapped) / kCounterHz;
    s.seq = seq++;
    bool bad = r.gyr_status != 0 || r.acc_status != 0 || r.incl_status != 0 || r.aux_status != 0;
    for (uint8_t t : r.temp_status) bad = bad || t != 0;
    if (bad) ++st.invalid_samples;
    ++st.frames;
    sink.onStimSample(s);
  }

  void special(const uint8_t* p, size_t len, uint64_t offset, DecodeStats& st) {
    ++specials;
    if (!isConfigId(p[0])) return;  // part number, serial, bias trim, error: skipped
    auto c = parseConfigDatagram(p, len, cfg);
    if (!c) {
      ++st.malformed;
      note(st, "byte " + std::to_string(offset) + ": " + c.error().message);
      return;
    }
    saw_cfg = true;
    if (!(*c == cfg)) resetRefs();
    cfg = *c;
  }

  // Scans buf; returns how many leading bytes are done with.
  size_t scan(bool final, DecodeStats& st, FrameSink& sink) {
    const uint8_t* p = buf.data();
    const size_t n = buf.size();
    size_t pos = 0;
    for (;;) {
      if (expect_crlf) {
        const size_t avail = n - pos;
        if (avail == 0) break;
        if (avail == 1 && p[pos] == 0x0D && !final) break;  // LF may follow
        expect_crlf = false;
        if (avail >= 2 && p[pos] == 0x0D && p[pos + 1] == 0x0A) {
          pos += 2;
          continue;
        }
      }
      if (pos >= n) break;
      const uint8_t id = p[pos];
      const Layout l = layoutFor(id);
      const size_t len = l.valid ? l.length : specialDatagramLength(id);
      if (len == 0) {
        ++st.skipped_bytes;
        due = false;
        ++pos;
        continue;
      }
      if (n - pos < len) {
        if (!final) break;  // wait for the rest
        if (due && !truncated_seen) {
          truncated_seen = true;
          truncated_at = buf_offset + pos;
          truncated_id = id;
        }
        ++st.skipped_bytes;
        due = false;
        ++pos;
        continue;
      }
      if (crcMatches(p + pos, len)) {
        if (l.valid)
          normal(p + pos, l, st, sink);
        else
          special(p + pos, len, buf_offset + pos, st);
        pos += len;
        expect_crlf = true;
        due = true;
        continue;
      }
      if (due) {
        ++st.crc_errors;
        note(st, "byte " + std::to_string(buf_offset + pos) + ": STIM300 datagram " + hex2(id) +
                     " (" + std::to_string(len) + " bytes) fails its CRC-32");
      }
      ++st.skipped_bytes;
      due = false;
      ++pos;
    }
    return pos;
  }

  void consume(size_t k) {
    buf.erase(buf.begin(), buf.begin() + std::ptrdiff_t(k));
    buf_offset += k;
  }
};

Stim300Decoder::Stim300Decoder(Config cfg) : d_(std::make_unique<Impl>()) {
  d_->cfg = cfg;
  d_->buf.reserve(kWorkBytes + kMaxDatagramLength);
}
Stim300Decoder::~Stim300Decoder() = default;
Stim300Decoder::Stim300Decoder(Stim300Decoder&&) noexcept = default;
Stim300Decoder& Stim300Decoder::operator=(Stim300Decoder&&) noexcept = default;

void Stim300Decoder::feed(const uint8_t* data, size_t n, FrameSink& sink) {
  if (data == nullptr) return;
  Impl& d = *d_;
  while (n > 0) {
    // The carry-over is < kMaxDatagramLength bytes, so the buffer stays
    // within its reserved kWorkBytes + kMaxDatagramLength.
    const size_t take = std::min(n, kWorkBytes);
    d.buf.insert(d.buf.end(), data, data + take);
    data += take;
    n -= take;
    d.consume(d.scan(false, stats_, sink));
  }
}

void Stim300Decoder::finish(FrameSink& sink) {
  Impl& d = *d_;
  d.truncated_seen = false;
  d.consume(d.scan(true, stats_, sink));
  if (d.truncated_seen) {
    ++stats_.truncated;
    noteProblem("byte " + std::to_string(d.truncated_at) +
                ": STIM300 input ends inside a datagram (identifier " + hex2(d.truncated_id) + ")");
  }
  d.buf.clear();
  d.expect_crlf = false;
  d.due = false;
}

const Config& Stim300Decoder::config() const { return d_->cfg; }
Stim300Decoder::Carry Stim300Decoder::carry() const {
  const Impl& d = *d_;
  Carry c;
  c.cfg = d.cfg;
  c.saw_cfg = d.saw_cfg;
  c.buf = d.buf;
  c.expect_crlf = d.expect_crlf;
  c.due = d.due;
  c.truncated_seen = d.truncated_seen;
  c.have_counter = d.have_counter;
  c.last_counter = d.last_counter;
  c.established = d.established;
  c.last_step = d.last_step;
  for (size_t k = 0; k < 3; ++k) {
    c.have_ref[k] = d.have_ref[k];
    c.ref[k] = d.ref[k];
  }
  return c;
}

bool Stim300Decoder::sawConfigDatagram() const { return d_->saw_cfg; }
uint64_t Stim300Decoder::specialDatagrams() const { return d_->specials; }
size_t Stim300Decoder::bufferedBytes() const { return d_->buf.size(); }
size_t Stim300Decoder::bufferCapacity() const { return d_->buf.capacity(); }

}  // namespace rimu::stim300
