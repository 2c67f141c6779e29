// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer harness for the STIM300 datagram decoder: the input is decoded in
// one piece and in two pieces split at a point taken from the data; both must
// give the same samples and counts, and the counts must be consistent.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "protocol/Stim300.h"

namespace {

using namespace rimu;
using namespace rimu::stim300;

struct Sink : FrameSink {
  std::vector<StimSample> s;
  void onStimSample(const StimSample& x) override { s.push_back(x); }
};

void check(bool ok) {
  if (!ok) std::abort();
}

bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

bool sameSample(const StimSample& a, const StimSample& b) {
  bool eq = a.t_s == b.t_s && a.seq == b.seq && a.id == b.id && a.counter == b.counter &&
            a.latency_s == b.latency_s && a.gyr_valid == b.gyr_valid &&
            a.acc_valid == b.acc_valid && a.incl_valid == b.incl_valid && same(a.aux, b.aux);
  for (size_t k = 0; k < 3; ++k)
    eq = eq && same(a.gyr[k], b.gyr[k]) && same(a.acc[k], b.acc[k]) && same(a.incl[k], b.incl[k]);
  for (size_t k = 0; k < 9; ++k) eq = eq && same(a.temp_degC[k], b.temp_degC[k]);
  return eq;
}

Config configFrom(uint8_t b) {
  static constexpr int kRanges[4] = {5, 10, 30, 80};
  Config c;
  c.acc_range_g = kRanges[b & 3];
  c.gyro_unit = GyroUnit((b >> 2) & 3);
  c.acc_unit = AccUnit(((b >> 4) & 7) % 5);
  c.incl_unit = c.acc_unit;
  c.crlf = (b & 0x80) != 0;
  return c;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const Config cfg = size > 0 ? configFrom(data[0]) : Config{};
  const size_t split = size > 1 ? (size_t(data[1]) * 257 + data[0]) % (size + 1) : 0;

  Stim300Decoder whole(cfg), parts(cfg);
  Sink a, b;
  whole.feed(data, size, a);
  whole.finish(a);
  parts.feed(data, split, b);
  check(parts.bufferedBytes() < kMaxDatagramLength);
  parts.feed(data + split, size - split, b);
  check(parts.bufferedBytes() < kMaxDatagramLength);
  parts.finish(b);

  const DecodeStats& s = whole.stats();
  const DecodeStats& t = parts.stats();
  check(s.frames == a.s.size());
  check(s.frames == t.frames && s.crc_errors == t.crc_errors && s.gaps == t.gaps &&
        s.skipped_bytes == t.skipped_bytes && s.truncated == t.truncated &&
        s.lost_packets == t.lost_packets && s.malformed == t.malformed &&
        s.invalid_samples == t.invalid_samples && s.first_problem == t.first_problem);
  check(a.s.size() == b.s.size());
  for (size_t i = 0; i < a.s.size(); ++i) check(sameSample(a.s[i], b.s[i]));
  check(whole.config() == parts.config());

  // Every byte is either in an accepted datagram or skipped; a datagram has
  // at least kMinDatagramLength bytes.
  check(s.frames <= size / kMinDatagramLength);
  check(s.frames * kMinDatagramLength + s.skipped_bytes <= size);
  check(s.crc_errors <= s.skipped_bytes);
  check(s.truncated <= 1);
  check(s.invalid_samples <= s.frames);
  check(s.gaps <= s.frames);
  check(s.unknown_packets == 0);
  check(s.frames == 0 || !std::isnan(a.s.back().t_s));
  for (size_t i = 0; i < a.s.size(); ++i) {
    const StimSample& x = a.s[i];
    check(x.seq == i);
    check(layoutFor(x.id).valid);
    check(i == 0 || x.t_s >= a.s[i - 1].t_s);
    if (x.gyr_valid) check(x.gyr_status == 0 && std::isfinite(x.gyr[0]));
    if (x.acc_valid) check(x.acc_status == 0 && std::isfinite(x.acc[2]));
  }

  // The one-shot parsers on the raw input.
  RawDatagram r;
  if (parseRaw(data, size, r) == ParseResult::Ok) {
    uint8_t out[kMaxDatagramLength + 2];
    const size_t n = encodeRaw(r, false, out, sizeof out);
    check(n == size && std::memcmp(out, data, n) == 0);  // the datagram, byte for byte
    RawDatagram r2;
    check(parseRaw(out, n, r2) == ParseResult::Ok && r2 == r);
  }
  if (size > 0) {
    if (auto c2 = parseConfigDatagram(data, size)) {
      uint8_t out[32];
      check(encodeConfigDatagram(*c2, out, sizeof out) >= 26);
    }
  }
  return 0;
}
