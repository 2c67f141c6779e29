// SPDX-License-Identifier: GPL-3.0-or-later
#include "protocol/PacketFifo.h"

#include <cstring>
#include <iterator>

namespace rimu {

PacketFifo::PacketFifo(size_t capacity_bytes) : capacity_(capacity_bytes) {
  buf_.reserve(capacity_bytes);
}

void PacketFifo::push(const uint8_t* p, size_t n) {
  const uint8_t* end = p + n;
  while (p < end) {
    const auto* z = static_cast<const uint8_t*>(std::memchr(p, 0, size_t(end - p)));
    if (!z) {  // the start of a packet whose end comes in a later push
      buf_.insert(buf_.end(), p, end);
      return;
    }
    const size_t len = size_t(z - p) + 1;
    if (buf_.size() == ready_) {
      enqueue(p, len);
    } else {  // the end of a packet begun in an earlier push
      buf_.insert(buf_.end(), p, z + 1);
      std::vector<uint8_t> whole(buf_.begin() + std::ptrdiff_t(ready_), buf_.end());
      buf_.resize(ready_);
      enqueue(whole.data(), whole.size());
    }
    p = z + 1;
  }
}

void PacketFifo::enqueue(const uint8_t* p, size_t n) {
  if (n > capacity_) {  // can never fit: drop on arrival
    ++dropped_packets_;
    dropped_bytes_ += n;
    return;
  }
  // Make room: drop the oldest packets that have not started leaving. The
  // front packet, once started, occupies [head_, head_ + its rest). When it
  // must drop, it frees half the FIFO at once, so a reader that has gone
  // away costs one move of the buffer per half-capacity of new packets, not
  // one per packet.
  const size_t keep_front = sent_of_front_ > 0 ? 1 : 0;
  const size_t drop_from = head_ + (keep_front ? lengths_.front() - sent_of_front_ : 0);
  size_t drop_len = 0, drop_count = 0;
  size_t queued = ready_ - head_;
  const size_t target = queued + n > capacity_ ? capacity_ / 2 : capacity_;
  auto it = lengths_.begin() + std::ptrdiff_t(keep_front);
  while (queued + n > target && it != lengths_.end()) {
    drop_len += *it;
    queued -= *it;
    ++drop_count;
    ++it;
  }
  if (queued + n > capacity_) {  // only the packet being sent is left, and it is large
    ++dropped_packets_;
    dropped_bytes_ += n;
    return;
  }
  if (drop_count > 0) {
    buf_.erase(buf_.begin() + std::ptrdiff_t(drop_from),
               buf_.begin() + std::ptrdiff_t(drop_from + drop_len));
    ready_ -= drop_len;
    lengths_.erase(lengths_.begin() + std::ptrdiff_t(keep_front),
                   lengths_.begin() + std::ptrdiff_t(keep_front + drop_count));
    dropped_packets_ += drop_count;
    dropped_bytes_ += drop_len;
  }
  // Insert at ready_ (before any unfinished packet's bytes).
  buf_.insert(buf_.begin() + std::ptrdiff_t(ready_), p, p + n);
  ready_ += n;
  lengths_.push_back(n);
}

void PacketFifo::consume(size_t n) {
  while (n > 0 && !lengths_.empty()) {
    const size_t left = lengths_.front() - sent_of_front_;
    const size_t take = n < left ? n : left;
    sent_of_front_ += take;
    head_ += take;
    n -= take;
    if (sent_of_front_ == lengths_.front()) {
      lengths_.pop_front();
      sent_of_front_ = 0;
    }
  }
  compact();
}

void PacketFifo::compact() {
  if (head_ == 0) return;
  if (head_ == buf_.size() || head_ > buf_.size() / 2) {
    buf_.erase(buf_.begin(), buf_.begin() + std::ptrdiff_t(head_));
    ready_ -= head_;
    head_ = 0;
  }
}

}  // namespace rimu
