// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Streaming overlapping Allan deviation for live sessions: samples go in frame
// by frame as they arrive, every channel's OADEV curve over the octave tau set
// (m = 1, 2, 4, ...) is available at any moment, and memory does not grow
// with the session length.
//
// Design
// ------
// Per channel the phase x is accumulated as the samples arrive (Rate:
// x[k+1] = x[k] + (y[k] - y_ref) tau0 with a compensated sum, y_ref = the
// channel's first valid sample; Increments: the same without tau0;
// Integrated: x = value - first value). An offset changes the phase by a
// straight line, which the second difference cancels exactly, so the
// deviations are those of the batch engine (Deviation.h, which removes the
// mean). For every averaging factor m the sum of squared second differences
//   D2 = (x[k] - x[k-m]) - (x[k-m] - x[k-2m])
// and the number of terms are updated when phase point k arrives; a curve is
// sigma^2(m) = sum / (2 m^2 tau0^2 n), computed on request in O(C * taus).
//
//  * Full overlap for m <= full_overlap_max_m (default 1024, 8.2 s at
//    125 Hz): one ring buffer of the last 2 full_overlap_max_m + 1 phase
//    points per channel serves all these m; every term of the batch
//    estimator is summed in the same order, so the result equals the batch
//    OADEV to rounding (tested to 1e-9 relative).
//  * Decimated strides above: for m > full_overlap_max_m only the phase at
//    k = 0 mod s is kept, s = m / D (D = decimated_terms, default 64), in a
//    ring of 2D + 1 points, and only the terms starting at multiples of s are
//    summed (overlap stride s instead of 1). The estimator stays unbiased; it
//    gives up edf: the terms it drops are nearly copies of the ones it keeps
//    (neighbouring second differences 1/D of a window apart). For white FM
//    the exact ratio of the two estimators' edf (large-record limit,
//    decimatedEdfRatio) is 1 - 0.03 % for D = 64 (1.9 % for D = 8); for
//    flicker and random-walk FM, whose terms are even more correlated, the
//    loss is smaller; only white PM (absent from IMU rate data at such tau)
//    would lose up to a factor s. The reported edf is Greenhall's for the
//    full-overlap estimator with the same record (Confidence.h) times that
//    white-FM ratio.
//  Memory per channel: (2 full_overlap_max_m + 1) x 16 bytes + per decimated
//  octave (2D + 1) x 16 bytes + 24 bytes per m: about 33 KB + 2 KB per
//  octave with the defaults, whatever the session length.
//  Cost per frame: one ring write and one term per full-overlap m per
//  channel, plus the decimated m whose stride divides k (O(1) on average).
//
// Gaps: a NaN value is a missing sample. Rate / Increments: a term whose 2m
// samples window contains a missing sample is skipped (a cumulative count of
// missing samples is kept next to the phase); Integrated: a term using a
// missing point is skipped. Exactly the rule of the batch engine
// (gap-resistant ADEV), never a join.
//
// Confidence: the noise type at each tau comes from the local slope of the
// curve itself (mu = d log sigma^2 / d log tau, alpha = -mu - 1 rounded to
// 2, 0, -1, -2: the phase needed by the lag-1 method of the batch engine is
// not kept); edf by edfGreenhall, chi-squared bounds by chi2Bounds.

#include <cstdint>
#include <vector>

#include "allan/Types.h"
#include "common/Result.h"

namespace rimu::allan {

struct StreamingOptions {
  double tau0_s = 0;  // sample period (1 / rate)
  InputKind kind = InputKind::Rate;
  int64_t full_overlap_max_m = 1024;  // power of two
  int64_t decimated_terms = 64;       // D, power of two, <= full_overlap_max_m
  int64_t max_m = int64_t{1} << 32;   // largest averaging factor kept
  double confidence = 0.683;          // 0: no bounds (lo = hi = dev, edf = 0)
};

// White-FM edf of the stride-(m/D) estimator over the full-overlap one, for
// large records (see Design).
double decimatedEdfRatio(int64_t D);

class StreamingAllan {
 public:
  // Errors: channels < 1, tau0_s not positive and finite, a size that is not
  // a power of two, decimated_terms > full_overlap_max_m, confidence outside
  // [0, 1).
  static Result<StreamingAllan> create(int channels, const StreamingOptions& opt);

  // One frame: values[0 .. channels-1]; NaN = missing for that channel.
  void push(const double* values);
  // A whole frame missing (all channels).
  void pushMissing();

  int channels() const { return static_cast<int>(ch_.size()); }
  uint64_t frames() const { return frames_; }
  const StreamingOptions& options() const { return opt_; }
  // The overlap stride used for averaging factor m (1 = full overlap).
  int64_t strideFor(int64_t m) const;

  // The OADEV curve of one channel now: octave m = 1, 2, 4, ... up to
  // Stable32's limit samples / 4 (as averagingFactors(Octave) of the batch
  // engine), points without a valid term left out; samples, gaps, tau0_s,
  // confidence set.
  DevResult curve(int channel) const;
  std::vector<DevResult> curves() const;

  // Bytes held by the estimator (buffers and accumulators), for the record.
  size_t memoryBytes() const;

 private:
  struct Level {  // one averaging factor
    int64_t m = 0, stride = 1;
    double sum = 0;
    uint64_t n = 0;
    // decimated levels: ring of 2D + 1 phase points at k = 0 mod stride
    std::vector<double> x;
    std::vector<uint64_t> bad;
    int64_t head = -1;  // ring slot of the newest point
  };
  struct Channel {
    bool started = false;
    double ref = 0;              // offset removed (first valid value)
    double phase = 0, comp = 0;  // compensated running phase
    uint64_t bad = 0;            // cumulative missing samples / points
    uint64_t gaps = 0;
    std::vector<double> x;  // full-overlap ring
    std::vector<uint64_t> badRing;
    std::vector<Level> levels;
  };
  StreamingAllan() = default;
  void step(Channel& c, double v, uint64_t k);

  StreamingOptions opt_;
  std::vector<Channel> ch_;
  int64_t ringSize_ = 0;
  int64_t head_ = -1;  // slot of phase point k in the full rings
  uint64_t frames_ = 0;
  size_t nFull_ = 0;  // levels [0, nFull_) are full overlap
};

}  // namespace rimu::allan
