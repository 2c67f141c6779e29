// SPDX-License-Identifier: GPL-3.0-or-later
#include "formats/CompactSamples.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

namespace rimu::formats {

namespace {
constexpr int kChunkShift = 12;  // 4 Ki words / doubles (32 KiB) per chunk
constexpr uint64_t kChunk = uint64_t(1) << kChunkShift;
constexpr uint64_t kChunkMask = kChunk - 1;
constexpr int kIndexEvery = 16;  // blocks between entries of index_
// 1.5 * 2^52: x + kMagic - kMagic rounds x to an integer for |x| < 2^51.
constexpr double kMagic = 6755399441055744.0;
constexpr double kNaNValue = std::numeric_limits<double>::quiet_NaN();
const uint64_t kNaNBits = std::bit_cast<uint64_t>(kNaNValue);

int widthOf(uint32_t range) { return range == 0 ? 0 : 32 - std::countl_zero(range); }
}  // namespace

CompactSamples::CompactSamples(double lsb) {
  if (lsb > 0 && std::isfinite(lsb)) {
    counts_ = true;
    lsb_ = lsb;
    inv_ = 1.0 / lsb;
  }
}
CompactSamples::CompactSamples(CompactSamples&&) noexcept = default;
CompactSamples& CompactSamples::operator=(CompactSamples&&) noexcept = default;
CompactSamples::~CompactSamples() = default;

void CompactSamples::pushWord(uint64_t w) {
  if ((nWords_ & kChunkMask) == 0) words_.push_back(std::make_unique<uint64_t[]>(kChunk));
  words_.back()[nWords_ & kChunkMask] = w;
  ++nWords_;
}

uint64_t CompactSamples::word(uint64_t i) const { return words_[i >> kChunkShift][i & kChunkMask]; }

void CompactSamples::pushDouble(double v) {
  // size_ counts the doubles in this mode.
  if ((size_ & kChunkMask) == 0) doubles_.push_back(std::make_unique<double[]>(kChunk));
  doubles_.back()[size_ & kChunkMask] = v;
  ++size_;
}

void CompactSamples::push_back(double v) {
  if (counts_) {
    const uint64_t bits = std::bit_cast<uint64_t>(v);
    if (v == v) {
      const double c = (v * inv_ + kMagic) - kMagic;
      if (std::bit_cast<uint64_t>(c * lsb_) == bits && std::fabs(c) < 2147483648.0) {
        pend_[pendN_++] = static_cast<int32_t>(c);
        ++size_;
        if (pendN_ == kBlock) flushBlock();
        return;
      }
    } else if (bits == kNaNBits) {
      pendNan_ |= uint64_t(1) << pendN_;
      pend_[pendN_++] = 0;
      ++size_;
      if (pendN_ == kBlock) flushBlock();
      return;
    }
    toDoubles();  // not a count of lsb: exact doubles from now on
  }
  pushDouble(v);
}

void CompactSamples::pushMissing(uint64_t n) {
  for (uint64_t i = 0; i < n; ++i) push_back(kNaNValue);
}

void CompactSamples::flushBlock() {
  int32_t mn = std::numeric_limits<int32_t>::max(), mx = std::numeric_limits<int32_t>::min();
  if (pendNan_ == 0) {
    for (int j = 0; j < kBlock; ++j) {
      mn = std::min(mn, pend_[j]);
      mx = std::max(mx, pend_[j]);
    }
  } else {
    for (int j = 0; j < kBlock; ++j) {
      if (pendNan_ >> j & 1) continue;
      mn = std::min(mn, pend_[j]);
      mx = std::max(mx, pend_[j]);
    }
    if (mn > mx) mn = mx = 0;  // all missing
    for (int j = 0; j < kBlock; ++j)
      if (pendNan_ >> j & 1) pend_[j] = mn;
  }
  const uint32_t base = static_cast<uint32_t>(mn);
  const int w = widthOf(static_cast<uint32_t>(mx) - base);
  if (blocks_ % kIndexEvery == 0) index_.push_back(nWords_);
  pushWord(uint64_t(base) | (uint64_t(w) << 32) | (pendNan_ ? uint64_t(1) << 40 : 0));
  if (pendNan_) pushWord(pendNan_);
  if (w > 0) {
    uint64_t acc = 0;
    int fill = 0;
    for (int j = 0; j < kBlock; ++j) {
      const uint64_t d = static_cast<uint32_t>(static_cast<uint32_t>(pend_[j]) - base);
      acc |= d << fill;
      fill += w;
      if (fill >= 64) {
        pushWord(acc);
        fill -= 64;
        acc = fill ? d >> (w - fill) : 0;
      }
    }
  }
  ++blocks_;
  pendN_ = 0;
  pendNan_ = 0;
}

uint64_t CompactSamples::decodeBlock(uint64_t wi, double* out) const {
  const uint64_t h = word(wi++);
  const uint32_t base = static_cast<uint32_t>(h);
  const int w = static_cast<int>((h >> 32) & 63);
  const uint64_t nan = (h >> 40) & 1 ? word(wi++) : 0;
  if (w == 0) {
    const double v = static_cast<double>(static_cast<int32_t>(base)) * lsb_;
    for (int j = 0; j < kBlock; ++j) out[j] = v;
  } else {
    uint64_t buf[33];
    for (int k = 0; k < w; ++k) buf[k] = word(wi + static_cast<uint64_t>(k));
    buf[w] = 0;
    wi += static_cast<uint64_t>(w);
    const uint64_t mask = (uint64_t(1) << w) - 1;
    for (int j = 0; j < kBlock; ++j) {
      const int pos = j * w;
      const int q = pos >> 6, r = pos & 63;
      uint64_t d = buf[q] >> r;
      if (r + w > 64) d |= buf[q + 1] << (64 - r);
      const auto count = static_cast<int32_t>(base + static_cast<uint32_t>(d & mask));
      out[j] = static_cast<double>(count) * lsb_;
    }
  }
  if (nan)
    for (int j = 0; j < kBlock; ++j)
      if (nan >> j & 1) out[j] = kNaNValue;
  return wi;
}

void CompactSamples::toDoubles() {
  const uint64_t blocks = blocks_;
  int32_t pend[kBlock];
  std::memcpy(pend, pend_, sizeof pend);
  const uint64_t pendNan = pendNan_;
  const int pendN = pendN_;
  size_ = 0;
  uint64_t wi = 0;
  double tmp[kBlock];
  for (uint64_t b = 0; b < blocks; ++b) {
    wi = decodeBlock(wi, tmp);
    for (double v : tmp) pushDouble(v);
  }
  for (int j = 0; j < pendN; ++j)
    pushDouble(pendNan >> j & 1 ? kNaNValue : static_cast<double>(pend[j]) * lsb_);
  counts_ = false;
  words_.clear();
  words_.shrink_to_fit();
  index_.clear();
  index_.shrink_to_fit();
  nWords_ = blocks_ = 0;
  pendN_ = 0;
  pendNan_ = 0;
}

double CompactSamples::operator[](uint64_t i) const {
  if (!counts_) return doubles_[i >> kChunkShift][i & kChunkMask];
  const uint64_t b = i / kBlock;
  const int j = static_cast<int>(i % kBlock);
  if (b >= blocks_)
    return pendNan_ >> j & 1 ? kNaNValue : static_cast<double>(pend_[j]) * lsb_;
  uint64_t wi = index_[b / kIndexEvery];
  for (uint64_t k = b / kIndexEvery * kIndexEvery; k < b; ++k) {
    const uint64_t h = word(wi);
    wi += 1 + ((h >> 40) & 1) + ((h >> 32) & 63);
  }
  double tmp[kBlock];
  decodeBlock(wi, tmp);
  return tmp[j];
}

void CompactSamples::copyTo(double* out) const {
  if (!counts_) {
    for (uint64_t c = 0, left = size_; left > 0; ++c) {
      const uint64_t k = std::min(left, kChunk);
      std::memcpy(out, doubles_[c].get(), k * sizeof(double));
      out += k;
      left -= k;
    }
    return;
  }
  uint64_t wi = 0;
  for (uint64_t b = 0; b < blocks_; ++b, out += kBlock) wi = decodeBlock(wi, out);
  for (int j = 0; j < pendN_; ++j)
    out[j] = pendNan_ >> j & 1 ? kNaNValue : static_cast<double>(pend_[j]) * lsb_;
}

std::vector<double> CompactSamples::toVector() const {
  std::vector<double> v(size_);
  if (size_) copyTo(v.data());
  return v;
}

size_t CompactSamples::memoryBytes() const {
  return (words_.size() + doubles_.size()) * kChunk * 8 + index_.capacity() * 8 +
         words_.capacity() * sizeof(void*) + doubles_.capacity() * sizeof(void*);
}

}  // namespace rimu::formats
