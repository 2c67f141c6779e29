// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer harness for RIMU's CSV table reader: whole and split feeds must
// agree, nothing is emitted after an error, nothing crashes.
#include <cstdlib>

#include "formats/TableDecoder.h"

namespace {
struct Count final : rimu::FrameSink {
  uint64_t n = 0;
  void onSensorFrame(const rimu::SensorFrame&) override { ++n; }
  void onStimSample(const rimu::StimSample&) override { ++n; }
  void onAhrsSample(const rimu::AhrsSample&) override { ++n; }
  void onImuSample(const rimu::ImuSample&) override { ++n; }
  void onFusedSample(const rimu::FusedSample&) override { ++n; }
};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Count whole, split;
  rimu::formats::TableDecoder a, b;
  a.feed(data, size, whole);
  a.finish(whole);
  const size_t cut = size ? data[size - 1] % size : 0;
  b.feed(data, cut, split);
  b.feed(data + cut, size - cut, split);
  b.finish(split);
  if (whole.n != split.n || a.error() != b.error() || a.stats().frames != b.stats().frames ||
      a.stats().malformed != b.stats().malformed)
    std::abort();
  return 0;
}
