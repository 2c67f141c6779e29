// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Ring buffers of one stream of samples (one time, many channels) with a
// min/max pyramid, so a plot of any window, 10 s or an hour, costs about one
// pass over as many entries as it has pixels, not over every sample.
//
// Level 0 holds the raw samples (raw_capacity of them). Level L >= 1 holds,
// for each block of factor^L consecutive samples, its time (the first
// sample's) and each channel's minimum and maximum, in a ring sized to cover
// history_samples. The newest, unfinished block of every level is kept too,
// so the newest samples are always shown. Memory is fixed when the pyramid
// is made (memoryBytes()); older entries are overwritten.
//
// envelope() picks the coarsest level whose blocks are no wider than a
// bucket and which still reaches back to the window's start (else the
// level reaching furthest back); each entry goes to the bucket holding its
// time. So buckets are exact at level 0; at coarser levels a bucket holds
// the blocks that start in it (exact when buckets are multiples of blocks,
// and never more than one block, under a pixel, off otherwise).
// NaN samples (a board reporting an error) are skipped by min/max.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "data/Envelope.h"

namespace rimu::session {

class MinMaxPyramid {
 public:
  struct Config {
    int channels = 1;
    size_t raw_capacity = size_t(1) << 16;     // level 0: ~8.7 min at 125 Hz
    size_t history_samples = size_t(1) << 19;  // coarser levels: ~70 min at 125 Hz
    int factor = 8;                            // samples per block grow by this per level
    int levels = 4;                            // including level 0
  };
  explicit MinMaxPyramid(Config cfg);

  // Appends one sample (values[channels]). Time must not go backwards:
  // such a sample is refused (returns false); the owner decides to clear().
  bool push(double t_s, const float* values);
  void clear();

  int channels() const { return cfg_.channels; }
  int levels() const { return int(levels_.size()); }
  uint64_t pushed() const { return pushed_; }  // samples since the last clear()
  size_t entries(int level) const { return levels_[size_t(level)].count; }
  size_t blockSize(int level) const { return levels_[size_t(level)].block; }
  double oldestTime_s(int level) const;            // NaN when the level is empty
  double latestTime_s() const { return last_t_; }  // NaN when empty
  size_t memoryBytes() const;

  // The level envelope() uses for buckets of dt_s from t0_s.
  int levelFor(double t0_s, double dt_s) const;
  // Envelope of one channel over n buckets of dt_s from t0_s.
  void envelope(int channel, double t0_s, double dt_s, int n, widgets::Envelope& out) const;
  // The same from a given level (tests, and to compare levels).
  void envelopeAt(int level, int channel, double t0_s, double dt_s, int n,
                  widgets::Envelope& out) const;

 private:
  struct Level {
    size_t block = 1, cap = 0, head = 0, count = 0;
    std::vector<double> t;
    std::vector<float> lo, hi;  // [channel * cap + slot]; level 0: hi unused (== lo)
    size_t partN = 0;           // samples in the unfinished block
    double partT = 0;
    std::vector<float> partLo, partHi;
  };
  size_t firstAtOrAfter(const Level& L, double t) const;  // logical index (0 = oldest)
  double rate_hz() const;

  Config cfg_;
  std::vector<Level> levels_;
  uint64_t pushed_ = 0;
  double last_t_;
};

}  // namespace rimu::session
