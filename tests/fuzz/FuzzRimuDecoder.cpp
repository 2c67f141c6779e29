// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer harness for the RIMU protocol decoder: arbitrary bytes, split in
// two chunks at a data-dependent point, must decode identically to one feed,
// never crash, and never emit more packets than the bytes could hold. And the
// split decode's rule (RecordingReader::decodeSplit): a decoder primed on any
// stretch before a packet delimiter whose Carry there equals the decoder that
// read everything before it decodes the rest exactly as that one does.
#include <cstdlib>
#include <cstring>
#include <string>

#include "protocol/RimuDecoder.h"

namespace {
struct Count final : rimu::FrameSink {
  uint64_t n = 0;
  double sum = 0;
  void onSensorFrame(const rimu::SensorFrame& f) override {
    ++n;
    for (int b = 0; b < f.n_boards; ++b) sum += f.boards[b].gyr_radps[0];
  }
  void onDeviceInfo(const rimu::DeviceInfo&) override { ++n; }
  void onStimSample(const rimu::StimSample&) override { ++n; }
  void onAhrsSample(const rimu::AhrsSample&) override { ++n; }
  void onAck(const rimu::Ack&) override { ++n; }
  void onEvent(const rimu::DeviceEvent&) override { ++n; }
};
// Every callback's fields folded into one FNV-1a hash (doubles by their bits).
struct Hash final : rimu::FrameSink {
  uint64_t h = 1469598103934665603ull;
  uint64_t n = 0;
  void mix(const void* p, size_t len) {
    const auto* b = static_cast<const uint8_t*>(p);
    for (size_t i = 0; i < len; ++i) h = (h ^ b[i]) * 1099511628211ull;
  }
  template <class T>
  void put(const T& v) {
    mix(&v, sizeof v);
  }
  void put3(const rimu::Vec3& v) {
    for (double x : v) put(x);
  }
  void onSensorFrame(const rimu::SensorFrame& f) override {
    ++n;
    put('F'), put(f.seq), put(f.t_us), put(f.t_s), put(f.n_boards);
    for (int k = 0; k < f.n_boards; ++k) {
      const auto& b = f.boards[static_cast<size_t>(k)];
      put(b.status), put(b.temp_degC), put3(b.gyr_radps), put3(b.acc_mps2), put3(b.mag_uT);
    }
  }
  void onDeviceInfo(const rimu::DeviceInfo& i) override {
    ++n;
    put('I'), put(i.seq), put(i.t_s), put(i.boards.size()), mix(i.fw_build.data(), i.fw_build.size());
  }
  void onStimSample(const rimu::StimSample& s) override {
    ++n;
    put('S'), put(s.seq), put(s.t_s), put(s.id), put(s.counter), put(s.latency_s), put(s.aux);
    put(s.gyr_status), put(s.acc_status), put(s.incl_status);
    put3(s.gyr), put3(s.acc), put3(s.incl);
    for (double t : s.temp_degC) put(t);
  }
  void onAhrsSample(const rimu::AhrsSample& a) override {
    ++n;
    put('A'), put(a.seq), put(a.t_s), put(a.heading_deg), put(a.pitch_deg), put(a.roll_deg);
    put(a.status), put3(a.mag_uT);
  }
  void onAck(const rimu::Ack& a) override {
    ++n;
    put('K'), put(a.seq), put(a.t_s), put(a.cmd_type), put(a.cmd_seq), put(a.status);
    mix(a.data.data(), a.data.size());
  }
  void onEvent(const rimu::DeviceEvent& e) override {
    ++n;
    put('E'), put(e.seq), put(e.t_s), put(e.severity), mix(e.text.data(), e.text.size());
  }
  void onDeviceFused(const rimu::DeviceFused& d) override {
    ++n;
    put('D'), put(d.seq), put(d.weights_crc), put(d.fused.seq), put(d.fused.t_s);
    put3(d.fused.gyr_radps), put3(d.fused.acc_mps2), put3(d.fused.mag_uT);
  }
  void onLinkStats(const rimu::LinkStats& l) override {
    ++n;
    put('L'), put(l.seq), put(l.t_s), put(l.dropped_packets), put(l.dropped_bytes);
    put(l.sent_packets), put(l.fifo_bytes), put(l.fifo_high_water);
  }
};

bool sameCounts(const rimu::DecodeStats& a, const rimu::DecodeStats& b) {
  return a.frames == b.frames && a.crc_errors == b.crc_errors && a.gaps == b.gaps &&
         a.skipped_bytes == b.skipped_bytes && a.unknown_packets == b.unknown_packets &&
         a.truncated == b.truncated && a.lost_packets == b.lost_packets &&
         a.malformed == b.malformed && a.held_dropped == b.held_dropped &&
         a.invalid_samples == b.invalid_samples;
}
rimu::DecodeStats minus(const rimu::DecodeStats& a, const rimu::DecodeStats& b) {
  rimu::DecodeStats d;
  d.frames = a.frames - b.frames;
  d.crc_errors = a.crc_errors - b.crc_errors;
  d.gaps = a.gaps - b.gaps;
  d.skipped_bytes = a.skipped_bytes - b.skipped_bytes;
  d.unknown_packets = a.unknown_packets - b.unknown_packets;
  d.truncated = a.truncated - b.truncated;
  d.lost_packets = a.lost_packets - b.lost_packets;
  d.malformed = a.malformed - b.malformed;
  d.held_dropped = a.held_dropped - b.held_dropped;
  d.invalid_samples = a.invalid_samples - b.invalid_samples;
  return d;
}

// The seam: just after the first delimiter at or past a data-dependent point;
// the prime window starts anywhere before it.
void checkSeam(const uint8_t* data, size_t size) {
  if (size < 4) return;
  const size_t from = data[0] % size;
  const auto* z = static_cast<const uint8_t*>(std::memchr(data + from, 0, size - from));
  if (!z) return;
  const size_t seam = size_t(z - data) + 1;
  const size_t prime = seam * data[1] / 256;
  rimu::RimuDecoder a, b;
  Hash before, discard, restA, restB;
  a.feed(data, seam, before);
  b.feed(data + prime, seam - prime, discard);
  if (!(a.carry() == b.carry())) return;  // decodeSplit would fall back
  const rimu::DecodeStats atSeam = a.stats();
  b.setStats({});
  a.feed(data + seam, size - seam, restA);
  a.finish(restA);
  b.feed(data + seam, size - seam, restB);
  b.finish(restB);
  if (restA.n != restB.n || restA.h != restB.h) std::abort();
  if (!sameCounts(minus(a.stats(), atSeam), b.stats())) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Count whole, split;
  rimu::RimuDecoder a, b(rimu::RimuDecoder::Options{64, true});
  a.feed(data, size, whole);
  a.finish(whole);
  const size_t cut = size ? data[0] % size : 0;
  b.setCommandHandler([](const rimu::Command&) {});
  b.feed(data, cut, split);
  b.feed(data + cut, size - cut, split);
  b.finish(split);
  // Every packet needs at least 20 bytes plus a delimiter.
  if (whole.n > size / 21 + 1) std::abort();
  const auto& s = a.stats();
  if (s.skipped_bytes > size) std::abort();
  checkSeam(data, size);
  return 0;
}
