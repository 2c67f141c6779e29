// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The samples of one channel, kept exactly and compactly (issue 19: a 48-hour
// recording of 36 channels must not need 6 GB).
//
// A channel whose values are integer counts times a known LSB (a cube board's
// gyroscope, accelerometer and magnetometer: value = count * lsb, with lsb as
// the decoder computes it, protocol/RimuDecoder.h boardLsb) is stored as the
// counts, bit-packed in blocks of 64 samples: per block one header word (the
// smallest count, the bit width of count - smallest), a word of NaN flags when
// the block has missing samples, then `width` words holding the 64 offsets.
// A static MEMS axis at 125 Hz spans a few dozen counts per block, so a sample
// takes 6 to 9 bits instead of 64 (a double) or 16 (an int16).
//
// Exactness: every value is checked when it arrives; only a value that is
// exactly double(count) * lsb (bit for bit) is stored as a count. The first one
// that is not (a calibrated value, another scale, -0.0, infinity) turns the
// column into plain doubles, with everything stored so far converted back, so
// a reader always gets the very doubles that were pushed. Without an LSB the
// column is doubles from the start. Storage grows in fixed chunks (no
// reallocation, no copy of what is stored).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace rimu::formats {

class CompactSamples {
 public:
  // lsb > 0 and finite: try counts of lsb; otherwise plain doubles.
  explicit CompactSamples(double lsb = 0);
  CompactSamples(CompactSamples&&) noexcept;
  CompactSamples& operator=(CompactSamples&&) noexcept;
  CompactSamples(const CompactSamples&) = delete;
  CompactSamples& operator=(const CompactSamples&) = delete;
  ~CompactSamples();

  void push_back(double v);
  // n missing samples (NaN).
  void pushMissing(uint64_t n);

  uint64_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  // Random access (walks at most 15 block headers: for tests and spot reads).
  double operator[](uint64_t i) const;
  // All samples in order into out[0 .. size()).
  void copyTo(double* out) const;
  std::vector<double> toVector() const;

  // Still stored as counts (false: plain doubles).
  bool isCounts() const { return counts_; }
  double lsb() const { return lsb_; }
  // Heap bytes held.
  size_t memoryBytes() const;

 private:
  static constexpr int kBlock = 64;
  void flushBlock();
  void toDoubles();
  void pushWord(uint64_t w);
  void pushDouble(double v);
  uint64_t word(uint64_t i) const;
  // Decodes block b (starting at word w) into out[0..64); returns the next block's word.
  uint64_t decodeBlock(uint64_t w, double* out) const;

  bool counts_ = false;
  double lsb_ = 0, inv_ = 0;
  uint64_t size_ = 0;
  // Counts mode: packed words in chunks, the word index of every 16th block.
  std::vector<std::unique_ptr<uint64_t[]>> words_;
  uint64_t nWords_ = 0;
  uint64_t blocks_ = 0;
  std::vector<uint64_t> index_;
  int32_t pend_[kBlock] = {};
  uint64_t pendNan_ = 0;
  int pendN_ = 0;
  // Doubles mode: values in chunks.
  std::vector<std::unique_ptr<double[]>> doubles_;
};

}  // namespace rimu::formats
