// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A device's output FIFO: whole packets in, bytes out, and never a partial
// packet on the wire. The cube's firmware queues its packets for the USB CDC
// endpoint; when the host reads too slowly the queue fills, and a device must
// then drop *whole* packets (docs/protocol.md section 3: "a device never
// emits a partial packet"). The host sees the drop as a gap in the sequence
// counter (DecodeStats::gaps / lost_packets), never as a CRC error.
//
// Rule: when a push would exceed the capacity, the oldest packets that have
// not started leaving are dropped, down to half the capacity (a live view
// wants the newest data; dropping in bulk keeps the cost per packet
// constant); the packet being sent is always finished. A packet
// larger than the whole capacity is dropped on arrival. Packets are the
// 0x00-terminated COBS chunks of RIMU protocol v1; bytes after the last
// delimiter of a push wait for the rest of their packet.
//
// Used by `rimu simulate --pty` (app/cli/SimulateCommand.cpp); the
// in-process demo device hands whole produce() buffers to its sink and needs
// none. Not thread-safe.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <vector>

namespace rimu {

class PacketFifo {
 public:
  explicit PacketFifo(size_t capacity_bytes);

  // Appends wire bytes (any split: a packet may continue in the next push).
  void push(const uint8_t* p, size_t n);
  // The bytes ready to leave, front first: whole packets, the first possibly
  // partly sent already.
  const uint8_t* data() const { return buf_.data() + head_; }
  size_t size() const { return ready_ - head_; }
  // n bytes of data() have left (n <= size()).
  void consume(size_t n);

  size_t capacity() const { return capacity_; }
  uint64_t droppedPackets() const { return dropped_packets_; }
  uint64_t droppedBytes() const { return dropped_bytes_; }
  bool empty() const { return size() == 0; }

 private:
  void enqueue(const uint8_t* p, size_t n);  // one whole packet, delimiter included
  void compact();

  size_t capacity_;
  std::vector<uint8_t> buf_;    // [head_, ready_): whole packets; [ready_, end): unfinished one
  size_t head_ = 0, ready_ = 0;
  std::deque<size_t> lengths_;  // lengths of the whole packets in [head_, ready_), front first
  size_t sent_of_front_ = 0;    // bytes of the front packet already consumed
  uint64_t dropped_packets_ = 0, dropped_bytes_ = 0;
};

}  // namespace rimu
