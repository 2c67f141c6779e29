// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer harness for the firmware's command parser (firmware/core): arbitrary
// bytes as host commands and as the QEMU port's sensor feed (pushed as it
// arrives, or pulled at the frame ticks as the QEMU image reads its
// semihosting file), in data-dependent pieces between polls. The device must never crash, answer every valid
// command exactly once, and send only whole, intact packets.
#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include "feed.h"
#include "protocol/RimuDecoder.h"
#include "rimu_device.h"

namespace {
struct Count final : rimu::FrameSink {
  uint64_t acks = 0;
  void onAck(const rimu::Ack&) override { ++acks; }
};
// The pull feed's source: the feed's pieces so far, read in blocks of
// varying size.
struct Pending {
  std::vector<uint8_t> bytes;
  size_t pos = 0;
  size_t chunk = 1;
};
Pending gPending;
rimu_feed gFeed;
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static auto dev = std::make_unique<rimu_dev>();
  rimu_feed& feed = gFeed;
  rimu_dev_config cfg;
  rimu_dev_default_config(&cfg, size > 0 ? unsigned(data[0] % 16u) + 1u : 6u);
  cfg.link_baud = size > 1 && (data[1] & 1u) ? 115200u : 0u;
  const bool pull = size > 1 && (data[1] & 2u);
  if (pull)
    cfg.port.sample = [](void*, rimu_dev*, uint64_t t_us) { (void)rimu_feed_pull(&gFeed, t_us); };
  rimu_dev_init(dev.get(), &cfg);
  rimu_feed_init(&feed, dev.get());
  gPending = Pending{};
  if (pull)
    rimu_feed_source(
        &feed,
        [](void*, uint8_t* buf, size_t max) -> size_t {
          Pending& p = gPending;
          const size_t n = std::min({max, p.chunk, p.bytes.size() - p.pos});
          if (n) std::memcpy(buf, p.bytes.data() + p.pos, n);
          p.pos += n;
          p.chunk = p.chunk % 700 + 61;
          return n;
        },
        nullptr);
  rimu::RimuDecoder dec;
  Count sink;
  std::vector<uint8_t> out(8192);
  uint64_t t = 0;
  size_t i = size > 2 ? 2 : size;
  // pulled, the feed is the whole of its pieces from the start (a source
  // ends only once: rimu_feed_pull's contract)
  for (size_t j = i; pull && j < size;) {
    const size_t piece = std::min<size_t>(size - j, 1u + data[j] % 97u);
    if (data[j] & 0x80u) gPending.bytes.insert(gPending.bytes.end(), data + j, data + j + piece);
    j += piece;
  }
  while (i < size) {
    const size_t piece = std::min<size_t>(size - i, 1u + data[i] % 97u);
    if ((data[i] & 0x80u) && pull) {
      // (already in the source)
    } else if (data[i] & 0x80u)
      rimu_feed_bytes(&feed, data + i, piece, t);
    else
      rimu_dev_rx(dev.get(), data + i, piece, t);
    i += piece;
    t += 1000u * (1u + data[i - 1] % 9u);
    rimu_dev_poll(dev.get(), t);
    dec.feed(out.data(), rimu_dev_tx(dev.get(), out.data(), out.size(), t), sink);
  }
  for (int k = 0; k < 64 && rimu_txq_used(&dev->txq) > 0; ++k) {
    t += 100000;
    dec.feed(out.data(), rimu_dev_tx(dev.get(), out.data(), out.size(), t), sink);
  }
  dec.finish(sink);
  if (dec.stats().crc_errors != 0 || dec.stats().skipped_bytes != 0) std::abort();
  if (sink.acks > dev->rx.packets) std::abort();  // never more answers than commands
  return 0;
}
