// SPDX-License-Identifier: GPL-3.0-or-later
// The device's output FIFO (issue 16): a slow reader makes it drop whole
// packets, never part of one, and whatever leaves decodes without a CRC error.
#include <QTest>
#include <random>

#include "CollectingSink.h"
#include "StreamBuilder.h"
#include "protocol/PacketFifo.h"
#include "protocol/RimuDecoder.h"

using namespace rimu;
using rimu::test::CollectingSink;
using rimu::test::StreamBuilder;

namespace {
std::vector<size_t> packetLengths(const std::vector<uint8_t>& bytes) {
  std::vector<size_t> out;
  size_t start = 0;
  for (size_t i = 0; i < bytes.size(); ++i)
    if (bytes[i] == 0) {
      out.push_back(i + 1 - start);
      start = i + 1;
    }
  return out;
}
}  // namespace

class TestPacketFifo : public QObject {
  Q_OBJECT
 private slots:
  void passesEverythingWhenTheReaderKeepsUp() {
    StreamBuilder sb(6);
    sb.frames(500);
    PacketFifo fifo(8192);
    std::vector<uint8_t> wire;
    std::mt19937 rng(1);
    size_t at = 0;
    while (at < sb.bytes.size()) {  // pushes split anywhere, reads of any size
      const size_t n = std::min(sb.bytes.size() - at, size_t(rng() % 700 + 1));
      fifo.push(sb.bytes.data() + at, n);
      at += n;
      while (!fifo.empty()) {
        const size_t take = std::min(fifo.size(), size_t(rng() % 300 + 1));
        wire.insert(wire.end(), fifo.data(), fifo.data() + take);
        fifo.consume(take);
      }
    }
    QCOMPARE(fifo.droppedPackets(), uint64_t(0));
    QVERIFY(wire == sb.bytes);
  }

  void aSlowReaderLosesWholePacketsOnly() {
    StreamBuilder sb(6);
    sb.frames(3000);
    const std::vector<size_t> lengths = packetLengths(sb.bytes);
    PacketFifo fifo(4096);
    std::vector<uint8_t> wire;
    std::mt19937 rng(2);
    size_t at = 0;
    for (size_t k = 0; k < lengths.size(); ++k) {
      fifo.push(sb.bytes.data() + at, lengths[k]);
      at += lengths[k];
      QVERIFY(fifo.size() <= fifo.capacity());
      // The reader takes a few bytes now and then: far slower than the stream,
      // and it stops in the middle of packets.
      if (k % 4 == 0 && !fifo.empty()) {
        const size_t take = std::min(fifo.size(), size_t(rng() % 90 + 1));
        wire.insert(wire.end(), fifo.data(), fifo.data() + take);
        fifo.consume(take);
      }
    }
    while (!fifo.empty()) {  // the reader catches up at the end
      wire.insert(wire.end(), fifo.data(), fifo.data() + fifo.size());
      fifo.consume(fifo.size());
    }
    QVERIFY(fifo.droppedPackets() > 1000);
    QCOMPARE(wire.size() + fifo.droppedBytes(), sb.bytes.size());

    RimuDecoder dec;
    CollectingSink sink;
    dec.feed(wire.data(), wire.size(), sink);
    dec.finish(sink);
    const DecodeStats& s = dec.stats();
    QCOMPARE(s.crc_errors, uint64_t(0));
    QCOMPARE(s.skipped_bytes, uint64_t(0));
    QCOMPARE(s.truncated, uint64_t(0));
    QVERIFY(s.gaps > 0);
    // Every packet that left is whole: those lost are exactly those dropped.
    QCOMPARE(s.lost_packets + uint64_t(packetLengths(wire).size()), uint64_t(lengths.size()));
  }

  void thePacketBeingSentIsFinishedAndTheOldestAreDropped() {
    // Three 10-byte packets (9 bytes + delimiter) in a 25-byte FIFO.
    auto packet = [](uint8_t tag) {
      std::vector<uint8_t> p(9, tag);
      p.push_back(0);
      return p;
    };
    PacketFifo fifo(25);
    const auto a = packet(1), b = packet(2), c = packet(3), d = packet(4);
    fifo.push(a.data(), a.size());
    fifo.push(b.data(), b.size());
    fifo.consume(4);  // a is leaving
    fifo.push(c.data(), c.size());  // 6 + 10 + 10 > 25: b, the oldest not started, goes
    QCOMPARE(fifo.droppedPackets(), uint64_t(1));
    QCOMPARE(fifo.size(), size_t(16));
    QCOMPARE(int(fifo.data()[0]), 1);  // the rest of a first...
    QCOMPARE(int(fifo.data()[6]), 3);  // ...then c
    fifo.consume(fifo.size());
    std::vector<uint8_t> big(40, 7);  // larger than the whole FIFO
    big.push_back(0);
    fifo.push(big.data(), big.size());
    QCOMPARE(fifo.droppedPackets(), uint64_t(2));
    QVERIFY(fifo.empty());
    // A packet split over two pushes waits for its end.
    fifo.push(d.data(), 5);
    QVERIFY(fifo.empty());
    fifo.push(d.data() + 5, d.size() - 5);
    QCOMPARE(fifo.size(), d.size());
  }
};

QTEST_GUILESS_MAIN(TestPacketFifo)
#include "TestPacketFifo.moc"
