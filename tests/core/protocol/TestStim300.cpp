// SPDX-License-Identifier: GPL-3.0-or-later
// STIM300 datagrams: CRC, layouts, scaling against TS1524 rev.31 (facts in
// the research note hardware.md section 1), the stream decoder's counting rules
// and the encoder round trip.
#include <QTest>

#include <cmath>
#include <cstring>
#include <numbers>
#include <random>
#include <vector>

#include "CollectingSink.h"
#include "protocol/Stim300.h"

using namespace rimu;
using namespace rimu::stim300;
using rimu::test::CollectingSink;
using Bytes = std::vector<uint8_t>;

// QCOMPARE compares doubles fuzzily; these values must be exact.
#define EXACT(a, b)                \
  QVERIFY2(double(a) == double(b), \
           qPrintable(QString("%1 != %2").arg(double(a), 0, 'g', 17).arg(double(b), 0, 'g', 17)))

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kG = 9.80665;

// All normal-mode identifiers with their wire lengths (hardware.md 1.3).
struct IdLen {
  uint8_t id;
  size_t len;
};
constexpr IdLen kIds[] = {{0x90, 18}, {0x91, 28}, {0x92, 28}, {0x93, 38}, {0x94, 25}, {0xA5, 42},
                          {0xA6, 42}, {0xA7, 59}, {0xF0, 22}, {0xF1, 32}, {0xF2, 32}, {0xF3, 42},
                          {0xF4, 29}, {0xF5, 46}, {0xF6, 46}, {0xF7, 63}, {0x98, 22}, {0x99, 32},
                          {0x9A, 32}, {0x9B, 42}, {0x9C, 29}, {0xAD, 46}, {0xAE, 46}, {0xAF, 63}};

bool isAnyId(uint8_t b) { return layoutFor(b).valid || specialDatagramLength(b) != 0; }

Bytes hex(const char* s) {
  Bytes out;
  unsigned v = 0;
  int nib = 0;
  for (; *s; ++s) {
    int d = -1;
    if (*s >= '0' && *s <= '9') d = *s - '0';
    if (*s >= 'A' && *s <= 'F') d = *s - 'A' + 10;
    if (d < 0) continue;
    v = v * 16 + unsigned(d);
    if (++nib == 2) {
      out.push_back(uint8_t(v));
      v = 0;
      nib = 0;
    }
  }
  return out;
}

// Independent LSB weights from the datasheet table (hardware.md 1.5).
double gyrLsbT(GyroUnit u) {
  return (u == GyroUnit::Increment || u == GyroUnit::Integrated) ? 0x1p-21 * kDeg : 0x1p-14 * kDeg;
}
double accLsbT(int range, AccUnit u) {
  const bool vel =
      u == AccUnit::Increment || u == AccUnit::IntegratedGs || u == AccUnit::IntegratedMps;
  double w = 0;
  switch (range) {
    case 5:
      w = vel ? 0x1p-23 : 0x1p-20;
      break;
    case 10:
      w = vel ? 0x1p-22 : 0x1p-19;
      break;
    case 30:
      w = vel ? 0x1p-21 : 0x1p-18;
      break;
    case 80:
      w = vel ? 0x1p-19 : 0x1p-16;
      break;
    default:
      break;
  }
  return (u == AccUnit::Increment || u == AccUnit::IntegratedMps) ? w : w * kG;
}
double inclLsbT(AccUnit u) {
  if (u == AccUnit::Increment || u == AccUnit::IntegratedMps) return 0x1p-25;
  if (u == AccUnit::IntegratedGs) return 0x1p-25 * kG;
  return 0x1p-22 * kG;
}

bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }
bool sameSample(const StimSample& a, const StimSample& b) {
  if (a.t_s != b.t_s || a.seq != b.seq || a.id != b.id || a.counter != b.counter ||
      a.latency_s != b.latency_s || a.gyr_output != b.gyr_output || a.acc_output != b.acc_output ||
      a.incl_output != b.incl_output || !same(a.aux, b.aux) || a.gyr_status != b.gyr_status ||
      a.acc_status != b.acc_status || a.incl_status != b.incl_status ||
      a.gyr_valid != b.gyr_valid || a.acc_valid != b.acc_valid || a.incl_valid != b.incl_valid)
    return false;
  for (size_t k = 0; k < 3; ++k)
    if (!same(a.gyr[k], b.gyr[k]) || !same(a.acc[k], b.acc[k]) || !same(a.incl[k], b.incl[k]))
      return false;
  for (size_t k = 0; k < 9; ++k)
    if (!same(a.temp_degC[k], b.temp_degC[k])) return false;
  return true;
}
bool sameStats(const DecodeStats& a, const DecodeStats& b) {
  return a.frames == b.frames && a.crc_errors == b.crc_errors && a.gaps == b.gaps &&
         a.skipped_bytes == b.skipped_bytes && a.unknown_packets == b.unknown_packets &&
         a.truncated == b.truncated && a.lost_packets == b.lost_packets &&
         a.malformed == b.malformed && a.invalid_samples == b.invalid_samples &&
         a.first_problem == b.first_problem;
}

RawDatagram randomRaw(uint8_t id, std::mt19937& rng, uint8_t counter) {
  std::uniform_int_distribution<int32_t> i24(-(1 << 23), (1 << 23) - 1);
  std::uniform_int_distribution<int> i16(-32768, 32767), u16(0, 65535);
  const Layout l = layoutFor(id);
  RawDatagram r;
  r.id = id;
  for (size_t k = 0; k < 3; ++k) {
    r.gyr[k] = i24(rng);
    if (l.acc) r.acc[k] = i24(rng);
    if (l.incl) r.incl[k] = i24(rng);
  }
  if (l.temp) {
    for (size_t k = 0; k < 3; ++k) r.temp[k] = int16_t(i16(rng));
    if (l.acc)
      for (size_t k = 3; k < 6; ++k) r.temp[k] = int16_t(i16(rng));
    if (l.incl)
      for (size_t k = 6; k < 9; ++k) r.temp[k] = int16_t(i16(rng));
  }
  if (l.aux) r.aux = i24(rng);
  r.counter = counter;
  r.latency_us = uint16_t(u16(rng));
  return r;
}

void append(Bytes& s, const RawDatagram& r, bool crlf) {
  uint8_t b[80];
  const size_t n = encodeRaw(r, crlf, b, sizeof b);
  QVERIFY(n > 0);
  s.insert(s.end(), b, b + n);
}

// Checks a decoded sample against the raw datagram with the datasheet scaling.
bool matches(const StimSample& s, const RawDatagram& r, const Config& c) {
  const Layout l = layoutFor(r.id);
  if (s.id != r.id || s.counter != r.counter || s.latency_s != r.latency_us / 1e6) return false;
  for (size_t k = 0; k < 3; ++k) {
    if (s.gyr[k] != r.gyr[k] * gyrLsbT(c.gyro_unit)) return false;
    if (!same(s.acc[k], l.acc ? r.acc[k] * accLsbT(c.acc_range_g, c.acc_unit) : kNaN)) return false;
    if (!same(s.incl[k], l.incl ? r.incl[k] * inclLsbT(c.incl_unit) : kNaN)) return false;
  }
  const bool present[3] = {true, l.acc, l.incl};
  for (size_t k = 0; k < 9; ++k)
    if (!same(s.temp_degC[k], l.temp && present[k / 3] ? r.temp[k] / 256.0 : kNaN)) return false;
  const double aux = !l.aux ? kNaN : l.pps ? r.aux / 1e6 : r.aux * 5.0 / 16777216.0;
  if (!same(s.aux, aux)) return false;
  return s.gyr_valid == (r.gyr_status == 0) && s.acc_valid == (l.acc && r.acc_status == 0) &&
         s.incl_valid == (l.incl && r.incl_status == 0);
}

Bytes specialDatagram(uint8_t id, size_t len, uint8_t fill) {
  Bytes d(len, fill);
  d[0] = id;
  const uint32_t c = datagramCrc(d.data(), len - 4);
  for (int k = 0; k < 4; ++k) d[len - 4 + size_t(k)] = uint8_t(c >> (24 - 8 * k));
  return d;
}

struct Decoded {
  CollectingSink sink;
  DecodeStats stats;
};
Decoded decodeAll(const Bytes& s, const Config& c = {}, size_t chunk = 0) {
  Decoded d;
  Stim300Decoder dec(c);
  if (chunk == 0) {
    dec.feed(s.data(), s.size(), d.sink);
  } else {
    for (size_t i = 0; i < s.size(); i += chunk)
      dec.feed(s.data() + i, std::min(chunk, s.size() - i), d.sink);
  }
  dec.finish(d.sink);
  d.stats = dec.stats();
  return d;
}

}  // namespace

class TestStim300 : public QObject {
  Q_OBJECT
 private slots:
  void crcCheckValue();
  void layouts();
  void datasheetVectors();
  void allIdentifiersInGarbage();
  void randomGarbageCrcRule();
  void flippedByteLosesOneDatagram();
  void allRangesAndUnits();
  void saturationAndRoundTrip();
  void integratedWrapAround();
  void chunkingInvariance();
  void configDatagram();
  void specialDatagramsSkipped();
  void statusBitsFlagInvalid();
  void truncatedTail();
  void counterGapsAndTime();
  void garbageBoundedMemory();
};

void TestStim300::crcCheckValue() {
  const auto* s = reinterpret_cast<const uint8_t*>("123456789");
  QCOMPARE(crc32Mpeg2(s, 9), 0x0376E6E7u);  // CRC-32/MPEG-2 check value
  // 9 bytes get 3 dummy bytes: the datagram CRC is the plain CRC of 12 bytes.
  const uint8_t padded[12] = {'1', '2', '3', '4', '5', '6', '7', '8', '9', 0, 0, 0};
  QCOMPARE(datagramCrc(s, 9), crc32Mpeg2(padded, 12));
  QVERIFY(datagramCrc(s, 9) != 0x0376E6E7u);
  // A multiple of 4 gets no dummies.
  QCOMPARE(datagramCrc(s, 8), crc32Mpeg2(s, 8));
}

void TestStim300::layouts() {
  for (const IdLen& e : kIds) {
    const Layout l = layoutFor(e.id);
    QVERIFY2(l.valid, qPrintable(QString::number(e.id, 16)));
    QCOMPARE(l.length, e.len);
  }
  QVERIFY(layoutFor(0xF7).pps && layoutFor(0xF7).aux);
  QVERIFY(!layoutFor(0xAF).pps && layoutFor(0xAF).aux);
  QVERIFY(layoutFor(0xA7).acc && layoutFor(0xA7).incl && layoutFor(0xA7).temp &&
          !layoutFor(0xA7).aux);
  QVERIFY(!layoutFor(0x94).acc && layoutFor(0x94).temp);
  int valid = 0;
  for (int b = 0; b < 256; ++b) valid += layoutFor(uint8_t(b)).valid ? 1 : 0;
  QCOMPARE(valid, 24);  // no 0xA4, no rev-B 0x97
  QVERIFY(!layoutFor(0xA4).valid);
  QVERIFY(!layoutFor(0x97).valid);
  QCOMPARE(specialDatagramLength(0xBC), size_t(26));
  QCOMPARE(specialDatagramLength(0xB1), size_t(20));
  QCOMPARE(specialDatagramLength(0xB7), size_t(20));
  QCOMPARE(specialDatagramLength(0x90), size_t(0));
}

void TestStim300::datasheetVectors() {
  const Config c;  // 10 g, rate / acceleration units
  struct Vec {
    const char* bytes;
    uint32_t crc;
  };
  const Vec vecs[] = {
      {"93 00 40 00 FF C0 00 00 00 00 00 00 00 00 00 00 00 08 00 00 00 00 00 00 00 00 00 40 00 00 "
       "00 10 01 F4 A4 D1 AB 72",
       0xA4D1AB72u},
      {"90 00 20 00 00 00 00 FF F0 00 00 00 00 00 11 D4 3F E2", 0x11D43FE2u},
      {"A7 02 80 00 FF E0 00 00 10 00 00 FC 00 00 01 00 00 08 00 00 00 00 00 00 00 00 00 40 00 00 "
       "00 19 00 19 80 F5 C0 00 19 00 19 80 F5 C0 00 19 00 19 80 F5 C0 00 F0 03 E8 85 DF 88 9F",
       0x85DF889Fu}};
  StimSample s[3];
  for (int i = 0; i < 3; ++i) {
    const Bytes b = hex(vecs[i].bytes);
    QCOMPARE(datagramCrc(b.data(), b.size() - 4), vecs[i].crc);
    QCOMPARE(parseDatagram(b.data(), b.size(), c, s[i]), ParseResult::Ok);
  }
  // Without the dummy bytes the 0x93 CRC would be 0x25C868CD (hardware.md 1.4).
  const Bytes b93 = hex(vecs[0].bytes);
  QCOMPARE(crc32Mpeg2(b93.data(), 34), 0x25C868CDu);

  EXACT(s[0].gyr[0], 1.0 * kDeg);
  EXACT(s[0].gyr[1], -1.0 * kDeg);
  EXACT(s[0].gyr[2], 0.0);
  EXACT(s[0].acc[0], 0.0);
  EXACT(s[0].acc[2], kG);
  EXACT(s[0].incl[2], kG);
  QCOMPARE(s[0].counter, uint8_t(0x10));
  EXACT(s[0].latency_s, 500e-6);
  QVERIFY(std::isnan(s[0].temp_degC[0]) && std::isnan(s[0].aux));
  QVERIFY(s[0].gyr_valid && s[0].acc_valid && s[0].incl_valid);

  EXACT(s[1].gyr[0], 0.5 * kDeg);
  EXACT(s[1].gyr[2], -0.25 * kDeg);
  QVERIFY(std::isnan(s[1].acc[0]) && !s[1].acc_valid && !s[1].incl_valid);

  const double g[3] = {10, -0.5, 0.25}, a[3] = {-0.5, 0.125, 1.0}, in[3] = {0, 0, 1},
               t[3] = {25.0, 25.5, -10.25};
  for (size_t k = 0; k < 3; ++k) {
    EXACT(s[2].gyr[k], g[k] * kDeg);
    EXACT(s[2].acc[k], a[k] * kG);
    EXACT(s[2].incl[k], in[k] * kG);
    for (size_t c3 = 0; c3 < 3; ++c3) EXACT(s[2].temp_degC[3 * c3 + k], t[k]);
  }
  QCOMPARE(s[2].counter, uint8_t(0xF0));
  EXACT(s[2].latency_s, 1000e-6);
  QCOMPARE(s[2].gyr_output, StimOutput::Rate);

  // The encoder reproduces the vectors byte for byte from SI values.
  DatagramValues v;
  for (size_t k = 0; k < 3; ++k) {
    v.gyr[k] = g[k] * kDeg;
    v.acc[k] = a[k] * kG;
    v.incl[k] = in[k] * kG;
    for (size_t c3 = 0; c3 < 3; ++c3) v.temp_degC[3 * c3 + k] = t[k];
  }
  v.counter = 0xF0;
  v.latency_us = 1000;
  uint8_t out[80];
  QCOMPARE(encodeDatagram(0xA7, c, v, out, sizeof out), size_t(59));
  QVERIFY(std::memcmp(out, hex(vecs[2].bytes).data(), 59) == 0);
  DatagramValues v90;
  v90.gyr = {0.5 * kDeg, 0, -0.25 * kDeg};
  QCOMPARE(encodeDatagram(0x90, c, v90, out, sizeof out), size_t(18));
  QVERIFY(std::memcmp(out, hex(vecs[1].bytes).data(), 18) == 0);
  QCOMPARE(encodeDatagram(0x90, c, v90, out, 17), size_t(0));          // too small
  QCOMPARE(encodeDatagram(0xA4, c, v90, out, sizeof out), size_t(0));  // unknown id

  // Wrong length and wrong CRC are refused.
  Bytes bad = hex(vecs[1].bytes);
  StimSample x;
  QCOMPARE(parseDatagram(bad.data(), bad.size() - 1, c, x), ParseResult::BadLength);
  bad[3] ^= 0x01;
  QCOMPARE(parseDatagram(bad.data(), bad.size(), c, x), ParseResult::BadCrc);
  bad[0] = 0xA4;
  QCOMPARE(parseDatagram(bad.data(), bad.size(), c, x), ParseResult::UnknownId);
}

// Every identifier, random values, CR LF on some, garbage made of bytes that
// are no identifier: exact counts and exact values.
void TestStim300::allIdentifiersInGarbage() {
  std::mt19937 rng(1524);
  std::vector<uint8_t> junk;
  for (int b = 0; b < 256; ++b)
    if (!isAnyId(uint8_t(b)) && b != 0x0D) junk.push_back(uint8_t(b));
  std::uniform_int_distribution<size_t> pick(0, junk.size() - 1), glen(0, 40);
  Bytes s;
  std::vector<RawDatagram> sent;
  size_t garbage = 0, crlfs = 0;
  uint8_t counter = 7;
  for (int rep = 0; rep < 5; ++rep) {
    for (const IdLen& e : kIds) {
      const size_t g = glen(rng);
      for (size_t i = 0; i < g; ++i) s.push_back(junk[pick(rng)]);
      garbage += g;
      const RawDatagram r = randomRaw(e.id, rng, counter);
      counter = uint8_t(counter + 16);
      const bool crlf = sent.size() % 3 == 0;
      append(s, r, crlf);
      crlfs += crlf ? 1 : 0;
      sent.push_back(r);
    }
  }
  QVERIFY(crlfs > 0 && garbage > 0);
  const Decoded d = decodeAll(s);
  QCOMPARE(d.stats.frames, uint64_t(sent.size()));
  QCOMPARE(d.sink.stims.size(), sent.size());
  QCOMPARE(d.stats.skipped_bytes, uint64_t(garbage));
  QCOMPARE(d.stats.crc_errors, uint64_t(0));
  QCOMPARE(d.stats.gaps, uint64_t(0));
  QCOMPARE(d.stats.truncated, uint64_t(0));
  QCOMPARE(d.stats.invalid_samples, uint64_t(0));
  for (size_t i = 0; i < sent.size(); ++i) {
    QVERIFY2(matches(d.sink.stims[i], sent[i], Config{}), qPrintable(QString::number(i)));
    QCOMPARE(d.sink.stims[i].seq, uint32_t(i));
    EXACT(d.sink.stims[i].t_s, (7.0 + 16.0 * double(i)) / 2000.0);
  }
}

// Garbage of any bytes: every datagram still found; a garbage block whose
// first byte is a known identifier, right after a datagram, is one CRC error.
void TestStim300::randomGarbageCrcRule() {
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<size_t> glen(1, 80), idpick(0, std::size(kIds) - 1);
  Bytes s;
  std::vector<RawDatagram> sent;
  size_t garbage = 0, expectCrc = 0;
  uint8_t counter = 0;
  for (int i = 0; i < 400; ++i) {
    // The last one is the longest, so that no garbage candidate runs past the end.
    const RawDatagram r = randomRaw(i == 399 ? 0xF7 : kIds[idpick(rng)].id, rng, counter);
    counter = uint8_t(counter + 8);
    append(s, r, i % 2 == 0);
    sent.push_back(r);
    if (i == 399) break;
    const size_t g = glen(rng);
    for (size_t k = 0; k < g; ++k) {
      uint8_t b = uint8_t(byte(rng));
      if (k == 0 && b == 0x0D) b = 0x0E;  // not a CR LF terminator
      if (k == 0 && isAnyId(b)) ++expectCrc;
      s.push_back(b);
    }
    garbage += g;
  }
  QVERIFY(expectCrc > 10);
  const Decoded d = decodeAll(s);
  QCOMPARE(d.stats.frames, uint64_t(sent.size()));
  QCOMPARE(d.stats.skipped_bytes, uint64_t(garbage));
  QCOMPARE(d.stats.crc_errors, uint64_t(expectCrc));
  QCOMPARE(d.stats.gaps, uint64_t(0));
  for (size_t i = 0; i < sent.size(); ++i) QVERIFY(matches(d.sink.stims[i], sent[i], Config{}));
}

void TestStim300::flippedByteLosesOneDatagram() {
  for (int variant = 0; variant < 3; ++variant) {
    const bool crlf = variant == 1;
    std::mt19937 rng(7 + unsigned(variant));
    Bytes s;
    std::vector<RawDatagram> sent;
    std::vector<size_t> start;
    for (int i = 0; i < 100; ++i) {
      start.push_back(s.size());
      sent.push_back(randomRaw(0xA7, rng, uint8_t(16 * i)));
      append(s, sent.back(), crlf);
    }
    const Decoded clean = decodeAll(s);
    QCOMPARE(clean.stats.frames, uint64_t(100));
    QCOMPARE(clean.stats.skipped_bytes, uint64_t(0));
    // Variant 2 flips the identifier byte itself.
    if (variant == 2)
      s[start[50]] ^= 0x04;  // 0xA7 -> 0xA3, no identifier
    else
      s[start[50] + 23] ^= 0x10;
    const Decoded d = decodeAll(s);
    QCOMPARE(d.stats.frames, uint64_t(99));
    QCOMPARE(d.stats.crc_errors, uint64_t(variant == 2 ? 0 : 1));
    QCOMPARE(d.stats.skipped_bytes, uint64_t(59 + (crlf ? 2 : 0)));
    QCOMPARE(d.stats.gaps, uint64_t(1));
    QCOMPARE(d.stats.lost_packets, uint64_t(1));
    for (size_t i = 0; i < 99; ++i) {
      const size_t j = i < 50 ? i : i + 1;
      QVERIFY(matches(d.sink.stims[i], sent[j], Config{}));
      EXACT(d.sink.stims[i].t_s, clean.sink.stims[j].t_s);
    }
    QVERIFY(!d.stats.first_problem.empty() || variant == 2);
  }
}

void TestStim300::allRangesAndUnits() {
  const GyroUnit gus[] = {GyroUnit::Rate, GyroUnit::Increment, GyroUnit::AverageRate};
  const AccUnit aus[] = {AccUnit::Acceleration, AccUnit::Increment, AccUnit::AverageAcceleration};
  std::mt19937 rng(99);
  for (int range : {5, 10, 30, 80}) {
    for (GyroUnit gu : gus) {
      for (AccUnit au : aus) {
        Config c;
        c.acc_range_g = range;
        c.gyro_unit = gu;
        c.acc_unit = au;
        c.incl_unit = au;
        Bytes s;
        std::vector<RawDatagram> sent;
        for (int i = 0; i < 4; ++i) {
          sent.push_back(randomRaw(0xA7, rng, uint8_t(16 * i)));
          append(s, sent.back(), false);
        }
        const Decoded d = decodeAll(s, c);
        QCOMPARE(d.stats.frames, uint64_t(4));
        for (size_t i = 0; i < 4; ++i) {
          const StimSample& x = d.sink.stims[i];
          QVERIFY(matches(x, sent[i], c));
          QCOMPARE(x.gyr_output,
                   gu == GyroUnit::Increment ? StimOutput::Increment : StimOutput::Rate);
          QCOMPARE(x.acc_output,
                   au == AccUnit::Increment ? StimOutput::Increment : StimOutput::Rate);
          QCOMPARE(x.incl_output, x.acc_output);
        }
        // Full-scale spot checks in SI: one LSB of each.
        RawDatagram one;
        one.id = 0xA7;
        one.gyr = {1, 0, 0};
        one.acc = {1, 0, 0};
        one.incl = {1, 0, 0};
        uint8_t b[64];
        QCOMPARE(encodeRaw(one, false, b, sizeof b), size_t(59));
        StimSample x;
        QCOMPARE(parseDatagram(b, 59, c, x), ParseResult::Ok);
        EXACT(x.gyr[0], gyrLsbT(gu));
        EXACT(x.acc[0], accLsbT(range, au));
        EXACT(x.incl[0], inclLsbT(au));
      }
    }
  }
  // Sanity of the independent table itself against the datasheet numbers.
  QCOMPARE(accLsbT(10, AccUnit::Acceleration) / kG, 1.9073486328125e-6);             // 1.9 ug
  QCOMPARE(accLsbT(80, AccUnit::Increment), 1.9073486328125e-6);                     // 2^-19 m/s
  QVERIFY(std::fabs(gyrLsbT(GyroUnit::Rate) / kDeg * 3600 - 0.2197265625) < 1e-12);  // 0.22 deg/h
}

void TestStim300::saturationAndRoundTrip() {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> gy(-400 * kDeg, 400 * kDeg), ac(-9 * kG, 9 * kG),
      in(-1.7 * kG, 1.7 * kG), te(-40, 85);
  Config c;  // 10 g; what the simulator uses for 0xA7 at 125 Hz
  for (int i = 0; i < 200; ++i) {
    DatagramValues v;
    for (size_t k = 0; k < 3; ++k) {
      v.gyr[k] = gy(rng);
      v.acc[k] = ac(rng);
      v.incl[k] = in(rng);
    }
    for (double& t : v.temp_degC) t = te(rng);
    v.counter = uint8_t(16 * i);
    v.latency_us = uint16_t(i);
    uint8_t b[64];
    QCOMPARE(encodeDatagram(0xA7, c, v, b, sizeof b), size_t(59));
    StimSample s;
    QCOMPARE(parseDatagram(b, 59, c, s), ParseResult::Ok);
    for (size_t k = 0; k < 3; ++k) {
      QVERIFY(std::fabs(s.gyr[k] - v.gyr[k]) <= 0.5 * gyrLsbT(GyroUnit::Rate));
      QVERIFY(std::fabs(s.acc[k] - v.acc[k]) <= 0.5 * accLsbT(10, AccUnit::Acceleration));
      QVERIFY(std::fabs(s.incl[k] - v.incl[k]) <= 0.5 * inclLsbT(AccUnit::Acceleration));
    }
    for (size_t k = 0; k < 9; ++k) QVERIFY(std::fabs(s.temp_degC[k] - v.temp_degC[k]) <= 1.0 / 512);
    // Encoding the decoded values again gives the same bytes.
    DatagramValues w = v;
    for (size_t k = 0; k < 3; ++k) {
      w.gyr[k] = s.gyr[k];
      w.acc[k] = s.acc[k];
      w.incl[k] = s.incl[k];
    }
    for (size_t k = 0; k < 9; ++k) w.temp_degC[k] = s.temp_degC[k];
    uint8_t b2[64];
    QCOMPARE(encodeDatagram(0xA7, c, w, b2, sizeof b2), size_t(59));
    QVERIFY(std::memcmp(b, b2, 59) == 0);
  }
  // Saturation at the int24 / int16 limits.
  DatagramValues v;
  v.gyr = {1e9, -1e9, std::numeric_limits<double>::infinity()};
  v.acc = {100 * kG, -100 * kG, kNaN};
  v.temp_degC[0] = 1000;
  v.temp_degC[1] = -1000;
  v.aux = 100.0;  // s: saturates at 2^23 - 1 us
  uint8_t b[64];
  QCOMPARE(encodeDatagram(0xF5, c, v, b, sizeof b), size_t(46));
  RawDatagram r;
  QCOMPARE(parseRaw(b, 46, r), ParseResult::Ok);
  QCOMPARE(r.gyr[0], 8388607);
  QCOMPARE(r.gyr[1], -8388608);
  QCOMPARE(r.gyr[2], 8388607);
  QCOMPARE(r.acc[0], 8388607);
  QCOMPARE(r.acc[1], -8388608);
  QCOMPARE(r.acc[2], 0);
  QCOMPARE(r.temp[0], int16_t(32767));
  QCOMPARE(r.temp[1], int16_t(-32768));
  QCOMPARE(r.aux, 8388607);
  StimSample s;
  QCOMPARE(parseDatagram(b, 46, c, s), ParseResult::Ok);
  EXACT(s.aux, 8388607e-6);
  EXACT(s.gyr[0], 8388607 * 0x1p-14 * kDeg);  // 512 deg/s - 1 LSB
}

void TestStim300::integratedWrapAround() {
  Config c;
  c.gyro_unit = GyroUnit::Integrated;
  c.acc_unit = AccUnit::IntegratedMps;
  c.incl_unit = AccUnit::IntegratedGs;
  c.acc_range_g = 30;
  // Raw level: integrated counts stepping across the int24 wrap.
  const int32_t steps[3] = {5, -7, 123457};
  Bytes s;
  std::array<int32_t, 3> acc{8388600, -8388600, 0};
  for (int i = 0; i < 30; ++i) {
    RawDatagram r;
    r.id = 0xA7;
    for (size_t k = 0; k < 3; ++k) {
      r.gyr[k] = acc[k];
      r.acc[k] = acc[k];
      r.incl[k] = acc[k];
      int64_t n = int64_t(acc[k]) + steps[k];
      n = ((n + (1 << 23)) % (1 << 24) + (1 << 24)) % (1 << 24) - (1 << 23);
      acc[k] = int32_t(n);
    }
    r.counter = uint8_t(16 * i);
    append(s, r, false);
  }
  const Decoded d = decodeAll(s, c);
  QCOMPARE(d.stats.frames, uint64_t(30));
  QCOMPARE(d.stats.invalid_samples, uint64_t(0));
  const StimSample& f = d.sink.stims[0];
  QVERIFY(std::isnan(f.gyr[0]) && std::isnan(f.acc[1]) && std::isnan(f.incl[2]));
  QVERIFY(!f.gyr_valid && !f.acc_valid && !f.incl_valid);
  for (size_t i = 1; i < 30; ++i) {
    const StimSample& x = d.sink.stims[i];
    QVERIFY(x.gyr_valid && x.acc_valid && x.incl_valid);
    QCOMPARE(x.gyr_output, StimOutput::Increment);
    QCOMPARE(x.acc_output, StimOutput::Increment);
    QCOMPARE(x.incl_output, StimOutput::Increment);
    for (size_t k = 0; k < 3; ++k) {
      EXACT(x.gyr[k], steps[k] * 0x1p-21 * kDeg);
      EXACT(x.acc[k], steps[k] * 0x1p-21);
      EXACT(x.incl[k], steps[k] * 0x1p-25 * kG);
    }
  }
  // SI level: an integrated angle running through +4 deg (the wrap), encoded
  // by the encoder's wrapping, differenced back to the per-sample increment.
  Config g;
  g.gyro_unit = GyroUnit::Integrated;
  Bytes s2;
  const double inc = 0.01 * kDeg;
  for (int i = 0; i < 1000; ++i) {
    DatagramValues v;
    v.gyr = {3.0 * kDeg + i * inc, -3.0 * kDeg - i * inc, 0};
    v.counter = uint8_t(16 * i);
    uint8_t b[32];
    QCOMPARE(encodeDatagram(0x90, g, v, b, sizeof b), size_t(18));
    s2.insert(s2.end(), b, b + 18);
  }
  const Decoded d2 = decodeAll(s2, g);
  QCOMPARE(d2.stats.frames, uint64_t(1000));
  double sum = 0;
  for (size_t i = 1; i < 1000; ++i) {
    QVERIFY(std::fabs(d2.sink.stims[i].gyr[0] - inc) <= 0x1p-21 * kDeg);
    QVERIFY(std::fabs(d2.sink.stims[i].gyr[1] + inc) <= 0x1p-21 * kDeg);
    sum += d2.sink.stims[i].gyr[0];
  }
  QVERIFY(std::fabs(sum - 999 * inc) <= 0x1p-21 * kDeg + 1e-12);  // 9.99 deg: wrapped twice
}

void TestStim300::chunkingInvariance() {
  std::mt19937 rng(2024);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<size_t> glen(0, 30), idpick(0, std::size(kIds) - 1);
  Bytes s;
  Config cfg;
  cfg.acc_range_g = 30;
  cfg.crlf = true;
  uint8_t b[40];
  const size_t cn = encodeConfigDatagram(cfg, b, sizeof b);
  QCOMPARE(cn, size_t(28));
  s.insert(s.end(), b, b + cn);
  const Bytes pn = specialDatagram(0xB3, 20, '7');
  s.insert(s.end(), pn.begin(), pn.end());
  s.push_back(0x0D);
  s.push_back(0x0A);
  for (int i = 0; i < 300; ++i) {
    RawDatagram r = randomRaw(kIds[idpick(rng)].id, rng, uint8_t(16 * i + (i % 7 == 0 ? 16 : 0)));
    if (i % 11 == 0) r.gyr_status = 0x40;
    append(s, r, i % 2 == 0);
    if (i % 3 == 0) s.push_back(0x0D);  // a lone CR
    const size_t g = glen(rng);
    for (size_t k = 0; k < g; ++k) s.push_back(uint8_t(byte(rng)));
  }
  append(s, randomRaw(0x90, rng, 0), false);
  s.insert(s.end(), b, b + 20);  // truncated tail, where the next datagram was due
  const Decoded whole = decodeAll(s);
  QVERIFY(whole.stats.frames > 250);
  QVERIFY(whole.stats.skipped_bytes > 0);
  QVERIFY(whole.stats.gaps > 0);
  QVERIFY(whole.stats.invalid_samples > 0);
  QCOMPARE(whole.stats.truncated, uint64_t(1));
  for (size_t chunk : {size_t(1), size_t(2), size_t(17), size_t(63), size_t(64), size_t(4097)}) {
    const Decoded part = decodeAll(s, {}, chunk);
    QVERIFY2(sameStats(whole.stats, part.stats), qPrintable(QString::number(chunk)));
    QCOMPARE(part.sink.stims.size(), whole.sink.stims.size());
    for (size_t i = 0; i < whole.sink.stims.size(); ++i)
      QVERIFY(sameSample(part.sink.stims[i], whole.sink.stims[i]));
  }
  // Random chunk sizes.
  Stim300Decoder dec;
  CollectingSink sink;
  std::uniform_int_distribution<size_t> cl(0, 200);
  for (size_t i = 0; i < s.size();) {
    const size_t n = std::min(cl(rng), s.size() - i);
    dec.feed(s.data() + i, n, sink);
    i += n;
  }
  dec.finish(sink);
  QVERIFY(sameStats(whole.stats, dec.stats()));
  QCOMPARE(sink.stims.size(), whole.sink.stims.size());
  for (size_t i = 0; i < sink.stims.size(); ++i)
    QVERIFY(sameSample(sink.stims[i], whole.sink.stims[i]));
}

void TestStim300::configDatagram() {
  // Encoder and parser agree for every code.
  const GyroUnit gus[] = {GyroUnit::Rate, GyroUnit::Increment, GyroUnit::AverageRate,
                          GyroUnit::Integrated};
  int combos = 0;
  for (int range : {5, 10, 30, 80})
    for (GyroUnit gu : gus)
      for (int au = 0; au <= 4; ++au)
        for (const IdLen& e : kIds)
          for (int rate : {0, 125, 2000})
            for (bool crlf : {false, true}) {
              Config c;
              c.acc_range_g = range;
              c.gyro_unit = gu;
              c.acc_unit = AccUnit(au);
              c.incl_unit = AccUnit(4 - au);
              c.datagram_id = e.id;
              c.sample_rate_hz = rate;
              c.crlf = crlf;
              uint8_t b[32];
              QCOMPARE(encodeConfigDatagram(c, b, sizeof b), size_t(crlf ? 28 : 26));
              QCOMPARE(b[0], uint8_t(crlf ? 0xBD : 0xBC));
              auto back = parseConfigDatagram(b, 26);
              QVERIFY2(back, back ? "" : back.error().message.c_str());
              QVERIFY(*back == c);
              ++combos;
            }
  QCOMPARE(combos, 4 * 4 * 5 * 24 * 3 * 2);
  Config bad;
  bad.acc_range_g = 20;
  uint8_t b[32];
  QCOMPARE(encodeConfigDatagram(bad, b, sizeof b), size_t(0));

  // The decoder picks the range and units up from the stream.
  Config c;
  c.acc_range_g = 80;
  c.acc_unit = AccUnit::Increment;
  c.crlf = true;
  Bytes s(b, b + encodeConfigDatagram(c, b, sizeof b));
  std::mt19937 rng(3);
  std::vector<RawDatagram> sent;
  for (int i = 0; i < 5; ++i) {
    sent.push_back(randomRaw(0xA5, rng, uint8_t(16 * i)));
    append(s, sent.back(), true);
  }
  Stim300Decoder dec;  // 10 g by default
  QVERIFY(!dec.sawConfigDatagram());
  CollectingSink sink;
  dec.feed(s.data(), s.size(), sink);
  dec.finish(sink);
  QVERIFY(dec.sawConfigDatagram());
  QVERIFY(dec.config() == c);
  QCOMPARE(dec.config().acc_range_g, 80);
  QCOMPARE(dec.specialDatagrams(), uint64_t(1));
  QCOMPARE(dec.stats().frames, uint64_t(5));
  QCOMPARE(dec.stats().skipped_bytes, uint64_t(0));
  for (size_t i = 0; i < 5; ++i) {
    QVERIFY(matches(sink.stims[i], sent[i], c));
    EXACT(sink.stims[i].acc[0], sent[i].acc[0] * 0x1p-19);  // 80 g: 2^-19 m/s
    QCOMPARE(sink.stims[i].acc_output, StimOutput::Increment);
  }

  // A configuration datagram with an unknown range code: malformed, ignored.
  uint8_t m[32];
  Config plain;
  QCOMPARE(encodeConfigDatagram(plain, m, sizeof m), size_t(26));
  m[17] = 0x55;  // code 5 is no range
  const uint32_t crc = datagramCrc(m, 22);
  for (int k = 0; k < 4; ++k) m[22 + k] = uint8_t(crc >> (24 - 8 * k));
  Stim300Decoder dec2(c);
  CollectingSink sink2;
  dec2.feed(m, 26, sink2);
  dec2.finish(sink2);
  QCOMPARE(dec2.stats().malformed, uint64_t(1));
  QVERIFY(!dec2.sawConfigDatagram());
  QVERIFY(dec2.config() == c);
  QVERIFY(dec2.stats().first_problem.find("byte 17") != std::string::npos);
  QVERIFY(dec2.stats().first_problem.find("range code 5") != std::string::npos);
}

void TestStim300::specialDatagramsSkipped() {
  std::mt19937 rng(11);
  Bytes s;
  std::vector<RawDatagram> sent;
  const uint8_t specials[] = {0xB1, 0xB3, 0xB5, 0xB7, 0xD1, 0xBE};
  for (int i = 0; i < 6; ++i) {
    const Bytes sp = specialDatagram(specials[i], specialDatagramLength(specials[i]), 'A');
    s.insert(s.end(), sp.begin(), sp.end());
    if (specials[i] & 0x02) {
      s.push_back(0x0D);
      s.push_back(0x0A);
    }
    sent.push_back(randomRaw(0x93, rng, uint8_t(32 * i)));
    append(s, sent.back(), false);
  }
  Stim300Decoder dec;
  CollectingSink sink;
  dec.feed(s.data(), s.size(), sink);
  dec.finish(sink);
  QCOMPARE(dec.specialDatagrams(), uint64_t(6));
  QVERIFY(!dec.sawConfigDatagram());
  QCOMPARE(dec.stats().frames, uint64_t(6));
  QCOMPARE(dec.stats().skipped_bytes, uint64_t(0));
  QCOMPARE(dec.stats().crc_errors, uint64_t(0));
  QCOMPARE(dec.stats().unknown_packets, uint64_t(0));
  QCOMPARE(dec.stats().malformed, uint64_t(0));
  for (size_t i = 0; i < 6; ++i) QVERIFY(matches(sink.stims[i], sent[i], Config{}));
}

void TestStim300::statusBitsFlagInvalid() {
  std::mt19937 rng(13);
  Bytes s;
  std::vector<RawDatagram> sent;
  for (int i = 0; i < 6; ++i) {
    RawDatagram r = randomRaw(0xF7, rng, uint8_t(16 * i));
    if (i == 1) r.gyr_status = 0x40;   // start-up
    if (i == 2) r.acc_status = 0x14;   // overload, Z
    if (i == 3) r.incl_status = 0x80;  // system integrity
    if (i == 4) r.temp_status = {0, 0x20, 0};
    if (i == 5) r.aux_status = 0x01;
    sent.push_back(r);
    append(s, r, false);
  }
  const Decoded d = decodeAll(s);
  QCOMPARE(d.stats.frames, uint64_t(6));
  QCOMPARE(d.stats.invalid_samples, uint64_t(5));
  const auto& x = d.sink.stims;
  QVERIFY(x[0].gyr_valid && x[0].acc_valid && x[0].incl_valid);
  QVERIFY(!x[1].gyr_valid && x[1].acc_valid && x[1].incl_valid);
  QCOMPARE(x[1].gyr_status, uint8_t(0x40));
  QCOMPARE(x[1].gyr[0], sent[1].gyr[0] * gyrLsbT(GyroUnit::Rate));  // still delivered
  QVERIFY(x[2].gyr_valid && !x[2].acc_valid && x[2].incl_valid);
  QCOMPARE(x[2].acc_status, uint8_t(0x14));
  QVERIFY(x[3].gyr_valid && x[3].acc_valid && !x[3].incl_valid);
  QVERIFY(x[4].gyr_valid && x[4].acc_valid && x[4].incl_valid);
  QVERIFY(!std::isnan(x[4].temp_degC[0]) && std::isnan(x[4].temp_degC[3]) &&
          std::isnan(x[4].temp_degC[5]) && !std::isnan(x[4].temp_degC[6]));
  QVERIFY(std::isnan(x[5].aux) && !std::isnan(x[4].aux));
}

void TestStim300::truncatedTail() {
  std::mt19937 rng(17);
  Bytes s;
  for (int i = 0; i < 3; ++i) append(s, randomRaw(0xA7, rng, uint8_t(16 * i)), true);
  Bytes last;
  append(last, randomRaw(0xA7, rng, 48), false);
  s.insert(s.end(), last.begin(), last.begin() + 30);
  Stim300Decoder dec;
  CollectingSink sink;
  dec.feed(s.data(), s.size(), sink);
  QCOMPARE(dec.stats().frames, uint64_t(3));
  QCOMPARE(dec.bufferedBytes(), size_t(30));
  QCOMPARE(dec.stats().truncated, uint64_t(0));
  dec.finish(sink);
  QCOMPARE(dec.stats().frames, uint64_t(3));
  QCOMPARE(dec.stats().truncated, uint64_t(1));
  QCOMPARE(dec.stats().skipped_bytes, uint64_t(30));
  QCOMPARE(dec.stats().crc_errors, uint64_t(0));
  QCOMPARE(dec.bufferedBytes(), size_t(0));
  QCOMPARE(dec.stats().first_problem,
           std::string("byte ") + std::to_string(3 * 61) +
               ": STIM300 input ends inside a datagram (identifier 0xA7)");
  // A complete stream ending in CR LF is not truncated.
  Bytes ok;
  append(ok, randomRaw(0x90, rng, 0), true);
  const Decoded d = decodeAll(ok);
  QCOMPARE(d.stats.truncated, uint64_t(0));
  QCOMPARE(d.stats.skipped_bytes, uint64_t(0));
  QCOMPARE(d.stats.frames, uint64_t(1));
}

void TestStim300::counterGapsAndTime() {
  auto run = [](const std::vector<int>& counters) {
    Bytes s;
    for (int c : counters) {
      RawDatagram r;
      r.id = 0x90;
      r.counter = uint8_t(c & 0xFF);
      append(s, r, false);
    }
    return decodeAll(s);
  };
  {
    // 125 Hz: step 16, wrapping at 256; one datagram missing (48).
    const Decoded d =
        run({0, 16, 32, 64, 80, 96, 112, 128, 144, 160, 176, 192, 208, 224, 240, 256, 272});
    QCOMPARE(d.stats.gaps, uint64_t(1));
    QCOMPARE(d.stats.lost_packets, uint64_t(1));
    EXACT(d.sink.stims.back().t_s, 272.0 / 2000.0);  // unwrapped across 255 -> 0
    QCOMPARE(d.sink.stims.back().seq, uint32_t(16));
    QCOMPARE(d.sink.stims.back().counter, uint8_t(16));
  }
  {
    // External-trigger jitter of one count is no gap; three missing are one gap.
    const Decoded d = run({5, 21, 37, 52, 69, 85, 101, 165, 181, 197});
    QCOMPARE(d.stats.gaps, uint64_t(1));
    QCOMPARE(d.stats.lost_packets, uint64_t(3));
  }
  {
    // Rate change 16 -> 8 counts one gap, then the new step is established.
    const Decoded d = run({0, 16, 32, 48, 56, 64, 72, 80, 88});
    QCOMPARE(d.stats.gaps, uint64_t(1));
    QCOMPARE(d.stats.lost_packets, uint64_t(0));
  }
  {
    // 2000 Hz: step 1, any other step is a gap.
    const Decoded d = run({250, 251, 252, 253, 255, 256, 257, 259});
    QCOMPARE(d.stats.gaps, uint64_t(2));
    QCOMPARE(d.stats.lost_packets, uint64_t(2));
    EXACT(d.sink.stims.front().t_s, 250.0 / 2000.0);
    EXACT(d.sink.stims.back().t_s, 259.0 / 2000.0);
  }
}

void TestStim300::garbageBoundedMemory() {
  constexpr size_t kTotal = 10u << 20;
  std::mt19937 rng(300);
  Bytes chunk(65536);
  Stim300Decoder dec;
  CollectingSink sink;
  size_t maxBuffered = 0;
  for (size_t fed = 0; fed < kTotal; fed += chunk.size()) {
    for (size_t i = 0; i < chunk.size(); i += 4) {
      const uint32_t v = rng();
      std::memcpy(chunk.data() + i, &v, 4);
    }
    dec.feed(chunk.data(), chunk.size(), sink);
    maxBuffered = std::max(maxBuffered, dec.bufferedBytes());
    QVERIFY(dec.bufferCapacity() <= Stim300Decoder::kWorkBytes + kMaxDatagramLength);
  }
  dec.finish(sink);
  QVERIFY(maxBuffered < kMaxDatagramLength);
  QCOMPARE(sink.stims.size(), size_t(0));
  QCOMPARE(dec.stats().frames, uint64_t(0));
  QCOMPARE(dec.stats().skipped_bytes, uint64_t(kTotal));
  QCOMPARE(dec.stats().crc_errors, uint64_t(0));  // never in sync
  QCOMPARE(dec.stats().truncated, uint64_t(0));
  QCOMPARE(dec.specialDatagrams(), uint64_t(0));
}

QTEST_APPLESS_MAIN(TestStim300)
#include "TestStim300.moc"
