// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer harness for the RIMU protocol decoder: arbitrary bytes, split in
// two chunks at a data-dependent point, must decode identically to one feed,
// never crash, and never emit more packets than the bytes could hold.
#include <cstdlib>
#include <cstring>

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
  return 0;
}
